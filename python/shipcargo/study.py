"""Parametric and Monte Carlo studies over a scenario (docs/study-schema.md).

:func:`run` runs a study file on this machine (the CLI's ``shipcargo study``, one thread per core);
:func:`run_dask` sends the cases to a ``dask.distributed`` cluster and writes the same HDF5 file on the
client; :func:`open_dataset` opens a finished study's labelled arrays with xarray.

Dask is needed only for :func:`run_dask`. Its workers must see the study file, the base scenario and the
scenario's data files (hull stations, hydrodynamic database) at the same paths as the client: a shared
file system, or the same container image with the data in it.
"""

from __future__ import annotations

import json
import os
import sys
import time
from dataclasses import dataclass
from typing import Any, Callable, Optional

from . import _core

__all__ = ["Summary", "case_names", "run", "run_dask", "open_dataset", "design"]


@dataclass(frozen=True)
class Summary:
    """How a study ended: cases in the study, found in the file already (resume), completed and failed
    now, wall time in seconds."""

    total: int
    skipped: int
    completed: int
    failed: int
    wall_time_s: float


def _path(study: "os.PathLike[str] | str") -> str:
    return os.path.abspath(os.fspath(study))


def case_names(study: "os.PathLike[str] | str") -> list[str]:
    """The study's case names in order (``case-000000``, ...); checks the study file."""
    return _core.study_case_names(_path(study))


def run(study: "os.PathLike[str] | str", out: "os.PathLike[str] | str", jobs: Optional[int] = None,
        resume: bool = False) -> Summary:
    """Runs every case on this machine with ``jobs`` threads (default: every core) into the HDF5 file
    ``out``; with ``resume`` an interrupted study is finished (its completed cases are kept)."""
    total, skipped, completed, failed, wall = _core.study_run(_path(study), os.fspath(out), jobs, resume)
    return Summary(total, skipped, completed, failed, wall)


def _run_case(study: str, index: int) -> str:
    # The task a Dask worker runs: one case, its record as JSON (a failed case is a record, not an error).
    return _core.study_run_case(study, index)


def run_dask(study: "os.PathLike[str] | str", client: Any, out: "os.PathLike[str] | str",
             resume: bool = False, progress: "bool | Callable[[int, int], Any]" = True) -> Summary:
    """Runs the study's cases on the workers of the ``dask.distributed`` ``client`` and writes ``out`` on
    the client, as :func:`run` would (the same groups, values and labelled arrays).

    Each worker runs whole cases and returns their records; the client journals each record as it arrives
    (crash-safe, as the CLI's), so an interrupted run (Ctrl-C, a lost client) is finished with
    ``resume=True``. ``progress``: True prints a line per finished case on a terminal, a callable gets
    ``(done, total)``."""
    from distributed import as_completed

    path = _path(study)
    t0 = time.perf_counter()
    writer = _core.StudyWriter(path, os.fspath(out), resume)
    pending = writer.pending()
    total, skipped = writer.n_cases, writer.skipped
    futures = client.map(_run_case, [path] * len(pending), pending, pure=False)
    completed = failed = 0
    show = progress is True and sys.stderr.isatty()
    try:
        for fut in as_completed(futures):
            record = fut.result()
            writer.record(record)
            if json.loads(record)["status"] == "complete":
                completed += 1
            else:
                failed += 1
            done = skipped + completed + failed
            if callable(progress):
                progress(done, total)
            elif show:
                print(f"\r{done}/{total} cases", end="", file=sys.stderr, flush=True)
    except BaseException:
        for f in futures:
            f.cancel()
        writer.merge()
        raise
    if show:
        print(file=sys.stderr)
    writer.finish()
    return Summary(total, skipped, completed, failed, time.perf_counter() - t0)


def open_dataset(out: "os.PathLike[str] | str"):
    """The labelled arrays of a finished study as an ``xarray.Dataset`` (engine h5netcdf): every result
    over the grid axes, ``sample`` and the variants, per-saddle results with a ``saddle`` axis."""
    import xarray as xr

    return xr.open_dataset(os.fspath(out), engine="h5netcdf")


def design(design_file: "os.PathLike[str] | str", jobs: Optional[int] = None) -> dict:
    """The sea-fastening design search of a design file (``shipcargo design``; docs/study-schema.md):
    ``{"chosen": design or None, "pareto": [...], "evaluations": [...], "wall_time_s"}``, each design a dict
    with ``saddles``, ``stiffness`` (N/m), ``first``/``last`` (m on the cargo), ``lashing_pretension``,
    ``saddle_force_max`` (N), ``bending_stress_max`` (Pa), ``feasible``, ``stage``, ``error``."""
    return json.loads(_core.design_run(_path(design_file), jobs))
