#!/usr/bin/env python3
"""Reference vessel (MC-class-like, data/reference-vessel): heave/pitch added mass and damping vs frequency,
rigid-body RAOs in head and following seas, and the fitted sectional distributions a33, b33, c33 along the
hull (thesis appendix E.2.1). Writes PNGs into figures/ next to this script and the database as HDF5.

    pip install ./python && python3 studies/reference-vessel-hydro/run.py [--omega 0.6]
"""

import argparse
import json
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from shipcargo import hydro, plot  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent
DATA = HERE.parents[1] / "data" / "reference-vessel"
SURGE, HEAVE, PITCH = 0, 2, 4


def stations():
    lines = [ln for ln in (DATA / "stations.csv").read_text().splitlines() if ln.strip() and not ln.startswith("#")]
    head = lines[0].split(",")
    rows = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    return {h: rows[:, i] for i, h in enumerate(head)}


def mass_matrix():
    """6x6 rigid-body mass matrix about the origin from the 3x3 (surge, heave, pitch) one of mc_like.json."""
    d = json.loads((DATA / "mc_like.json").read_text())
    m3 = np.asarray(d["mass_matrix"])
    m6 = np.zeros((6, 6))
    idx = [SURGE, HEAVE, PITCH]
    m6[np.ix_(idx, idx)] = m3
    # sway/roll/yaw are not in the database; give them the same mass so the matrix stays regular
    m6[1, 1], m6[3, 3], m6[5, 5] = d["mass"], m3[2, 2] * 0.1, m3[2, 2]
    return m6


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--omega", type=float, nargs="+", default=[0.4, 0.6, 1.0], help="fit frequencies, rad/s")
    a = ap.parse_args()
    out = HERE / "figures"
    out.mkdir(exist_ok=True)

    db = hydro.read_wamit(DATA / "mc_like")
    print(db)
    db.save(out / "mc_like.h5")

    # 1. A33, B33 (and A55, B55) vs frequency
    fig, axs = plt.subplots(2, 2, figsize=(11, 7), constrained_layout=True)
    plot.hydro_coefficient(db, HEAVE, HEAVE, "added_mass", ax=axs[0, 0])
    plot.hydro_coefficient(db, HEAVE, HEAVE, "damping", ax=axs[1, 0])
    plot.hydro_coefficient(db, PITCH, PITCH, "added_mass", ax=axs[0, 1])
    plot.hydro_coefficient(db, PITCH, PITCH, "damping", ax=axs[1, 1])
    fig.suptitle("Reference vessel (171 m x 42 m, T 6.5 m), Capytaine 3.0.0 via WAMIT-format files")
    fig.savefig(out / "added_mass_damping.png", dpi=120)
    plt.close(fig)

    # 2. RAOs
    r = db.rao(mass_matrix())
    fig, axs = plt.subplots(1, 3, figsize=(14, 4.2), constrained_layout=True)
    for h, style in ((1, "-"), (0, "--")):
        plot.rao(r, SURGE, h, ax=axs[0], ls=style)
        plot.rao(r, HEAVE, h, ax=axs[1], ls=style)
        plot.rao(r, PITCH, h, ax=axs[2], ls=style, per_degree=True)
    k = db.omega**2 / db.g
    axs[2].plot(db.omega, np.degrees(k), ":", color="0.5", label="long-wave limit k (wave slope)")
    axs[2].set_ylim(0, 1.2 * np.degrees(np.abs(r.values[:, :, PITCH])).max())
    axs[2].legend()
    axs[1].axhline(1.0, ls=":", color="0.5")
    for ax, name in zip(axs, ("surge", "heave", "pitch")):
        ax.set_title(f"{name} RAO")
    fig.suptitle("Rigid-body RAOs, head seas (solid, heading 180°) and following seas (dashed, 0°)")
    fig.savefig(out / "rao.png", dpi=120)
    plt.close(fig)

    # 3. fitted sectional distributions along the hull
    st = stations()
    x = st["x_m"]
    fig, axs = plt.subplots(3, 1, figsize=(9, 10), sharex=True, constrained_layout=True)
    report = []
    for w in a.omega:
        fit = db.fit_distributions(x, w)
        plot.sectional_distribution(fit.added_mass, ax=axs[0], quantity="a33", units="kg/m", label=f"ω = {w} rad/s")
        plot.sectional_distribution(fit.damping, ax=axs[1], quantity="b33", units="N s/m²", label=f"ω = {w} rad/s")
        res = {q: getattr(fit, q).residuals for q in ("added_mass", "damping")}
        report.append((w, res))
    plot.sectional_distribution(fit.hydrostatic, ax=axs[2], quantity="c33", units="N/m²", label="c33 (frequency independent)")
    # independent check: strip theory gives c33(x) = rho g b(x) exactly for a wall-sided hull
    axs[2].plot(x, db.rho * db.g * st["breadth_m"], color="0.4", ls=":", label="ρ g b(x) (strip theory)")
    axs[2].legend()
    axs[0].set_title("Sectional heave distributions fitted to A33, A35, A55 (likewise B, C), thesis E.2.1")
    for ax in axs[:2]:
        ax.set_xlabel("")
    fig.savefig(out / "sectional_distributions.png", dpi=120)
    plt.close(fig)

    for w, res in report:
        print(f"omega {w}: moment residuals {json.dumps(res)}")
    print(f"figures written to {out}")


if __name__ == "__main__":
    main()
