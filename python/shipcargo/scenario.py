"""Ship-cargo scenarios (docs/coupled.md, docs/scenario-schema.md): hull, cargo and sea-fastening of one
scenario file in one harmonic balance model, two-way or linear.

    s = shipcargo.scenario.load("data/examples/coupled/monopile-two-way.toml")
    r = s.run()                          # the file's [waves]; or s.run(omega=0.65, amplitude=6.0)
    r.saddles[1]["force_max"]            # the summary of `shipcargo run --json`, as dicts and lists
    f = r.saddle_force(np.linspace(0, r.period, 200))   # (n_saddles, n_t), N per item, compression +
    lin = shipcargo.scenario.load(path, linear=True).run()
    s.modes(8, dry=True)                 # coupled eigenfrequencies with the hull's energy share
"""

from __future__ import annotations

import json
import math
import os
from typing import Any, Optional, Sequence

import numpy as np

from . import _core
from ._util import AttrDict
from .errors import FileError, InputError


class Run(AttrDict):
    """One sea state: the keys of ``shipcargo run --json`` (``static``, ``saddles``, ``cargo``, ``hull``,
    ``newton``, ...) plus ``saddle_force(t)``, ``saddle_gap(t)``, ``coefficients``, ``to_hdf5(path)``."""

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

    @property
    def coefficients(self) -> np.ndarray:
        """Harmonics of all DOFs, (n_dof, 2H+1), [Q0, Qc1, Qs1, ...]."""
        return self._core.coefficients

    def to_hdf5(self, path: "os.PathLike[str] | str") -> None:
        """Writes the solution (store schema ``hbm_solution``; the summary in the ``summary_json`` attribute)."""
        self._core.to_hdf5(os.fspath(path))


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

    def modes(self, n: int, omega: Optional[float] = None, dry: bool = False) -> AttrDict:
        """Coupled eigenfrequencies, contacts closed: ``omega``, ``frequency_hz``, ``hull_energy_fraction``."""
        return AttrDict(self._core.modes(int(n), None if omega is None else float(omega), bool(dry)))

    def __repr__(self) -> str:
        return f"Scenario({self.path!r}, linear={self.linear}, saddles={self.saddle_names})"


def load(path: "os.PathLike[str] | str", mode: Optional[str] = None, linear: Optional[bool] = None) -> Scenario:
    """Builds the scenario of a file; ``mode`` and ``linear`` override the file's."""
    p = os.fspath(path)
    if not os.path.isfile(p):
        raise FileError(f"{p}: no such scenario file", filename=p)
    return Scenario(_core.scenario_load(p, mode, linear), p)


__all__ = ["Scenario", "Run", "load"]
