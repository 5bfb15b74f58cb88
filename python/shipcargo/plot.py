"""matplotlib helpers: frequency response with stable/unstable branches, hydrodynamic coefficients vs
frequency, sectional distributions along the hull. Every function draws into ``ax`` (a new figure when
omitted) and returns the axes; axes are labelled with SI units."""

from __future__ import annotations

from typing import Any, Optional, Sequence

import numpy as np

from .hydro import DOF_NAMES

_UNITS_A = {(True, True): "kg", (False, False): "kg m²", (True, False): "kg m", (False, True): "kg m"}
_UNITS_B = {(True, True): "N s/m", (False, False): "N m s", (True, False): "N s", (False, True): "N s"}


def _axes(ax: Any) -> Any:
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
    return ax


def _segments(stable: np.ndarray):
    """Index ranges [a, b] of runs of equal stability, overlapping by one point so the curve is
    continuous across a change."""
    runs = []
    a = 0
    for i in range(1, len(stable) + 1):
        if i == len(stable) or stable[i] != stable[a]:
            runs.append((a, min(i, len(stable) - 1), bool(stable[a])))
            a = i
    return runs


def frequency_response(
    branch: Any,
    dof: int = 0,
    measure: str = "amplitude",
    ax: Any = None,
    label: Optional[str] = None,
    color: Optional[str] = None,
    frequency_unit: str = "rad/s",
    amplitude_unit: str = "m",
    show_folds: bool = True,
) -> Any:
    """Plots ``measure`` (``"amplitude"``: fundamental amplitude, or ``"peak"``: max |q(t)|) of DOF
    ``dof`` (0-based) against frequency; stable parts solid, unstable dashed, folds marked."""
    ax = _axes(ax)
    w = np.asarray(branch.omega)
    scale = 1.0 / (2 * np.pi) if frequency_unit == "Hz" else 1.0
    y = np.asarray(getattr(branch, measure))[:, dof]
    stable = branch.stable
    label = label or f"DOF {dof + 1}"
    line = None
    if stable is None:
        (line,) = ax.plot(w * scale, y, "-", color=color, label=label)
    else:
        stable = np.asarray(stable)
        used = set()
        for a, b, s in _segments(stable):
            lab = f"{label} stable" if s else f"{label} unstable"
            (l,) = ax.plot(
                w[a : b + 1] * scale,
                y[a : b + 1],
                "-" if s else "--",
                color=color if line is None else line.get_color(),
                label=lab if lab not in used else "_nolegend_",
            )
            used.add(lab)
            line = line or l
    if show_folds and branch.folds and measure == "amplitude":
        fw = [f["omega"] * scale for f in branch.folds]
        fa = [f["amplitude"][dof] for f in branch.folds]
        ax.plot(fw, fa, "o", mfc="none", color=line.get_color() if line else "k", label="fold")
    ax.legend()
    meas = "fundamental amplitude" if measure == "amplitude" else "peak |q(t)|"
    ax.set_xlabel(f"excitation frequency ω [{frequency_unit}]" if frequency_unit == "rad/s" else "excitation frequency f [Hz]")
    ax.set_ylabel(f"{meas} of DOF {dof + 1} [{amplitude_unit}]")
    ax.grid(True, alpha=0.3)
    return ax


def hydro_coefficient(
    db: Any,
    i: int,
    j: int,
    quantity: str = "added_mass",
    ax: Any = None,
    label: Optional[str] = None,
    **plot_kw: Any,
) -> Any:
    """Plots A_ij(omega) (``quantity="added_mass"``) or B_ij(omega) (``"damping"``), 0-based DOF indices
    (surge 0 ... yaw 5), against frequency in rad/s, with the infinite-frequency added mass as a dotted
    line when the database has it."""
    ax = _axes(ax)
    data = np.asarray(getattr(db, quantity))[:, i, j]
    sym = "A" if quantity == "added_mass" else "B"
    units = (_UNITS_A if quantity == "added_mass" else _UNITS_B)[(i < 3, j < 3)]
    ax.plot(db.omega, data, label=label or f"{sym}{i + 1}{j + 1}", **plot_kw)
    if quantity == "added_mass" and db.added_mass_infinite is not None:
        ax.axhline(db.added_mass_infinite[i, j], ls=":", color="0.4", label=f"{sym}{i + 1}{j + 1}(∞)")
    ax.set_xlabel("wave frequency ω [rad/s]")
    name = "added mass" if quantity == "added_mass" else "radiation damping"
    ax.set_ylabel(f"{name} {sym}{i + 1}{j + 1} ({DOF_NAMES[i]}-{DOF_NAMES[j]}) [{units}]")
    ax.grid(True, alpha=0.3)
    ax.legend()
    return ax


