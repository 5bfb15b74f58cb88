"""Harmonic balance: periodic steady states of M q'' + D q' + K q + f_nl(q, q') = f(t), and their
continuation over frequency or excitation amplitude.

The system is described with the same fields as the ``shipcargo hbm`` TOML file: ``System(mass, damping,
stiffness, nonlinear=[...], excitation={...})`` is turned into that schema's JSON and validated by the same
Rust code, so error messages name the same fields (``system.mass``, ``nonlinear[0].stiffness``, ...).

Conventions: q(t) = Q0 + sum_k (Qc_k cos(k omega t) + Qs_k sin(k omega t)); coefficient arrays are
ordered per DOF ``[Q0, Qc1, Qs1, ..., QcH, QsH]``; omega in rad/s.
"""

from __future__ import annotations

import os
import sys
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional

from . import _core
from ._util import dumps, matrix
from .errors import InputError

Branch = _core.Branch
Solution = _core.Solution

ProgressCallback = Callable[[Dict[str, Any]], Optional[bool]]


def _load_toml(path: str) -> Dict[str, Any]:
    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover - older interpreters
        import tomli as tomllib  # type: ignore[no-redef]
    try:
        with open(path, "rb") as fh:
            return tomllib.load(fh)
    except OSError as exc:
        from .errors import FileError

        raise FileError(f"{path}: cannot read: {exc.strerror or exc}", os.fspath(path)) from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{path}: {exc}", "path") from None


