"""Saddle friction from Python: the run's friction summary, time series and plot, and its HDF5 record."""

import numpy as np
import pytest

import shipcargo
from shipcargo import scenario

from conftest import ROOT

MU = 0.1


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    text = (ROOT / "data" / "scenarios" / "base-case-stoppers.toml").read_text()
    text = text.replace('"../reference-vessel/', f'"{ROOT / "data" / "reference-vessel"}/')
    text = text.replace(
        "stiffness = 1.1e9\n",
        f"stiffness = 1.1e9\nfriction = {MU}\ntangential_stiffness = 1.0e8\nhull_z = 8.0\ncargo_z = -4.0\n",
    )
    p = tmp_path_factory.mktemp("friction") / "s.toml"
    p.write_text(text)
    return scenario.load(p).run(stability=False)


def test_friction_force_stays_within_mu_times_the_normal_force(run):
    for i, s in enumerate(run["saddles"]):
        f = run.friction_samples(s["name"])
        assert len(f.t) == len(f.force) == len(f.state)
        # at the run's own samples the interpolated series is the sample itself
        assert np.allclose(run.friction_force(s["name"], f.t), f.force, rtol=0, atol=1e-9 * np.abs(f.force).max())
        normal = run.saddle_force(f.t)[i]
        assert np.all(np.abs(f.force) <= MU * np.maximum(normal, 0.0) + 1e-6 * MU * normal.max())
        assert s["friction_force_max"] == pytest.approx(f.force.max()) and s["stick_fraction"] + s["slip_fraction"] + s["open_fraction"] == pytest.approx(1.0)
        slip = [j for j, st in enumerate(f.state) if st == "slip"]
        if slip:
            assert np.allclose(np.abs(f.force[slip]), MU * normal[slip], rtol=1e-2)
    assert any(s["slip_fraction"] > 0 for s in run["saddles"])


def test_slip_moves_only_while_slipping(run):
    name = run["saddles"][2]["name"]
    f = run.friction_samples(name)
    ds = np.diff(np.append(f.slip, f.slip[0]))
    stick = np.array([s == "stick" for s in np.roll(f.state, -1)])
    assert np.abs(ds[stick]).max() == 0.0
    assert np.abs(ds).sum() == pytest.approx(run["saddles"][2]["slip_per_cycle"], rel=1e-9)
    assert run.slip(name, 0.0)[0] == pytest.approx(f.slip[0])


def test_friction_fields_land_in_the_record(run, tmp_path):
    path = tmp_path / "r.h5"
    run.to_hdf5(path)
    rec = shipcargo.open(path)
    v = rec["saddle_friction_force_max"]
    assert np.allclose(np.asarray(v), [s["friction_force_max"] for s in run["saddles"]])
    assert rec["saddle_dissipation_per_cycle"].attrs["units"] == "J"


def test_hysteresis_plot(run):
    import matplotlib

    matplotlib.use("Agg")
    axes = shipcargo.plot.friction_loop(run, run["saddles"][1]["name"])
    assert len(axes[0].lines) >= 1


def test_friction_samples_of_a_frictionless_saddle_is_an_input_error(run):
    with pytest.raises(shipcargo.InputError):
        run.friction_samples("no such saddle")
