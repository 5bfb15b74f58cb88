"""Hydrodynamic databases: WAMIT/WASIM exports, CSV tables, Capytaine datasets; RAOs, sectional
distribution fits and pressure distributions.

Everything is in SI units and the project's conventions: DOFs surge, sway, heave, roll, pitch, yaw about
``reference_point`` (right-handed, positive pitch puts the bow down); matrices ``[i, j]`` = force i due to
motion j; complex amplitudes ``x(t) = Re(X exp(+i omega t))`` per unit wave amplitude with the phase of the
incident elevation at the origin; ``heading`` = direction the waves travel in rad (pi = head seas).
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np

from . import _core
from .errors import InputError

PathLike = Union[str, "os.PathLike[str]"]

#: DOF names in database order.
DOF_NAMES = ("surge", "sway", "heave", "roll", "pitch", "yaw")


@dataclass
class RaoResult:
    """Rigid-body RAOs solved from a database and a mass matrix."""

    omega: np.ndarray  #: (n_w,) rad/s
    heading: np.ndarray  #: (n_h,) rad
    values: np.ndarray  #: (n_h, n_w, 6) complex, m/m and rad/m; zero for DOFs not solved
    dofs: np.ndarray  #: (6,) bool, DOFs solved for
    comparison: Optional[List[Dict[str, Any]]]  #: vs the database's own RAOs, when it has some

    @property
    def amplitude(self) -> np.ndarray:
        return np.abs(self.values)

    @property
    def phase(self) -> np.ndarray:
        """Phase lead, rad: x(t) = |X| cos(omega t + phase)."""
        return np.angle(self.values)


@dataclass
class SectionalFit:
    """One fitted distribution along the hull (e.g. a33 in kg/m)."""

    x: np.ndarray  #: station positions, m
    per_metre: np.ndarray  #: value per metre at the stations (linear in between)
    lumped: np.ndarray  #: consistent nodal integrals at the stations
    target: Dict[str, float]  #: global moments m33, m35, m55 to reproduce
    residuals: Dict[str, float]  #: relative moment residuals of the per-metre distribution
    raw: Dict[str, Any]  #: the complete fit record (shape parameters, iterations, ...)


@dataclass
class HeaveDistributions:
    omega: float
    added_mass: SectionalFit  #: a33(x), kg/m
    damping: SectionalFit  #: b33(x), N s/m^2
    hydrostatic: SectionalFit  #: c33(x), N/m^2


@dataclass
class PressureDistribution:
    """Wave pressure distribution matched to the global heave force or pitch moment."""

    variant: str
    k: float  #: wave number, 1/m
    heading: float
    amplitude: float  #: pressure amplitude p_a per metre of wave amplitude
    phase: float  #: rad
    x: np.ndarray  #: stations, m
    nodal_force: np.ndarray  #: complex nodal forces, N per m wave amplitude
    heave_force: complex  #: heave force the distribution implies
    pitch_moment: complex  #: pitch moment the distribution implies
    target: complex  #: the global quantity matched (database excitation)
    raw: Dict[str, Any]


def _complex(v: Any) -> complex:
    if isinstance(v, dict):
        return complex(v["re"], v["im"])
    return complex(v[0], v[1])


def _fit(d: Dict[str, Any]) -> SectionalFit:
    dist = d["distribution"]
    return SectionalFit(
        x=np.asarray(dist["x"]),
        per_metre=np.asarray(dist["per_metre"]),
        lumped=np.asarray(dist["lumped"]),
        target=dict(d["target"]),
        residuals=dict(d["residuals"]),
        raw=d,
    )


class HydroDatabase:
    """A hydrodynamic database (see the module docstring for units and conventions).

    Build one with :func:`read_wamit`, :func:`read_table`, :func:`from_capytaine` or :func:`load`.
    """

    def __init__(self, core: "_core.HydroDatabase"):
        self._db = core

    # -- arrays ---------------------------------------------------------------------------------------
    @property
    def omega(self) -> np.ndarray:
        """Wave frequencies, rad/s, (n_w,)."""
        return self._db.omega

    @property
    def heading(self) -> np.ndarray:
        """Headings, rad, (n_h,)."""
        return self._db.heading

    @property
    def dofs(self) -> np.ndarray:
        """DOFs with radiation data, (6,) bool."""
        return self._db.dofs

    @property
    def added_mass(self) -> np.ndarray:
        """A(omega), (n_w, 6, 6); kg, kg m, kg m^2."""
        return self._db.added_mass

    @property
    def damping(self) -> np.ndarray:
        """B(omega), (n_w, 6, 6); N s/m, N s, N m s."""
        return self._db.damping

    @property
    def added_mass_zero(self) -> Optional[np.ndarray]:
        return self._db.added_mass_zero

    @property
    def added_mass_infinite(self) -> Optional[np.ndarray]:
        return self._db.added_mass_infinite

    @property
    def hydrostatic(self) -> Optional[np.ndarray]:
        """C, (6, 6); N/m, N, N m."""
        return self._db.hydrostatic

    @property
    def excitation(self) -> Optional[np.ndarray]:
        """Wave excitation per unit wave amplitude, complex (n_h, n_w, 6); N/m, N m/m."""
        return self._db.excitation

    @property
    def excitation_dofs(self) -> Optional[np.ndarray]:
        return self._db.excitation_dofs

    @property
    def froude_krylov(self) -> Optional[np.ndarray]:
        return self._db.froude_krylov

    @property
    def diffraction(self) -> Optional[np.ndarray]:
        return self._db.diffraction

    @property
    def source_rao(self) -> Optional[np.ndarray]:
        """The source's own RAOs (e.g. WAMIT .4), complex (n_h, n_w, 6), or None."""
        return self._db.source_rao

    @property
    def mass_matrix(self) -> Optional[np.ndarray]:
        return self._db.mass_matrix

    @property
    def reference_point(self) -> np.ndarray:
        return np.asarray(self._db.reference_point)

    @property
    def rho(self) -> float:
        return self._db.rho

    @property
    def g(self) -> float:
        return self._db.g

    @property
    def depth(self) -> float:
        """Water depth, m; inf for deep water."""
        return self._db.depth

    @property
    def provenance(self) -> Dict[str, Any]:
        return json.loads(self._db.provenance_json)

    # -- interpolation --------------------------------------------------------------------------------
    def added_mass_at(self, omega: float, extrapolate: bool = False) -> np.ndarray:
        return self._db.added_mass_at(float(omega), extrapolate)

    def damping_at(self, omega: float, extrapolate: bool = False) -> np.ndarray:
        return self._db.damping_at(float(omega), extrapolate)

    def excitation_at(self, omega: float, heading: float, extrapolate: bool = False) -> np.ndarray:
        return self._db.excitation_at(float(omega), float(heading), extrapolate)

    # -- analyses -------------------------------------------------------------------------------------
    def rao(
        self,
        mass_matrix: Optional[Any] = None,
        *,
        mass: Optional[float] = None,
        centre_of_gravity: Optional[Sequence[float]] = None,
        radii_of_gyration: Optional[Sequence[float]] = None,
        external_stiffness: Optional[Any] = None,
        external_damping: Optional[Any] = None,
    ) -> RaoResult:
        """Rigid-body RAOs from a 6x6 ``mass_matrix`` about the reference point, or from ``mass``,
        ``centre_of_gravity`` and ``radii_of_gyration``."""
        props: Dict[str, Any] = {}
        if mass is not None:
            props["mass"] = float(mass)
        if centre_of_gravity is not None:
            props["centre_of_gravity"] = [float(v) for v in centre_of_gravity]
        if radii_of_gyration is not None:
            props["radii_of_gyration"] = [float(v) for v in radii_of_gyration]
        for key, val in (("external_stiffness", external_stiffness), ("external_damping", external_damping)):
            if val is not None:
                props[key] = np.asarray(val, dtype=float).tolist()
        mm = None
        if mass_matrix is not None:
            mm = np.asarray(mass_matrix, dtype=float)
            if mm.shape != (6, 6):
                raise InputError(f"mass_matrix must be 6x6, got shape {mm.shape}", "mass_matrix")
            mm = mm.tolist()
        values, dofs, cmp = self._db.rao(mm, json.dumps(props) if props else None)
        return RaoResult(self.omega, self.heading, values, dofs, json.loads(cmp) if cmp else None)

    def fit_distributions(self, x: Sequence[float], omega: float, extrapolate: bool = False) -> HeaveDistributions:
        """Fits a33(x), b33(x), c33(x) at the stations ``x`` (m, database axes) so that their integrals
        reproduce A33, A35, A55 (likewise B, C) at ``omega`` (thesis E.2.1)."""
        d = json.loads(self._db.fit_distributions([float(v) for v in x], float(omega), extrapolate))
        return HeaveDistributions(
            omega=d["omega"],
            added_mass=_fit(d["added_mass"]),
            damping=_fit(d["damping"]),
            hydrostatic=_fit(d["hydrostatic"]),
        )

    def pressure_distribution(
        self,
        x: Sequence[float],
        breadth: Sequence[float],
        draught: Sequence[float],
        omega: float,
        heading: float,
        variant: str = "heave",
        extrapolate: bool = False,
    ) -> PressureDistribution:
        """Wave-pressure distribution along the hull (thesis eq. E.9-E.11) matched to the database's heave
        force (``variant="heave"``) or pitch moment (``"pitch"``) at ``omega``, ``heading``."""
        d = json.loads(
            self._db.pressure_distribution(
                [float(v) for v in x],
                [float(v) for v in breadth],
                [float(v) for v in draught],
                float(omega),
                float(heading),
                variant,
                extrapolate,
            )
        )
        return PressureDistribution(
            variant=variant,
            k=d["k"],
            heading=d["heading"],
            amplitude=d["amplitude"],
            phase=d["phase"],
            x=np.asarray(d["x"]),
            nodal_force=np.array([_complex(v) for v in d["nodal_force"]]),
            heave_force=_complex(d["heave_force"]),
            pitch_moment=_complex(d["pitch_moment"]),
            target=_complex(d["target"]),
            raw=d,
        )

    # -- storage --------------------------------------------------------------------------------------
    def save(self, path: PathLike) -> None:
        """Writes the database atomically: HDF5 (docs/store.md), or the hydro crate's JSON for ``.json``."""
        self._db.save(os.fspath(path))

    def to_json(self) -> str:
        """The ``shipcargo hydro import --json`` view."""
        return self._db.to_json()

    def __repr__(self) -> str:
        return repr(self._db)


