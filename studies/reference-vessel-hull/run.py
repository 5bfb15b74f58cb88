#!/usr/bin/env python3
"""The reference vessel as a flexible hull (docs/vessel.md): hull RAOs against the database's rigid-body
RAO for the wave-load variants, wave bending moment along the hull for the three radiation paths, and the
still-water bending moment. Writes PNGs into figures/ (run from anywhere: python3 run.py)."""

import pathlib
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from shipcargo import plot, vessel  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent
REF = HERE.parents[1] / "data" / "reference-vessel"
OUT = HERE / "figures"


def scenario(tmp, name, stations, **keys):
    body = f'[vessel]\nstations = "{stations}"\nhydro = "{REF / "mc_like"}"\nsections = "{REF / "sections.csv"}"\n'
    body += "".join(f'{k} = "{v}"\n' for k, v in keys.items())
    p = pathlib.Path(tmp) / f"{name}.toml"
    p.write_text(body)
    return vessel.load(p)


def stiffened(tmp, factor):
    lines = (REF / "stations.csv").read_text().splitlines()
    out, header = [], None
    for line in lines:
        if line.startswith("#") or not line.strip():
            out.append(line)
        elif header is None:
            header = [h.strip() for h in line.split(",")]
            out.append(line)
        else:
            f = line.split(",")
            for i, h in enumerate(header):
                if h in ("ei_n_m2", "ga_n"):
                    f[i] = repr(float(f[i]) * factor)
            out.append(",".join(f))
    p = pathlib.Path(tmp) / "stiff.csv"
    p.write_text("\n".join(out) + "\n")
    return p


def main():
    OUT.mkdir(exist_ok=True)
    omega = np.arange(0.2, 1.5001, 0.02)
    with tempfile.TemporaryDirectory() as tmp:
        stiff = stiffened(tmp, 1000.0)
        fig, axes = plt.subplots(2, 2, sharex=True, figsize=(11, 7), constrained_layout=True)
        for variant, style in (("pressure-both", "-"), ("pressure-heave", ":"), ("pressure-pitch", "-.")):
            v = scenario(tmp, variant, stiff, radiation="fit", hydrostatics="fit", excitation=variant)
            r = v.rao(omega)
            for col, q, scale, unit in ((0, "heave", 1.0, "m/m"), (1, "pitch", 180 / np.pi, "deg/m")):
                axes[0, col].plot(omega, scale * np.abs(r[q]), style, label=f"hull 1000x stiffer, {variant}")
                axes[1, col].plot(omega, np.degrees(np.angle(r[q])), style)
                axes[0, col].set_ylabel(f"{q} amplitude [{unit}]")
                axes[1, col].set_ylabel(f"{q} phase [deg]")
        for col, q, scale in ((0, "heave", 1.0), (1, "pitch", 180 / np.pi)):
            axes[0, col].plot(omega, scale * np.abs(r["database_" + q]), "k--", lw=1, label="database, rigid body")
            axes[1, col].plot(omega, np.degrees(np.angle(r["database_" + q])), "k--", lw=1)
            axes[1, col].set_xlabel("wave frequency ω [rad/s]")
        for a in axes.flat:
            a.grid(True, alpha=0.3)
        axes[0, 0].legend(fontsize=8)
        fig.suptitle("Reference vessel, head seas: wave-load variants against the database RAO (thesis figs. E.20/E.22)")
        fig.savefig(OUT / "rao_wave_load_variants.png", dpi=120)
        plt.close(fig)

        fig, ax = plt.subplots(figsize=(9, 5), constrained_layout=True)
        for path, style in (("fit", "-"), ("sections", "--"), ("sections-matched", "-.")):
            v = scenario(tmp, path, REF / "stations.csv", radiation=path)
            w = v.wave_moment(0.6)
            ax.plot(w.x, np.abs(w.moment) / 1e6, style, label=f"radiation = {path}")
        ax.set_xlabel("position along the hull x [m] (forward from midships)")
        ax.set_ylabel("wave bending moment amplitude [MN m per m of wave]")
        ax.set_title("Flexible reference vessel, head seas, ω = 0.6 rad/s")
        ax.grid(True, alpha=0.3)
        ax.legend()
        fig.savefig(OUT / "wave_moment_radiation_paths.png", dpi=120)
        plt.close(fig)

        v = scenario(tmp, "default", REF / "stations.csv")
        fig, ax = plt.subplots(figsize=(9, 5), constrained_layout=True)
        plot.bending_moment(v.still_water(), v.wave_moment(0.6), ax=ax, wave_amplitude=3.0)
        ax.set_title("Reference vessel: still-water moment and the envelope of a 3 m head wave at 0.6 rad/s")
        fig.savefig(OUT / "still_water_and_wave_moment.png", dpi=120)
        plt.close(fig)
        axes = plot.vessel_rao(v.rao(omega), "pitch", label="flexible hull, strip hydrostatics")
        axes[0].figure.suptitle("Reference vessel (real stiffness): pitch RAO against the database")
        axes[0].figure.savefig(OUT / "rao_flexible_pitch.png", dpi=120)
    print("figures in", OUT)


if __name__ == "__main__":
    main()
