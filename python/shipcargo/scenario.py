"""Ship-cargo scenarios (docs/coupled.md, docs/scenario-schema.md): hull, cargo and sea-fastening of one
scenario file in one harmonic balance model, two-way or linear.

    s = shipcargo.scenario.load("data/examples/coupled/monopile-two-way.toml")
    r = s.run()                          # the file's [waves]; or s.run(omega=0.65, amplitude=6.0)
    r.saddles[1]["force_max"]            # the summary of `shipcargo run --json`, as dicts and lists
    f = r.saddle_force(np.linspace(0, r.period, 200))   # (n_saddles, n_t), N per item, compression +
    lin = shipcargo.scenario.load(path, linear=True).run()
    b = s.sweep(0.3, 1.2, 0.01)          # continuation over omega at the file's wave amplitude
    b.omega, b.stable, b.folds           # arrays per point; folds as dicts
    b.saddles["force_max"]               # (n_points, n_saddles), N per item
    b.to_hdf5("sweep.h5")                # labelled record (docs/store.md); shipcargo.open("sweep.h5")
    s.modes(8, dry=True)                 # coupled eigenfrequencies with the hull's energy share
"""

from __future__ import annotations

import json
import math
import os
import sys
from typing import Any, Callable, Dict, Optional, Sequence, Tuple

import numpy as np

from . import _core
from ._util import AttrDict
from .errors import FileError, InputError

ProgressCallback = Callable[[Dict[str, Any]], Optional[bool]]


class Run(AttrDict):
    """One sea state: the keys of ``shipcargo run --json`` (``static``, ``saddles``, ``stoppers``, ``cargo``,
    ``hull``, ``newton``, ...) plus ``saddle_force(t)``, ``saddle_gap(t)``, ``stopper_force(t)``,
    ``stopper_gap(t)``, ``friction_force(saddle, t)``, ``slip(saddle, t)``, ``friction_samples(saddle)``,
    ``coefficients``, ``to_hdf5(path)``."""

    def __init__(self, core: Any):
        super().__init__(json.loads(core.summary_json()))
        self._core = core

    @property
    def period(self) -> float:
        """Wave period 2 pi / omega, s."""
        return 2.0 * math.pi / self["omega"]

    @property
    def saddle_names(self) -> list:
        return [s["name"] for s in self["saddles"]]

    def saddle_force(self, t: "Sequence[float] | float") -> np.ndarray:
        """Saddle forces per item at times ``t`` (s), (n_saddles, n_t), N, compression positive."""
        return self._core.saddle_force(np.atleast_1d(np.asarray(t, dtype=float)).tolist())

    def saddle_gap(self, t: "Sequence[float] | float") -> np.ndarray:
        """Saddle openings at times ``t``, (n_saddles, n_t), m, positive open."""
        return self._core.saddle_gap(np.atleast_1d(np.asarray(t, dtype=float)).tolist())

    def stopper_force(self, t: "Sequence[float] | float") -> np.ndarray:
        """Stopper forces per item at times ``t`` (s), (n_stoppers, n_t), N, compression positive."""
        return self._core.stopper_force(np.atleast_1d(np.asarray(t, dtype=float)).tolist())

    def stopper_gap(self, t: "Sequence[float] | float") -> np.ndarray:
        """Stopper openings at times ``t``, (n_stoppers, n_t), m, positive open."""
        return self._core.stopper_gap(np.atleast_1d(np.asarray(t, dtype=float)).tolist())

    @property
    def coefficients(self) -> np.ndarray:
        """Harmonics of all DOFs, (n_dof, 2H+1), [Q0, Qc1, Qs1, ...]."""
        return self._core.coefficients

    def friction_samples(self, saddle: str) -> AttrDict:
        """The friction of saddle ``saddle`` over one period as sampled by the run (docs/coupled.md section
        12): ``t`` (s), ``force`` (N per item on the cargo, +x forward), ``displacement`` (m, the cargo
        relative to the deck at the contact), ``slip`` (m, the slip point), ``state`` ("open", "stick",
        "slip")."""
        return AttrDict(self._core.friction_samples(str(saddle)))

    def _periodic(self, saddle: str, key: str, t: "Sequence[float] | float") -> np.ndarray:
        f = self.friction_samples(saddle)
        tt = np.mod(np.atleast_1d(np.asarray(t, dtype=float)), self.period)
        ts = np.append(f.t, self.period)
        return np.interp(tt, ts, np.append(f[key], f[key][0]))

    def friction_force(self, saddle: str, t: "Sequence[float] | float") -> np.ndarray:
        """Friction force of saddle ``saddle`` on the cargo at times ``t`` (s), N per item, +x forward
        (linear between the run's samples of the period)."""
        return self._periodic(saddle, "force", t)

    def slip(self, saddle: str, t: "Sequence[float] | float") -> np.ndarray:
        """Slip point of saddle ``saddle``'s friction at times ``t`` (s), m (linear between samples)."""
        return self._periodic(saddle, "slip", t)

    def moment_envelope(self, beam: str) -> AttrDict:
        """Bending-moment envelope of cargo beam ``beam`` or of the ``"hull"``: ``x`` (m on the beam; database
        axes for the hull), ``mean``, ``max``, ``min`` over the period (N m per item, sagging positive)."""
        return AttrDict(self._core.moment_envelope(str(beam)))

    def to_hdf5(self, path: "os.PathLike[str] | str", overwrite: bool = False) -> None:
        """Writes the run record (kind ``coupled_run``, docs/store.md): labelled HDF5 that
        :func:`shipcargo.open` and ``xarray.open_dataset(path, engine="h5netcdf")`` read. An existing file
        is replaced only with ``overwrite=True``."""
        self._core.to_hdf5(os.fspath(path), bool(overwrite))