def _paths(p: Union[PathLike, Sequence[PathLike]]) -> List[str]:
    if isinstance(p, (str, os.PathLike)):
        return [os.fspath(p)]
    return [os.fspath(x) for x in p]


def read_wamit(
    prefix: Union[PathLike, Sequence[PathLike]],
    *,
    rho: Optional[float] = None,
    g: Optional[float] = None,
    ulen: Optional[float] = None,
    depth: Optional[float] = None,
    reference_point: Sequence[float] = (0.0, 0.0, 0.0),
    first_column: str = "period",
    transpose_radiation: bool = False,
    swap_period_limits: bool = False,
) -> HydroDatabase:
    """Reads WAMIT numeric output (``.1``, ``.3``, ``.hst``, ...; also WASIM/WADAM WAMIT exports).

    ``prefix`` is a file prefix (``dir/vessel`` -> ``dir/vessel.1``, ``.3``, ...) or a list of files.
    WAMIT's non-dimensionalisation is undone with ``rho`` (default 1025 kg/m^3), ``g`` and ``ulen`` (default
    from the ``.gdf`` header, else 9.81 m/s^2 and 1 m). ``first_column`` is ``"period"`` (s) or ``"omega"``
    (rad/s). ``depth=None`` means deep water.
    """
    if first_column not in ("period", "omega"):
        raise InputError(f"first_column must be 'period' or 'omega', got {first_column!r}", "first_column")
    opts = dict(
        rho=rho,
        g=g,
        ulen=ulen,
        depth=depth,
        reference_point=[float(v) for v in reference_point],
        first_column="Period" if first_column == "period" else "Omega",
        transpose_radiation=bool(transpose_radiation),
        swap_period_limits=bool(swap_period_limits),
    )
    return HydroDatabase(_core.hydro_read_wamit(_paths(prefix), json.dumps(opts)))


