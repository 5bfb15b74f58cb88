"""Small helpers shared by the submodules."""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from .errors import InputError


def jsonable(value: Any, argument: str) -> Any:
    """Converts numpy arrays/scalars and nested containers into JSON-ready Python objects, dropping
    ``None`` values of dicts (absent optional fields)."""
    if isinstance(value, dict):
        return {str(k): jsonable(v, f"{argument}.{k}" if argument else str(k))
                for k, v in value.items() if v is not None}
    if isinstance(value, (list, tuple)):
        return [jsonable(v, f"{argument}[{i}]") for i, v in enumerate(value)]
    if isinstance(value, np.ndarray):
        if np.iscomplexobj(value):
            raise InputError(f"{argument}: complex values are not accepted here", argument)
        return jsonable(value.tolist(), argument)
    if isinstance(value, (np.floating, float)) and not isinstance(value, bool):
        if not math.isfinite(value):
            # JSON has no NaN or infinity: name the field here rather than fail on a parser message
            raise InputError(f"{argument}: {float(value)} is not a finite number", argument)
        return float(value)
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.bool_,)):
        return bool(value)
    if isinstance(value, (bool, int, float, str)):
        return value
    raise InputError(f"{argument}: cannot use a value of type {type(value).__name__}", argument)


def dumps(value: Any, argument: str) -> str:
    # non-finite numbers are refused by jsonable with the field's name
    # the fields of a table are named from its keys (beam[0].length, system.mass[0][0])
    return json.dumps(jsonable(value, "" if isinstance(value, dict) else argument), allow_nan=False)


def matrix(value: Any, argument: str) -> np.ndarray:
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{argument}: not a numeric matrix ({exc})", argument) from None
    if a.ndim == 0:
        a = a.reshape(1, 1)
    if a.ndim != 2:
        raise InputError(f"{argument}: expected a 2-D matrix, got shape {a.shape}", argument)
    return a


class AttrDict(dict):
    """A dict whose keys are also attributes (results: ``r.moment`` or ``r["moment"]``)."""

    def __getattr__(self, name: str) -> Any:
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None