class Branch:
    """A swept scenario (``shipcargo sweep``): per point ``omega``, ``amplitude``, ``stable`` (True, False or
    None where not computed), the run summaries in ``points``, ``folds`` and ``stability_changes`` as dicts,
    per-point tables ``saddles``, ``lashings``, ``stoppers``, ``cargo``, ``hull``, ``reference_point`` (dicts of
    (n_points, n_objects) arrays with ``names``), ``coefficients`` (n_points, n_dof, 2H+1), and
    ``to_hdf5(path)`` / ``to_csv(path)``."""

    def __init__(self, core: Any):
        self._core = core
        d = json.loads(core.summary_json())
        self.parameter: str = d["parameter"]
        self.points = [AttrDict(p) for p in d["points"]]
        self.folds = [AttrDict(f) for f in d["folds"]]
        self.stability_changes = [AttrDict(c) for c in d["stability_changes"]]
        self.complete: bool = d["complete"]
        self.termination: Optional[str] = d["termination"]
        self.stability_note: Optional[str] = d["stability_note"]
        self.wall_time_s: float = d["wall_time_s"]
        tables = core.tables()
        empty = {"names": []}
        self.saddles = AttrDict(tables.get("saddles", empty))
        self.lashings = AttrDict(tables.get("lashings", empty))
        self.stoppers = AttrDict(tables.get("stoppers", empty))
        self.cargo = AttrDict(tables.get("cargo", empty))
        self.hull = AttrDict(tables.get("hull", empty))
        self.reference_point = AttrDict(tables.get("reference_point", empty))

    def __len__(self) -> int:
        return len(self.points)

    @property
    def omega(self) -> np.ndarray:
        return np.array([p["omega"] for p in self.points])

    @property
    def amplitude(self) -> np.ndarray:
        """Wave amplitude of every point, m."""
        return np.array([p["amplitude"] for p in self.points])

    @property
    def stable(self) -> np.ndarray:
        """Stability per point: an object array of True, False or None."""
        return np.array([p["stable"] for p in self.points], dtype=object)

    @property
    def coefficients(self) -> np.ndarray:
        return self._core.coefficients

    def to_hdf5(self, path: "os.PathLike[str] | str", overwrite: bool = False) -> None:
        """Writes the sweep record (kind ``coupled_sweep``, docs/store.md); an existing file is replaced
        only with ``overwrite=True``."""
        self._core.to_hdf5(os.fspath(path), bool(overwrite))

    def to_csv(self, path: "os.PathLike[str] | str") -> None:
        self._core.to_csv(os.fspath(path))

    def __repr__(self) -> str:
        return (
            f"Branch({self.parameter}, {len(self)} points, {len(self.folds)} folds, "
            f"complete={self.complete})"
        )