def read_table(paths: Union[PathLike, Sequence[PathLike]]) -> HydroDatabase:
    """Reads the documented CSV tables (one file per quantity; docs/hydro.md)."""
    return HydroDatabase(_core.hydro_read_table(_paths(paths)))


def load(path: PathLike) -> HydroDatabase:
    """Loads a database written by :meth:`HydroDatabase.save` (HDF5, or JSON for ``.json``)."""
    return HydroDatabase(_core.hydro_load(os.fspath(path)))


_DOF_INDEX = {name: i for i, name in enumerate(DOF_NAMES)}


def _dof_index(name: Any, argument: str) -> int:
    key = str(name).strip().lower()
    if key not in _DOF_INDEX:
        raise InputError(
            f"{argument}: DOF {name!r} is not one of the rigid-body DOFs {DOF_NAMES} (generalised modes are "
            "not supported)",
            argument,
        )
    return _DOF_INDEX[key]


def _merge_complex(da: Any) -> np.ndarray:
    """Values of a DataArray, recombining a ``complex`` dimension (coords 're'/'im') if present."""
    if "complex" in da.dims:
        labels = [str(v) for v in da["complex"].values] if "complex" in da.coords else ["re", "im"]
        re = da.isel(complex=labels.index("re")).values
        im = da.isel(complex=labels.index("im")).values
        return re + 1j * im
    return da.values


