"""Bad input from Python: every case raises one of the package's exceptions (never a crash or a
PanicException), and docs/bad-input-python.md is the table this test produces (it fails when the document
differs; SHIPCARGO_UPDATE_DOCS=1 rewrites it)."""

import math
import os

import pytest

import shipcargo
from shipcargo import beam, hbm, hydro, scenario, vessel

from conftest import ROOT

BASE = ROOT / "data" / "scenarios" / "base-case.toml"


def _pile(**over):
    m = beam.Model(gravity=9.81)
    fields = dict(length=74.0, element_size=1.0, material=dict(youngs_modulus=205e9, poisson=0.3, density=7850.0),
                  section=dict(kind="tube", diameter=8.0, thickness=0.08))
    fields.update(over)
    m.add_beam("pile", **fields)
    m.add_spring("s", "pile", at=37.0, dof="w", stiffness=1.1e9)
    return m


def _scenario_file(tmp, old, new):
    text = BASE.read_text().replace('"../reference-vessel/', f'"{ROOT / "data" / "reference-vessel"}/')
    assert old in text
    p = tmp / "s.toml"
    p.write_text(text.replace(old, new, 1))
    return p


def cases(tmp):
    duff = dict(mass=[[1.0]], damping=[[0.05]], stiffness=[[1.0]],
                nonlinear=[dict(type="cubic_spring", direction=[1.0], stiffness=0.1)],
                excitation=dict(cos=[0.18]))
    return [
        ("beam length NaN", "beam.Model.add_beam(length=nan).static()", lambda: _pile(length=math.nan).static()),
        ("negative element size", "beam.Model.add_beam(element_size=-1).static()",
         lambda: _pile(element_size=-1.0).static()),
        ("huge mesh", "beam.Model.add_beam(element_size=1e-9).static()", lambda: _pile(element_size=1e-9).static()),
        ("missing model file", "beam.Model.from_toml('nothing.toml')", lambda: beam.Model.from_toml(tmp / "nothing.toml")),
        ("mass matrix with NaN", "hbm.System(mass=[[nan]], ...)",
         lambda: hbm.System(**{**duff, "mass": [[math.nan]]}).solve(1.0)),
        ("negative mass", "hbm.System(mass=[[-1]], ...)", lambda: hbm.System(**{**duff, "mass": [[-1.0]]}).solve(1.0)),
        ("unknown nonlinear element type", "hbm.System(nonlinear=[{type: 'magic'}])",
         lambda: hbm.System(**{**duff, "nonlinear": [dict(type="magic", direction=[1.0])]}).solve(1.0)),
        ("harmonics beyond the memory limit", "hbm.System(...).solve(1.0, harmonics=400000, samples=800001)",
         lambda: hbm.System(**duff).solve(1.0, harmonics=400000, samples=800001)),
        ("missing WAMIT files", "hydro.read_wamit('nothing')", lambda: hydro.read_wamit(tmp / "nothing")),
        ("missing scenario", "scenario.load('nothing.toml')", lambda: scenario.load(tmp / "nothing.toml")),
        ("unknown mode", "scenario.load(path, mode='sideways')", lambda: scenario.load(BASE, mode="sideways")),
        ("negative wave frequency", "Scenario.run(omega=-1, amplitude=1)",
         lambda: scenario.load(BASE).run(omega=-1.0, amplitude=1.0, stability=False)),
        ("unknown sweep parameter", "Scenario.sweep(0.5, 0.6, 0.05, parameter='heading')",
         lambda: scenario.load(BASE, linear=True).sweep(0.5, 0.6, 0.05, parameter="heading", omega=0.6, progress=False)),
        ("sweep with from = to", "Scenario.sweep(0.6, 0.6, 0.01)",
         lambda: scenario.load(BASE, linear=True).sweep(0.6, 0.6, 0.01, progress=False)),
        ("saddle off its beam", "scenario.load(file with saddle at = 80 m on a 74 m pile)",
         lambda: scenario.load(_scenario_file(tmp, "at = 37.0", "at = 80.0"))),
        ("saddle friction without its shear stiffness", "scenario.load(file with friction = 0.2 on a saddle)",
         lambda: scenario.load(_scenario_file(tmp, "at = 37.0\n", "at = 37.0\nfriction = 0.2\nhull_z = 8.0\ncargo_z = -4.0\n"))),
        ("unknown key in [vessel]", "vessel.load(file with [vessel] speed = 12)",
         lambda: vessel.load(_scenario_file(tmp, "heading_deg = 180", "heading_deg = 180\nspeed = 12.0"))),
        ("unknown top-level key", "vessel.load(file with top-level speed = 12)",
         lambda: vessel.load(_scenario_file(tmp, "gravity = 9.81", "gravity = 9.81\nspeed = 12.0"))),
        ("moment envelope of an unknown beam", "Run.moment_envelope('deckhouse')",
         lambda: scenario.load(BASE, linear=True).run(stability=False).moment_envelope("deckhouse")),
        ("unwritable HDF5 output", "Run.to_hdf5('<tmp>/no/such/dir/r.h5')",
         lambda: scenario.load(BASE, linear=True).run(stability=False).to_hdf5(tmp / "no" / "such" / "dir" / "r.h5")),
    ]


def test_bad_input_table(tmp_path):
    rows = []
    for i, (what, call, f) in enumerate(cases(tmp_path), start=1):
        with pytest.raises(shipcargo.ShipcargoError) as e:
            f()
        err = e.value
        kind = type(err).__name__
        detail = (f"argument={err.argument!r}" if getattr(err, "argument", None) is not None
                  else f"filename=<tmp>/..." if getattr(err, "filename", None) else "")
        msg = str(err).replace(str(tmp_path), "<tmp>").replace(str(ROOT), "<root>").replace("|", "\\|")
        rows.append(f"| {i} | {what} | `{call}` | `{kind}` {detail} | {msg} |")
    table = (
        "# Bad input from Python\n\n"
        "Every row is run by `python/tests/test_bad_input.py`, which fails when this file differs from what the "
        "package raises (`SHIPCARGO_UPDATE_DOCS=1` rewrites it). The command line's table: "
        "[bad-input.md](bad-input.md).\n\n"
        "| # | input | call | exception | message |\n|---|---|---|---|---|\n" + "\n".join(rows) + "\n"
    )
    doc = ROOT / "docs" / "bad-input-python.md"
    if os.environ.get("SHIPCARGO_UPDATE_DOCS"):
        doc.write_text(table)
    assert doc.read_text() == table, "docs/bad-input-python.md is out of date: SHIPCARGO_UPDATE_DOCS=1 pytest"
    assert len(rows) >= 15