def _text_progress(info: dict) -> None:
    sys.stderr.write(
        f"\rsweep {100.0 * min(max(info['fraction'], 0.0), 1.0):5.1f}%  point {info['index'] + 1}  "
        f"omega {info['omega']:.4f} rad/s  amplitude {info['amplitude']:.3f} m"
    )
    sys.stderr.flush()


class Scenario:
    """A built scenario; see the module documentation. Use :func:`load`."""

    def __init__(self, core: Any, path: str):
        self._core = core
        self.path = path

    @property
    def linear(self) -> bool:
        return self._core.linear

    @property
    def saddle_names(self) -> list:
        return self._core.saddle_names

    @property
    def notes(self) -> list:
        return self._core.notes

    def run(
        self, omega: Optional[float] = None, amplitude: Optional[float] = None, stability: bool = True
    ) -> Run:
        """The response at one sea state (default: the file's ``[waves]``), with Hill stability
        (``run["stable"]``, ``run["critical_exponent"]``; None for the linear variant) unless
        ``stability=False``."""
        waves = self._core.waves
        if omega is None or amplitude is None:
            if waves is None:
                raise InputError("waves: give omega and amplitude, or a [waves] table in the file", "waves")
            omega = waves[0] if omega is None else omega
            amplitude = waves[1] if amplitude is None else amplitude
        return Run(self._core.run(float(omega), float(amplitude), bool(stability)))

    def sweep(
        self,
        start: float,
        stop: float,
        step: float,
        parameter: str = "omega",
        omega: Optional[float] = None,
        amplitude: Optional[float] = None,
        stability: bool = True,
        step_max: Optional[float] = None,
        max_points: Optional[int] = None,
        progress: "bool | ProgressCallback | None" = None,
    ) -> Branch:
        """Continuation of the periodic response over ``parameter`` ("omega", rad/s, or "amplitude", m)
        from ``start`` to ``stop``, first step ``step`` (the linear variant solves at every step). The
        other parameter comes from ``omega`` / ``amplitude`` or the file's ``[waves]``. ``progress``: a
        callable ``f(info) -> bool | None`` after every point (False stops), or True for a text progress
        line on stderr (default: on when stderr is a terminal)."""
        waves = self._core.waves
        fixed = amplitude if parameter == "omega" else omega
        if fixed is None:
            if waves is None:
                key = "amplitude" if parameter == "omega" else "omega"
                raise InputError(f"waves.{key}: give {key}=... or a [waves] table in the file", f"waves.{key}")
            fixed = waves[1] if parameter == "omega" else waves[0]
        if progress is None:
            progress = sys.stderr.isatty()
        callback = _text_progress if progress is True else (progress or None)
        w, a = (math.nan, float(fixed)) if parameter == "omega" else (float(fixed), math.nan)
        try:
            core = self._core.sweep(
                str(parameter), float(start), float(stop), float(step), w, a, bool(stability),
                None if step_max is None else float(step_max),
                None if max_points is None else int(max_points),
                callback,
            )
        finally:
            if callback is _text_progress:
                sys.stderr.write("\n")
        return Branch(core)

    def modes(
        self,
        n: int,
        omega: Optional[float] = None,
        dry: bool = False,
        out: "os.PathLike[str] | str | None" = None,
        overwrite: bool = False,
    ) -> AttrDict:
        """Coupled eigenfrequencies, contacts closed: ``omega``, ``frequency_hz``, ``hull_energy_fraction``.
        With ``out`` the modes record (kind ``coupled_modes``: frequencies, shapes per beam) is written
        there too; an existing file is replaced only with ``overwrite=True``."""
        return AttrDict(
            self._core.modes(
                int(n),
                None if omega is None else float(omega),
                bool(dry),
                None if out is None else os.fspath(out),
                bool(overwrite),
            )
        )

    def __repr__(self) -> str:
        return f"Scenario({self.path!r}, linear={self.linear}, saddles={self.saddle_names})"