class System:
    """A mechanical system for harmonic balance.

    Parameters
    ----------
    mass, damping, stiffness:
        n x n matrices (array-like). ``damping`` may be None (undamped).
    nonlinear:
        List of dicts with the fields of a ``[[nonlinear]]`` table, e.g.
        ``dict(type="cubic_spring", direction=[1.0], stiffness=0.1)`` or
        ``dict(type="unilateral_spring", direction=[1, 0], stiffness=100.0, gap=1.0)``.
        Types: unilateral_spring, regularized_unilateral, cubic_spring, polynomial, tanh_friction.
    excitation:
        Dict like the ``[excitation]`` table: ``cos``, ``sin`` (fundamental harmonic, one value per DOF),
        ``static`` (0th harmonic), optionally ``harmonics=[{harmonic, cos, sin}]`` and
        ``imposed=[{dof (1-based), static, cos, sin}]``.

    Raises
    ------
    InputError
        (a ValueError) naming the offending field, e.g. ``argument == "system.mass"``.
    """

    def __init__(
        self,
        mass: Any,
        damping: Any = None,
        stiffness: Any = None,
        nonlinear: Iterable[Mapping[str, Any]] = (),
        excitation: Optional[Mapping[str, Any]] = None,
        *,
        _defaults: Optional[Dict[str, Any]] = None,
    ):
        if stiffness is None:
            raise InputError("stiffness is required", "stiffness")
        system: Dict[str, Any] = {
            "mass": matrix(mass, "mass"),
            "stiffness": matrix(stiffness, "stiffness"),
        }
        if damping is not None:
            system["damping"] = matrix(damping, "damping")
        if excitation is not None and not isinstance(excitation, Mapping):
            raise InputError("excitation must be a dict like the [excitation] table", "excitation")
        nl = list(nonlinear or ())
        for i, el in enumerate(nl):
            if not isinstance(el, Mapping):
                raise InputError(f"nonlinear[{i}] must be a dict like a [[nonlinear]] table", f"nonlinear[{i}]")
        self._spec: Dict[str, Any] = {
            "system": system,
            "excitation": dict(excitation or {}),
            "nonlinear": [dict(e) for e in nl],
        }
        # [hbm]/[continuation] tables of a TOML file, used as defaults by run().
        self._defaults = dict(_defaults or {})
        hmax = max([1] + [int(h.get("harmonic", 1)) for h in self._spec["excitation"].get("harmonics", [])])
        _core.hbm_validate(dumps({**self._spec, "hbm": {"harmonics": hmax}}, "system"))

    @classmethod
    def from_toml(cls, path: "os.PathLike[str] | str") -> "System":
        """Reads a ``shipcargo hbm`` TOML file; its ``[hbm]`` and ``[continuation]`` tables become the
        defaults of :meth:`run`."""
        d = _load_toml(os.fspath(path))
        s = d.get("system")
        if not isinstance(s, Mapping):
            raise InputError(f"{path}: missing [system] table", "system")
        return cls(
            s.get("mass"),
            s.get("damping"),
            s.get("stiffness"),
            nonlinear=d.get("nonlinear", []),
            excitation=d.get("excitation"),
            _defaults={k: d[k] for k in ("hbm", "continuation") if k in d},
        )

    @property
    def n_dof(self) -> int:
        return len(self._spec["system"]["stiffness"])

    def spec(self, hbm: Mapping[str, Any], continuation: Optional[Mapping[str, Any]] = None) -> Dict[str, Any]:
        """The full system definition (the TOML schema as a dict) with the given ``[hbm]`` table."""
        d = dict(self._spec)
        d["hbm"] = dict(hbm)
        if continuation is not None:
            d["continuation"] = dict(continuation)
        return d

    @staticmethod
    def _hbm_table(harmonics: int, samples: Optional[int], formulation: Optional[str], newton: Optional[Mapping[str, Any]]) -> Dict[str, Any]:
        if isinstance(harmonics, bool) or not isinstance(harmonics, int):
            raise InputError(f"harmonics must be a positive integer, got {harmonics!r}", "harmonics")
        t: Dict[str, Any] = {"harmonics": harmonics}
        if samples is not None:
            if isinstance(samples, bool) or not isinstance(samples, int):
                raise InputError(f"samples must be an integer, got {samples!r}", "samples")
            t["samples"] = samples
        if formulation is not None:
            t["formulation"] = formulation
        if newton is not None:
            t["newton"] = dict(newton)
        return t

    def solve(
        self,
        omega: float,
        harmonics: int = 7,
        samples: Optional[int] = None,
        *,
        excitation_scale: float = 1.0,
        stability: bool = True,
        formulation: Optional[str] = None,
        newton: Optional[Mapping[str, Any]] = None,
    ) -> "Solution":
        """Periodic solution at ``omega`` (rad/s) with ``harmonics`` harmonics and ``samples`` AFT time
        samples per period (default: the hbm crate's rule, well above 2H+1).

        Raises InputError for bad arguments and ConvergenceError (with ``.iterations``,
        ``.residual_norm``, ``.last_step_norm``) when Newton does not converge.
        """
        spec = self.spec(self._hbm_table(harmonics, samples, formulation, newton))
        return _core.hbm_solve(dumps(spec, "system"), float(omega), float(excitation_scale), bool(stability))

    def continue_frequency(
        self,
        start: float,
        end: float,
        step: float,
        harmonics: int = 7,
        samples: Optional[int] = None,
        *,
        step_min: Optional[float] = None,
        step_max: Optional[float] = None,
        max_points: Optional[int] = None,
        stability: Optional[bool] = None,
        excitation_scale: Optional[float] = None,
        tolerance: Optional[float] = None,
        max_corrector_iterations: Optional[int] = None,
        fold_resolution: Optional[float] = None,
        formulation: Optional[str] = None,
        newton: Optional[Mapping[str, Any]] = None,
        progress: Optional[ProgressCallback] = None,
    ) -> "Branch":
        """Pseudo-arclength continuation in frequency from ``start`` to ``end`` (rad/s; either order),
        initial step ``step``. Options left at None take the same defaults as the CLI.

        ``fold_resolution``: smallest reversal of the parameter that counts as a fold (default 1e-3 of the
        range; 0 lists every tangent sign change); narrower reversals, the kinks that time sampling puts
        into contact branches, are counted in ``Branch.minor_reversals``.

        ``progress(info)`` is called after every point with a dict (index, omega, amplitude, stable,
        newton_iterations, fraction); returning False stops the branch (termination "cancelled").
        A branch that cannot be continued is returned with ``complete == False`` and the reason in
        ``termination``/``termination_json``; only a failure at the first point raises ConvergenceError.
        """
        cont = {
            "parameter": "frequency",
            "from": start,
            "to": end,
            "step": step,
            "step_min": step_min,
            "step_max": step_max,
            "max_points": max_points,
            "stability": stability,
            "lambda": excitation_scale,
            "tolerance": tolerance,
            "max_corrector_iterations": max_corrector_iterations,
            "fold_resolution": fold_resolution,
        }
        spec = self.spec(self._hbm_table(harmonics, samples, formulation, newton), cont)
        return _core.hbm_continue(dumps(spec, "continuation"), progress)

    def continue_amplitude(
        self,
        omega: float,
        start: float,
        end: float,
        step: float,
        harmonics: int = 7,
        samples: Optional[int] = None,
        *,
        step_min: Optional[float] = None,
        step_max: Optional[float] = None,
        max_points: Optional[int] = None,
        stability: Optional[bool] = None,
        tolerance: Optional[float] = None,
        max_corrector_iterations: Optional[int] = None,
        fold_resolution: Optional[float] = None,
        formulation: Optional[str] = None,
        newton: Optional[Mapping[str, Any]] = None,
        progress: Optional[ProgressCallback] = None,
    ) -> "Branch":
        """Continuation in the excitation amplitude scale (multiplying harmonics k >= 1) from ``start`` to
        ``end`` at fixed ``omega``."""
        cont = {
            "parameter": "amplitude",
            "omega": omega,
            "from": start,
            "to": end,
            "step": step,
            "step_min": step_min,
            "step_max": step_max,
            "max_points": max_points,
            "stability": stability,
            "tolerance": tolerance,
            "max_corrector_iterations": max_corrector_iterations,
            "fold_resolution": fold_resolution,
        }
        spec = self.spec(self._hbm_table(harmonics, samples, formulation, newton), cont)
        return _core.hbm_continue(dumps(spec, "continuation"), progress)

    def run(self, progress: Optional[ProgressCallback] = None) -> "Branch":
        """Runs the ``[hbm]`` and ``[continuation]`` tables of the TOML file this system was read from —
        the same computation as ``shipcargo hbm FILE``."""
        if "hbm" not in self._defaults or "continuation" not in self._defaults:
            raise InputError("run() needs [hbm] and [continuation] tables (use System.from_toml)", "continuation")
        spec = self.spec(self._defaults["hbm"], self._defaults["continuation"])
        return _core.hbm_continue(dumps(spec, "continuation"), progress)

    def __repr__(self) -> str:
        types: List[str] = [str(e.get("type")) for e in self._spec["nonlinear"]]
        return f"System(n_dof={self.n_dof}, nonlinear={types})"


__all__ = ["System", "Branch", "Solution", "ProgressCallback"]
