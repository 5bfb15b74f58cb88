"""The flexible hull in waves: a scenario file with a ``[vessel]`` table (docs/scenario-schema.md) becomes a
hull Timoshenko beam on hydrostatic, added-mass and damping foundations, loaded by the wave pressure
(docs/vessel.md).

    v = shipcargo.vessel.load("data/examples/vessel/reference-vessel.toml")
    r = v.rao(np.arange(0.2, 1.5, 0.05))      # complex heave, pitch, midship moment + the database's RAO
    m = v.modes(6)                             # wet, self-consistent; v.modes(6, dry=True), v.modes(6, omega=0.8)
    s = v.still_water()                        # deflection and bending moment along the hull

SI units; x in the database axes (forward from its reference point); pitch bow down positive; bending
moments sagging positive; complex amplitudes q(t) = Re(Q e^{i omega t}) per metre of wave amplitude, phase
relative to the incident crest at the reference point.
"""

from __future__ import annotations

import json
import os
from typing import Optional, Sequence

import numpy as np

from . import _core
from ._util import AttrDict
from .errors import FileError


class Vessel:
    """A built hull; see the module documentation. Use :func:`load`."""

    def __init__(self, core: "_core.Vessel", path: str):
        self._core = core
        self.path = path

    @property
    def notes(self) -> list:
        """Remarks on how the model was built (fit fallbacks at some frequencies, assumptions)."""
        return self._core.notes

    @property
    def hull_name(self) -> str:
        return self._core.hull_name

    @property
    def heading_deg(self) -> float:
        return self._core.heading_deg

    def rao(self, omega: "Sequence[float] | float") -> AttrDict:
        """Hull RAO at ``omega`` (rad/s): ``omega``, complex ``heave`` (m/m), ``pitch`` (rad/m), ``surge``
        (m/m; zero unless ``[vessel] surge = "free"``), ``midship_moment`` (N m/m) and the database's
        rigid-body ``database_heave``, ``database_pitch``, ``database_surge``."""
        w = np.atleast_1d(np.asarray(omega, dtype=float)).tolist()
        return AttrDict(self._core.rao(w))

    def modes(self, n: int, omega: Optional[float] = None, dry: bool = False) -> AttrDict:
        """The lowest ``n`` modes: ``omega`` (rad/s), ``frequency_hz``, ``iterations`` (self-consistent
        solve), ``converged``, and the vertical mode shapes ``shape_w`` (n_modes, n_nodes) at ``x``."""
        return AttrDict(self._core.modes(int(n), None if omega is None else float(omega), bool(dry)))

    @property
    def loading(self) -> AttrDict:
        """The loaded ship (docs/vessel.md section 3a): ``weight_n``, ``buoyancy_n``, ``lcg_m``, ``lcb_m``,
        ``sinkage_m`` (down +), ``trim_rad`` (bow down +), the weight's shares and the ballast."""
        return AttrDict(json.loads(self._core.loading_json))

    def still_water(self) -> AttrDict:
        """Still-water equilibrium: ``x``, ``deflection``, ``moment`` (sagging +), ``shear`` along the hull,
        ``heave`` and ``pitch`` at the reference point, ``weight``, ``buoyancy`` (N), and ``loading``."""
        out = AttrDict(self._core.still_water())
        out["loading"] = self.loading
        return out

    def wave_moment(self, omega: float) -> AttrDict:
        """Wave bending moment along the hull at ``omega``: ``x`` and complex ``moment`` (N m per m of
        wave amplitude, sagging positive)."""
        x, m = self._core.wave_moment(float(omega))
        return AttrDict(x=x, moment=m, omega=float(omega))

    def __repr__(self) -> str:
        return f"Vessel({self.path!r}, hull={self.hull_name!r}, heading={self.heading_deg:g} deg)"


def load(path: "os.PathLike[str] | str") -> Vessel:
    """Builds the vessel of a scenario file (paths inside it are relative to the file)."""
    p = os.fspath(path)
    if not os.path.isfile(p):
        raise FileError(f"{p}: no such scenario file", filename=p)
    return Vessel(_core.vessel_load(p), p)


__all__ = ["Vessel", "load"]