def rao(
    result: Any,
    dof: int,
    heading_index: int = 0,
    ax: Any = None,
    label: Optional[str] = None,
    per_degree: bool = False,
    **plot_kw: Any,
) -> Any:
    """Plots the RAO amplitude of ``dof`` (0-based) for one heading; rotations in rad/m or deg/m."""
    ax = _axes(ax)
    v = np.abs(np.asarray(result.values)[heading_index, :, dof])
    rot = dof >= 3
    if rot and per_degree:
        v = np.degrees(v)
    unit = ("deg/m" if per_degree else "rad/m") if rot else "m/m"
    beta = np.degrees(result.heading[heading_index])
    ax.plot(result.omega, v, label=label or f"{DOF_NAMES[dof]}, heading {beta:.0f}°", **plot_kw)
    ax.set_xlabel("wave frequency ω [rad/s]")
    ax.set_ylabel(f"RAO amplitude [{unit}]")
    ax.grid(True, alpha=0.3)
    ax.legend()
    return ax


def sectional_distribution(
    fit: Any,
    ax: Any = None,
    label: Optional[str] = None,
    units: str = "kg/m",
    quantity: str = "a33",
    lumped: bool = False,
    **plot_kw: Any,
) -> Any:
    """Plots a fitted (or supplied) sectional distribution along the hull: per-metre values at the
    stations (linear in between); ``lumped=True`` adds the nodal values as markers on a twin axis."""
    ax = _axes(ax)
    ax.plot(fit.x, fit.per_metre, label=label or quantity, **plot_kw)
    ax.set_xlabel("position along the hull x [m]")
    ax.set_ylabel(f"{quantity}(x) [{units}]")
    ax.grid(True, alpha=0.3)
    ax.legend()
    if lumped:
        ax2 = ax.twinx()
        ax2.plot(fit.x, fit.lumped, "o", ms=3, color="0.5")
        ax2.set_ylabel(f"lumped nodal value [{units.split('/')[0]}]")
    return ax


def stations_profile(x: Sequence[float], values: Sequence[float], ax: Any = None, ylabel: str = "", **kw: Any) -> Any:
    """Plots any station quantity along the hull (breadth, draught, EI ...)."""
    ax = _axes(ax)
    ax.plot(x, values, **kw)
    ax.set_xlabel("position along the hull x [m]")
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    return ax


def vessel_rao(rao: Any, quantity: str = "heave", axes: Any = None, label: str = "hull") -> Any:
    """Amplitude (top) and phase (bottom) of the hull's ``quantity`` ("heave" or "pitch") against the
    database's rigid-body RAO, from :meth:`shipcargo.vessel.Vessel.rao`. Returns the two axes."""
    if quantity not in ("heave", "pitch"):
        raise ValueError(f"quantity must be 'heave' or 'pitch', got {quantity!r}")
    if axes is None:
        import matplotlib.pyplot as plt

        _, axes = plt.subplots(2, 1, sharex=True, figsize=(7, 6), constrained_layout=True)
    w = np.asarray(rao["omega"])
    unit = "m/m" if quantity == "heave" else "deg/m"
    scale = 1.0 if quantity == "heave" else 180.0 / np.pi
    for z, lab, style in ((rao[quantity], label, "-"), (rao["database_" + quantity], "database, rigid body", "--")):
        z = np.asarray(z)
        axes[0].plot(w, scale * np.abs(z), style, label=lab)
        axes[1].plot(w, np.degrees(np.angle(z)), style, label=lab)
    axes[0].set_ylabel(f"{quantity} amplitude [{unit}]")
    axes[1].set_ylabel(f"{quantity} phase [deg]")
    axes[1].set_xlabel("wave frequency ω [rad/s]")
    for a in axes:
        a.grid(True, alpha=0.3)
    axes[0].legend()
    return axes