def _scalar(ds: Any, name: str) -> Optional[float]:
    if name in ds.coords or name in ds.variables:
        return float(np.asarray(ds[name].values).reshape(-1)[0])
    v = ds.attrs.get(name)
    if v is None or isinstance(v, str):
        return None
    return float(v)


def from_capytaine(
    dataset: Any,
    *,
    rho: Optional[float] = None,
    g: Optional[float] = None,
    depth: Optional[float] = None,
    reference_point: Optional[Sequence[float]] = None,
) -> HydroDatabase:
    """Converts a Capytaine result dataset (``cpt.assemble_dataset(...)``, or ``xarray.open_dataset`` of a
    Capytaine NetCDF file with complex values split into a ``complex`` dimension) into a database.

    Conventions are converted (in the Rust core, one place): Capytaine's ``exp(-i omega t)`` amplitudes are
    conjugated; radiation arrays are indexed by name as ``[influenced_dof, radiating_dof]`` = force i due to
    motion j; ``wave_direction`` is already the direction the waves travel. Only rigid-body DOFs named
    Surge..Yaw are accepted; DOFs absent from the dataset are flagged absent.
    """
    ds = dataset
    for var in ("added_mass", "radiation_damping"):
        if var not in ds.variables:
            raise InputError(f"dataset: no '{var}' variable (is this a Capytaine result dataset?)", "dataset")
    ds = ds.sortby("omega")
    omega_all = np.asarray(ds["omega"].values, dtype=float)
    # Capytaine solves omega = 0 and omega = inf as ordinary rows (added mass only, damping 0, no
    # excitation); the database keeps them as the zero- and infinite-frequency added mass instead.
    zero_rows = np.nonzero(omega_all == 0.0)[0]
    inf_rows = np.nonzero(np.isposinf(omega_all))[0]
    ds_limits = ds
    ds = ds.isel(omega=np.nonzero(np.isfinite(omega_all) & (omega_all > 0.0))[0])
    omega = np.asarray(ds["omega"].values, dtype=float)
    rad = [_dof_index(d, "dataset.radiating_dof") for d in ds["radiating_dof"].values]
    inf = [_dof_index(d, "dataset.influenced_dof") for d in ds["influenced_dof"].values]
    dofs = [False] * 6
    for i in set(rad) & set(inf):
        dofs[i] = True

    def radiation(var: str, source: Any = None) -> List[List[List[float]]]:
        src = ds if source is None else source
        a = src[var].transpose("omega", "influenced_dof", "radiating_dof").values
        out = np.zeros((a.shape[0], 6, 6))
        for ii, i in enumerate(inf):
            for jj, j in enumerate(rad):
                out[:, i, j] = a[:, ii, jj]
        return out.tolist()

    def limit_added_mass(rows: np.ndarray) -> Optional[List[List[float]]]:
        if rows.size == 0:
            return None
        return radiation("added_mass", ds_limits.isel(omega=rows[:1]))[0]

    arrays: Dict[str, Any] = dict(
        omega=omega.tolist(),
        heading=[],
        dofs=dofs,
        added_mass=radiation("added_mass"),
        damping=radiation("radiation_damping"),
        added_mass_zero=limit_added_mass(zero_rows),
        added_mass_infinite=limit_added_mass(inf_rows),
        hydrostatic=None,
        excitation=None,
        froude_krylov=None,
        diffraction=None,
        rao=None,
        mass=None,
        time_convention="ExpMinusIwt",
        radiation_layout="ForceMotion",
        source="Capytaine dataset"
        + (f" (capytaine {ds.attrs['capytaine_version']})" if "capytaine_version" in ds.attrs else ""),
    )

    def matrix(var: str) -> Optional[List[List[float]]]:
        if var not in ds.variables:
            return None
        da = ds[var]
        dims = list(da.dims)
        rows = "influenced_dof" if "influenced_dof" in dims else dims[0]
        cols = "radiating_dof" if "radiating_dof" in dims else dims[1]
        a = da.transpose(rows, cols).values
        ri = [_dof_index(d, f"dataset.{var}") for d in da[rows].values]
        cj = [_dof_index(d, f"dataset.{var}") for d in da[cols].values]
        out = np.zeros((6, 6))
        for ii, i in enumerate(ri):
            for jj, j in enumerate(cj):
                out[i, j] = a[ii, jj]
        return out.tolist()

    arrays["hydrostatic"] = matrix("hydrostatic_stiffness")
    arrays["mass"] = matrix("inertia_matrix")

    def wave(var: str) -> Optional[Dict[str, Any]]:
        if var not in ds.variables:
            return None
        da = ds[var]
        order = ["complex"] if "complex" in da.dims else []
        da = da.transpose(*order, "wave_direction", "omega", "influenced_dof")
        v = _merge_complex(da)
        mask = [False] * 6
        out = np.zeros((v.shape[0], len(omega), 6), dtype=complex)
        for ii, i in enumerate(inf):
            out[:, :, i] = v[:, :, ii]
            mask[i] = True
        return dict(re=out.real.tolist(), im=out.imag.tolist(), dofs=mask)

    if "wave_direction" in ds.coords:
        arrays["heading"] = [float(b) for b in ds["wave_direction"].values]
    arrays["excitation"] = wave("excitation_force")
    arrays["froude_krylov"] = wave("Froude_Krylov_force")
    arrays["diffraction"] = wave("diffraction_force")
    if arrays["excitation"] is None and arrays["froude_krylov"] is not None and arrays["diffraction"] is not None:
        fk, df = arrays["froude_krylov"], arrays["diffraction"]
        arrays["excitation"] = dict(
            re=(np.asarray(fk["re"]) + np.asarray(df["re"])).tolist(),
            im=(np.asarray(fk["im"]) + np.asarray(df["im"])).tolist(),
            dofs=fk["dofs"],
        )

    rho_v = rho if rho is not None else _scalar(ds, "rho")
    g_v = g if g is not None else _scalar(ds, "g")
    depth_v = depth if depth is not None else _scalar(ds, "water_depth")
    if rho_v is None or g_v is None:
        raise InputError("dataset: rho and g are not in the dataset; pass rho= and g=", "dataset")
    arrays["rho"] = rho_v
    arrays["g"] = g_v
    arrays["depth"] = None if depth_v is None or not np.isfinite(depth_v) else depth_v
    if reference_point is None:
        rc = ds["rotation_center"].values if "rotation_center" in ds.variables else ds.attrs.get("rotation_center")
        reference_point = [0.0, 0.0, 0.0] if rc is None else np.asarray(rc, dtype=float).reshape(3)
    arrays["reference_point"] = [float(v) for v in reference_point]
    return HydroDatabase(_core.hydro_from_arrays(json.dumps(arrays)))


__all__ = [
    "DOF_NAMES",
    "HydroDatabase",
    "RaoResult",
    "SectionalFit",
    "HeaveDistributions",
    "PressureDistribution",
    "read_wamit",
    "read_table",
    "load",
    "from_capytaine",
]