def load(path: "os.PathLike[str] | str", mode: Optional[str] = None, linear: Optional[bool] = None) -> Scenario:
    """Builds the scenario of a file; ``mode`` and ``linear`` override the file's."""
    p = os.fspath(path)
    if not os.path.isfile(p):
        raise FileError(f"{p}: no such scenario file", filename=p)
    return Scenario(_core.scenario_load(p, mode, linear), p)


# ----------------------------------------------------------------------------------------------------------
# a scenario file for a new vessel
# ----------------------------------------------------------------------------------------------------------


def _read_station_columns(path: str) -> Dict[str, np.ndarray]:
    header = None
    rows = []
    try:
        with open(path) as fh:
            for line in fh:
                line = line.strip()
                if not line or line.startswith("#"):
                    continue
                fields = [f.strip() for f in line.split(",")]
                if header is None:
                    header = [f.lower() for f in fields]
                else:
                    rows.append([float(f) for f in fields])
    except OSError as exc:
        raise FileError(f"{path}: {exc.strerror}", filename=path) from None
    except ValueError:
        raise InputError(f"{path}: a field is not a number", "vessel.stations") from None
    if header is None or not rows:
        raise InputError(f"{path}: no station rows", "vessel.stations")
    a = np.array(rows, dtype=float)
    return {h: a[:, i] for i, h in enumerate(header)}


def balance_ballast(
    x: Sequence[float],
    area: Sequence[float],
    hull_mass_per_m: Sequence[float],
    cargo_mass: float,
    cargo_lcg: float,
    rho: float = 1025.0,
) -> np.ndarray:
    """Ballast per metre (c0 + c1 x) S(x) at the stations such that weight = buoyancy and LCG = LCB with the
    cargo aboard: hull masses constant per station interval (the mean of its two stations, as the generated
    hull beam carries them), buoyancy rho S(x) linear between the stations (docs/vessel.md section 2)."""
    x, S, m = (np.asarray(v, dtype=float) for v in (x, area, hull_mass_per_m))
    dx, xm = np.diff(x), 0.5 * (x[1:] + x[:-1])
    # buoyancy of a linear load: int S = sum dx (S0 + S1) / 2, int S x = sum dx (S0 (2 x0 + x1) + S1 (x0 + 2 x1)) / 6
    b0 = rho * np.sum(dx * (S[:-1] + S[1:]) / 2)
    b1 = rho * np.sum(dx * (S[:-1] * (2 * x[:-1] + x[1:]) + S[1:] * (x[:-1] + 2 * x[1:])) / 6)

    def seg(v: np.ndarray) -> Tuple[float, float]:
        mean = 0.5 * (v[:-1] + v[1:])
        return float(np.sum(dx * mean)), float(np.sum(dx * mean * xm))

    h0, h1 = seg(m)
    u0, u1 = seg(S)  # ballast shape 1 * S
    v0, v1 = seg(S * x)  # ballast shape x * S
    need0 = b0 - h0 - cargo_mass
    need1 = b1 - h1 - cargo_mass * cargo_lcg
    c0, c1 = np.linalg.solve(np.array([[u0, v0], [u1, v1]]), np.array([need0, need1]))
    return (c0 + c1 * x) * S