def bending_moment(
    still_water: Any = None, wave: Any = None, ax: Any = None, wave_amplitude: float = 1.0
) -> Any:
    """Bending moment along the hull (sagging positive) in MN m: the still-water moment and/or the
    amplitude of the wave bending moment for ``wave_amplitude`` metres (from
    :meth:`shipcargo.vessel.Vessel.wave_moment`); with both, also still water +- the wave amplitude."""
    ax = _axes(ax)
    if still_water is not None:
        ax.plot(still_water["x"], np.asarray(still_water["moment"]) / 1e6, "k-", label="still water")
    if wave is not None:
        amp = wave_amplitude * np.abs(np.asarray(wave["moment"])) / 1e6
        lab = f"wave, ζa = {wave_amplitude:g} m at ω = {wave['omega']:g} rad/s"
        if still_water is not None and np.allclose(still_water["x"], wave["x"]):
            sw = np.asarray(still_water["moment"]) / 1e6
            ax.fill_between(wave["x"], sw - amp, sw + amp, alpha=0.25, label=f"still water ± {lab}")
        else:
            ax.plot(wave["x"], amp, "-", label=f"|M|, {lab}")
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel("position along the hull x [m] (forward from the reference point)")
    ax.set_ylabel("bending moment [MN m] (sagging +)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    return ax


def saddle_forces(
    run: Any, linear: Any = None, ax: Any = None, samples: int = 400, stoppers: bool = False
) -> Any:
    """Saddle forces per item over one wave period (thesis fig. 6.12): the run solid, ``linear`` (the
    same scenario's linear variant) dashed in the same colour; MN against t / T. ``stoppers=True`` draws
    the stopper forces instead."""
    ax = _axes(ax)
    t = np.linspace(0.0, run.period, samples)
    of = (lambda r: r.stopper_force(t)) if stoppers else (lambda r: r.saddle_force(t))
    f = of(run) / 1e6
    fl = of(linear) / 1e6 if linear is not None else None
    names = [s["name"] for s in run["stoppers"]] if stoppers else run.saddle_names
    for i, name in enumerate(names):
        (line,) = ax.plot(t / run.period, f[i], "-", label=f"{name}")
        if fl is not None:
            ax.plot(t / run.period, fl[i], "--", color=line.get_color(), label=f"{name}, linear")
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel("time over the wave period t / T [-]")
    ax.set_ylabel(f"{'stopper' if stoppers else 'saddle'} force per item [MN] (compression +)")
    ax.set_title(f"ω = {run['omega']:g} rad/s, wave amplitude {run['amplitude']:g} m")
    ax.grid(True, alpha=0.3)
    ax.legend(ncol=2, fontsize=8)
    return ax


def friction_loop(run: Any, saddle: str, axes: Any = None) -> Any:
    """A saddle's friction over one period (docs/coupled.md section 12): the hysteresis loop (friction force
    on the cargo against the cargo's axial displacement relative to the deck, mm and kN per item) and the
    contact state (open / stick / slip) against t / T. ``axes``: two matplotlib axes, or None for a new
    figure."""
    import matplotlib.pyplot as plt

    if axes is None:
        _, axes = plt.subplots(1, 2, figsize=(10, 4))
    f = run.friction_samples(saddle)
    a, b = axes
    a.plot(1e3 * np.append(f.displacement, f.displacement[0]), 1e-3 * np.append(f.force, f.force[0]), "-")
    a.axhline(0.0, color="0.6", lw=0.8)
    a.set_xlabel("cargo relative to the deck [mm] (+x forward)")
    a.set_ylabel("friction force on the cargo per item [kN]")
    a.set_title(f"{saddle}: hysteresis loop")
    a.grid(True, alpha=0.3)
    levels = {"open": 0, "stick": 1, "slip": 2}
    state = np.array([levels[s] for s in f.state])
    b.step(f.t / run.period, state, where="post")
    b.set_yticks([0, 1, 2], ["open", "stick", "slip"])
    b.set_xlabel("time over the wave period t / T [-]")
    b.set_title(f"{saddle}: contact state")
    b.grid(True, alpha=0.3)
    return axes


def moment_envelope(run: Any, beam: str, linear: Any = None, ax: Any = None) -> Any:
    """Bending moment along a cargo beam or the ``"hull"`` over one wave period: the mean line and the
    band between the smallest and largest moment (MN m, sagging positive, per item); ``linear`` (the same
    scenario's linear variant) as dashed envelope lines."""
    ax = _axes(ax)
    e = run.moment_envelope(beam)
    (line,) = ax.plot(e["x"], np.asarray(e["mean"]) / 1e6, "-", label=f"{beam}: mean")
    ax.fill_between(
        e["x"], np.asarray(e["min"]) / 1e6, np.asarray(e["max"]) / 1e6, color=line.get_color(), alpha=0.25,
        label=f"{beam}: range over the period",
    )
    if linear is not None:
        el = linear.moment_envelope(beam)
        for key in ("min", "max"):
            ax.plot(el["x"], np.asarray(el[key]) / 1e6, "--", color=line.get_color(),
                    label=f"{beam}: linear variant" if key == "max" else "_nolegend_")
    ax.axhline(0.0, color="0.6", lw=0.8)
    where = "x [m] (database axes)" if beam == "hull" else f"position along {beam} [m]"
    ax.set_xlabel(where)
    ax.set_ylabel("bending moment [MN m] (sagging +)")
    ax.set_title(f"ω = {run['omega']:g} rad/s, wave amplitude {run['amplitude']:g} m")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return ax


def sweep(branch: Any, column: str = "force_max", group: str = "saddles", ax: Any = None,
          scale: float = 1e-6, unit: str = "MN") -> Any:
    """A per-point quantity of a scenario sweep (:meth:`shipcargo.scenario.Scenario.sweep`) against the swept
    parameter, one line per object (saddle, lashing, cargo item): stable parts solid, unstable dashed,
    folds marked. ``group``/``column`` name a table (``saddles``/``force_max``, ``cargo``/``max_abs_moment``,
    ...); values are multiplied by ``scale`` and labelled with ``unit``."""
    ax = _axes(ax)
    table = getattr(branch, group)
    values = np.asarray(table[column]) * scale
    par = branch.omega if branch.parameter == "omega" else branch.amplitude
    stable = branch.stable
    known = all(s is not None for s in stable)
    for j, name in enumerate(table["names"]):
        y = values[:, j]
        if not known:
            ax.plot(par, y, "-", label=name)
            continue
        line = None
        used = set()
        for a, b, s in _segments(np.asarray(stable, dtype=bool)):
            lab = name if s else f"{name}, unstable"
            (l,) = ax.plot(par[a : b + 1], y[a : b + 1], "-" if s else "--",
                           color=None if line is None else line.get_color(),
                           label=lab if lab not in used else "_nolegend_")
            used.add(lab)
            line = line or l
        for f in branch.folds:
            i = min(f["index"], len(par) - 1)
            ax.plot(par[i], y[i], "o", mfc="none", color=line.get_color())
    xl = "wave frequency ω [rad/s]" if branch.parameter == "omega" else "wave amplitude [m]"
    ax.set_xlabel(xl)
    ax.set_ylabel(f"{group} {column.replace('_', ' ')} [{unit}]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    return ax


__all__ = [
    "moment_envelope",
    "sweep",
    "saddle_forces",
    "frequency_response",
    "hydro_coefficient",
    "rao",
    "sectional_distribution",
    "stations_profile",
    "vessel_rao",
    "bending_moment",
]
