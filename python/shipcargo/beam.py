"""Timoshenko / Euler-Bernoulli beam models: build in Python or load the CLI's TOML, then ``modal(n)``
and ``static()``.

The Python builder writes the same schema as ``shipcargo modal/static`` model files (docs/beam.md), so
a model built here and the equivalent TOML file give identical results. SI units; DOFs per node u
(axial), w (transverse, z up), theta (~ dw/dx); spring forces positive in compression.
"""

from __future__ import annotations

import os
from typing import Any, Dict, List, Mapping, Optional

import numpy as np

from . import _core
from ._util import AttrDict, dumps
from .errors import FileError

ModalResult = _core.ModalResult


class StaticResult(AttrDict):
    """Dict of numpy arrays (keys as attributes too): ``node_x``, ``node_beam``, ``displacement``
    (n_nodes, 3: u, w, theta), ``spring_forces``, ``spring_names``, ``reactions`` [(dof, force)],
    ``element_x``, ``normal_force``, ``shear_force``, ``bending_moment`` (n_elements, 2 ends),
    ``max_abs_moment``, ``max_abs_deflection``, ``beam_names``."""


class Model:
    """A beam model. Either build it::

        m = Model(gravity=9.81)
        m.add_beam("pile", length=74.0, element_size=1.0,
                   material=dict(youngs_modulus=205e9, poisson=0.3, density=7850.0),
                   section=dict(kind="tube", diameter=8.0, thickness=0.08))
        m.add_support("pile", at=0.0, kind="pinned")
        m.add_spring("saddle", "pile", at=37.0, dof="w", stiffness=1.1e9)

    or load one: ``Model.from_toml("model.toml")`` / ``Model.from_dict({...})``. Each ``add_*`` takes the
    fields of the corresponding TOML table (``[[beam]]``, ``[[support]]``, ``[[spring]]``, ``[[mass]]``,
    ``[[load]]``, ...), so every option of the file format is available.
    """

    def __init__(self, gravity: float = 0.0):
        self._d: Dict[str, Any] = {"gravity": float(gravity), "beam": []}
        self._toml: Optional[str] = None
        self._core: Optional[Any] = None

    @classmethod
    def from_toml(cls, path: "os.PathLike[str] | str") -> "Model":
        try:
            with open(os.fspath(path), encoding="utf-8") as fh:
                text = fh.read()
        except OSError as exc:
            raise FileError(f"{path}: cannot read: {exc.strerror or exc}", os.fspath(path)) from None
        m = cls()
        m._toml = text
        m._core = _core.beam_model_from_toml(text)
        return m

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "Model":
        m = cls()
        m._d = dict(d)
        return m

    def _add(self, table: str, fields: Dict[str, Any]) -> "Model":
        if self._toml is not None:
            raise ValueError("a model loaded from TOML cannot be extended; use from_dict")
        self._d.setdefault(table, []).append({k: v for k, v in fields.items() if v is not None})
        self._core = None
        return self

    def add_beam(self, name: str, length: float, element_size: float, material: Mapping[str, Any],
                 section: Mapping[str, Any], theory: str = "timoshenko", **more: Any) -> "Model":
        return self._add("beam", dict(name=name, length=length, element_size=element_size, theory=theory,
                                      material=dict(material), section=dict(section), **more))

    def add_support(self, beam: str, at: float, kind: str = "pinned", **more: Any) -> "Model":
        return self._add("support", dict(beam=beam, at=at, kind=kind, **more))

    def add_spring(self, name: str, beam: str, at: float, dof: str, stiffness: float, **more: Any) -> "Model":
        return self._add("spring", dict(name=name, beam=beam, at=at, dof=dof, stiffness=stiffness, **more))

    def add(self, table: str, **fields: Any) -> "Model":
        """Adds an entry to any array-of-tables of the schema (``mass``, ``load``, ``distributed_load``,
        ``foundation``, ``prescribed``, ``damper``, ``mesh_point``, ...)."""
        return self._add(table, fields)

    def to_dict(self) -> Dict[str, Any]:
        return dict(self._d)

    def _assembled(self) -> Any:
        if self._core is None:
            self._core = _core.beam_model_from_json(dumps(self._d, "model"))
        return self._core

    @property
    def n_dof(self) -> int:
        return self._assembled().n_dof

    def modal(self, n: int) -> "ModalResult":
        """The lowest ``n`` modes (rigid-body modes included and flagged): ``omega`` (rad/s),
        ``frequency_hz``, ``rigid``, ``shapes`` (n, n_nodes, 3; mass-normalised), ``node_x``,
        ``node_beam``, ``beam_names``, ``to_hdf5(path)``."""
        return self._assembled().modal(int(n))

    def static(self) -> StaticResult:
        """Static deflection, spring forces and internal forces (see :class:`StaticResult`)."""
        return StaticResult(self._assembled().static_solve())


def mode_shape(result: "ModalResult", mode: int, beam: Optional[str] = None, component: str = "w"):
    """(x, values) of one mode's component (``u``, ``w`` or ``theta``) along one beam (0-based mode)."""
    comp = {"u": 0, "w": 1, "theta": 2}[component]
    names: List[str] = list(result.beam_names)
    b = 0 if beam is None else names.index(beam)
    sel = np.asarray(result.node_beam) == b
    return np.asarray(result.node_x)[sel], np.asarray(result.shapes)[mode, sel, comp]


__all__ = ["Model", "ModalResult", "StaticResult", "mode_shape"]
