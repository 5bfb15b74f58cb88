"""Exceptions raised by shipcargo.

Hierarchy::

    ShipcargoError
     +-- InputError (also a ValueError)       bad argument / field; ``.argument`` names it
     +-- FileError (also an OSError)          a file could not be read or written; ``.filename``
     +-- SolverError (also a RuntimeError)    a computation failed (singular system, ...)
          +-- ConvergenceError                 Newton did not converge; diagnostics as attributes
"""

from __future__ import annotations

from typing import Any, Optional


class ShipcargoError(Exception):
    """Base class of all shipcargo errors."""


class InputError(ShipcargoError, ValueError):
    """An argument or input field is invalid. ``argument`` names it (e.g. ``"system.mass"``,
    ``"nonlinear[0].stiffness"``, ``"prefix"``)."""

    def __init__(self, message: str, argument: Optional[str] = None):
        super().__init__(message)
        self.argument = argument


class FileError(ShipcargoError, OSError):
    """A file could not be read or written."""

    def __init__(self, message: str, filename: Optional[str] = None):
        ShipcargoError.__init__(self, message)
        self.filename = filename

    def __str__(self) -> str:  # OSError's own __str__ would print an errno tuple
        return str(self.args[0]) if self.args else ""


class SolverError(ShipcargoError, RuntimeError):
    """A computation could not produce a result (singular dynamic stiffness, factorisation failure)."""


class ConvergenceError(SolverError):
    """Newton (or an eigensolver) did not converge.

    Attributes (None where not applicable): ``omega`` (rad/s), ``iterations``, ``residual_norm``
    (scaled), ``last_step_norm``, ``damping`` (line-search factor of the last step), ``reason``;
    ``diagnostics`` holds them all as a dict.
    """

    def __init__(self, message: str, **diagnostics: Any):
        super().__init__(message)
        self.diagnostics = dict(diagnostics)
        self.omega = diagnostics.get("omega")
        self.iterations = diagnostics.get("iterations")
        self.residual_norm = diagnostics.get("residual_norm")
        self.last_step_norm = diagnostics.get("last_step_norm")
        self.damping = diagnostics.get("damping")
        self.reason = diagnostics.get("reason")


__all__ = ["ShipcargoError", "InputError", "FileError", "SolverError", "ConvergenceError"]