def new(
    vessel_dir: "os.PathLike[str] | str",
    cargo: Dict[str, Any],
    saddles: Sequence[Any],
    path: "os.PathLike[str] | str | None" = None,
    *,
    stations: str = "stations.csv",
    hydro: Optional[str] = None,
    sections: Optional[str] = None,
    lashings: Sequence[Dict[str, Any]] = (),
    ballast: str = "auto",
    heading_deg: float = 180.0,
    omega: float = 0.6,
    amplitude: float = 1.0,
    harmonics: int = 15,
    rho: float = 1025.0,
    rayleigh_beta: float = 1e-3,
) -> str:
    """Writes a scenario file for the vessel in ``vessel_dir`` (a ``shipcargo-bem --out`` directory: the
    station table ``stations`` with ``lightship_kg_per_m``, ``ei_n_m2``, ``ga_n`` and the database ``hydro``,
    default the one ``*.h5`` there) carrying ``cargo`` on ``saddles``, and returns its path (default
    ``vessel_dir/scenario.toml``).

    ``cargo``: ``length``, ``diameter``, ``thickness`` (a tube, m), optional ``density`` (7850 kg/m^3),
    ``youngs_modulus`` (205e9), ``position`` (m on the hull beam of the cargo's end, default centred on the
    hull), ``count`` (1), ``element_size`` (1 m), ``name`` ("pile"). ``saddles``: positions on the cargo (m)
    or dicts with ``at`` and optional ``name``, ``stiffness`` (1.1e9 N/m), ``linear_stiffness``,
    ``rotational_stiffness``, ... (docs/scenario-schema.md). ``lashings``: dicts written as ``[[lashing]]``.

    The loading condition holds with the cargo aboard: ``ballast = "auto"`` writes ``[vessel] ballast =
    "auto"`` (the vessel adds (c0 + c1 x) S(x)); ``ballast = "stations"`` computes that ballast here and
    writes it into ``deadweight_kg_per_m`` of a copy of the station table beside the scenario. Either way a
    cargo heavier than the vessel can float (negative ballast) is an ``InputError``."""
    vdir = os.fspath(vessel_dir)
    if not os.path.isdir(vdir):
        raise FileError(f"{vdir}: no such vessel directory", filename=vdir)
    out = os.path.join(vdir, "scenario.toml") if path is None else os.fspath(path)
    out_dir = os.path.dirname(os.path.abspath(out))
    st_path = os.path.join(vdir, stations)
    cols = _read_station_columns(st_path)
    for need in ("x_m", "breadth_m", "draught_m", "lightship_kg_per_m", "ei_n_m2", "ga_n"):
        if need not in cols:
            raise InputError(f"{st_path}: column '{need}' is needed for a scenario with a generated hull", "stations")
    if hydro is None:
        found = sorted(f for f in os.listdir(vdir) if f.endswith(".h5"))
        if len(found) != 1:
            raise InputError(f"{vdir}: {len(found)} .h5 databases; name one with hydro=", "hydro")
        hydro = found[0]
    if ballast not in ("auto", "stations"):
        raise InputError(f"ballast: {ballast!r} must be 'auto' or 'stations'", "ballast")
    x = cols["x_m"]
    hull_length = float(x[-1] - x[0])

    c = dict(cargo)
    for k in ("length", "diameter", "thickness"):
        v = c.get(k)
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise InputError(f"cargo.{k}: {v!r} must be a positive number", f"cargo.{k}")
    if not c["thickness"] < c["diameter"] / 2:
        raise InputError(f"cargo.thickness: {c['thickness']} must be less than the radius", "cargo.thickness")
    length, diam, thick = float(c["length"]), float(c["diameter"]), float(c["thickness"])
    density = float(c.get("density", 7850.0))
    count = int(c.get("count", 1))
    position = float(c.get("position", 0.5 * (hull_length - length)))
    if position < 0 or position + length > hull_length:
        raise InputError(f"cargo.position: {position} m puts the cargo ({length} m) off the hull (0 to {hull_length:g} m)",
                         "cargo.position")
    name = str(c.get("name", "pile"))
    tube = math.pi / 4 * (diam**2 - (diam - 2 * thick) ** 2)
    cargo_mass = count * density * tube * length
    cargo_lcg = x[0] + position + length / 2  # database axes

    area = cols.get("area_m2", cols["breadth_m"] * cols["draught_m"])
    hull_mass = cols["lightship_kg_per_m"] + cols.get("deadweight_kg_per_m", 0.0)
    extra = balance_ballast(x, area, hull_mass, cargo_mass, cargo_lcg, rho)
    if np.trapezoid(extra, x) < 0 or np.any(hull_mass + extra <= 0):
        raise InputError(
            f"cargo: {cargo_mass / 1e3:.0f} t at x = {cargo_lcg:.2f} m needs a negative ballast of "
            f"{np.trapezoid(extra, x) / 1e3:.0f} t: the vessel cannot float it at the table draught", "cargo")

    def rel(p: str) -> str:
        return os.path.relpath(os.path.abspath(p), out_dir).replace(os.sep, "/")

    st_ref = st_path
    if ballast == "stations":
        stem = os.path.splitext(os.path.basename(out))[0]
        st_ref = os.path.join(out_dir, f"{stem}-stations.csv")
        cols2 = dict(cols)
        cols2["deadweight_kg_per_m"] = cols.get("deadweight_kg_per_m", np.zeros_like(x)) + extra
        with open(st_ref, "w") as fh:
            fh.write(f"# {os.path.basename(st_path)} with the ballast (c0 + c1 x) S(x) that balances "
                     f"{cargo_mass / 1e3:.1f} t of cargo at x = {cargo_lcg:.3f} m in deadweight_kg_per_m "
                     "(shipcargo.scenario.new)\n")
            fh.write(",".join(cols2) + "\n")
            for i in range(len(x)):
                fh.write(",".join(f"{cols2[k][i]:.10g}" for k in cols2) + "\n")

    def tv(v: Any) -> str:
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, (int, float, np.floating, np.integer)):
            return repr(float(v)) if isinstance(v, (float, np.floating)) else str(int(v))
        return json.dumps(str(v))

    lines = [
        f"# Scenario written by shipcargo.scenario.new for the vessel in {os.path.basename(os.path.abspath(vdir))}:",
        f"# {count} x {length:g} m tube(s) (D {diam:g} m, t {thick:g} m), {cargo_mass / 1e3:.1f} t, on "
        f"{len(saddles)} saddle(s); loading condition balanced with the cargo aboard (ballast = {ballast}).",
        "",
        "gravity = 9.81",
        f"rayleigh = {{ alpha = 0.0, beta = {rayleigh_beta!r} }}",
        "",
        "[[beam]]",
        f"name = {tv(name)}",
        f"length = {length!r}",
        f"element_size = {float(c.get('element_size', 1.0))!r}",
        f"material = {{ youngs_modulus = {float(c.get('youngs_modulus', 205e9))!r}, poisson = 0.3, density = {density!r} }}",
        f'section = {{ kind = "tube", diameter = {diam!r}, thickness = {thick!r} }}',
        "",
        "[vessel]",
        f"stations = {tv(rel(st_ref))}",
        f"hydro = {tv(rel(os.path.join(vdir, hydro)))}",
        f"heading_deg = {float(heading_deg)!r}",
    ]
    if sections is not None:
        lines.append(f"sections = {tv(rel(os.path.join(vdir, sections)))}")
    if ballast == "auto":
        lines.append('ballast = "auto"')
    lines += ["", "[[cargo]]", f"beam = {tv(name)}", f"position = {position!r}", f"count = {count}"]
    for i, sd in enumerate(saddles):
        d = {"at": float(sd)} if isinstance(sd, (int, float)) else dict(sd)
        if "at" not in d:
            raise InputError(f"saddles[{i}]: needs 'at' (m on the cargo)", f"saddles[{i}].at")
        if not 0 <= float(d["at"]) <= length:
            raise InputError(f"saddles[{i}].at: {d['at']} m is off the cargo (0 to {length:g} m)", f"saddles[{i}].at")
        d.setdefault("name", f"S{i + 1}")
        d.setdefault("stiffness", 1.1e9)
        lines += ["", "[[saddle]]", f"name = {tv(d.pop('name'))}", f"cargo = {tv(name)}"]
        lines += [f"{k} = {tv(v)}" for k, v in d.items()]
    for i, ls in enumerate(lashings):
        d = dict(ls)
        d.setdefault("name", f"L{i + 1}")
        lines += ["", "[[lashing]]", f"name = {tv(d.pop('name'))}", f"cargo = {tv(name)}"]
        lines += [f"{k} = {tv(v)}" for k, v in d.items()]
    lines += ["", "[waves]", f"omega = {float(omega)!r}", f"amplitude = {float(amplitude)!r}", "",
              "[analysis]", f"harmonics = {int(harmonics)}", ""]
    with open(out, "w") as fh:
        fh.write("\n".join(lines))
    return out


__all__ = ["Scenario", "Run", "Branch", "load", "new", "balance_ballast"]
