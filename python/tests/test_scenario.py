"""shipcargo.scenario: the two-way ship-cargo model from Python."""

import numpy as np
import pytest

import shipcargo
from shipcargo import scenario

from conftest import ROOT

PATH = ROOT / "data" / "examples" / "coupled" / "monopile-two-way.toml"


@pytest.fixture(scope="module")
def steep():
    return scenario.load(PATH).run(omega=0.65, amplitude=6.0), scenario.load(PATH, linear=True).run(0.65, 6.0)


def test_run_summary_and_time_series_agree(steep):
    nl, _ = steep
    t = np.linspace(0.0, nl.period, 2001)
    f = nl.saddle_force(t)
    assert f.shape == (3, t.size)
    for i, s in enumerate(nl.saddles):
        assert f[i].max() == pytest.approx(s["force_max"], rel=2e-3)
        assert f[i].min() == pytest.approx(s["force_min"], abs=2e-3 * s["force_max"])
    # the middle saddle opens: zero force while the opening is positive
    g = nl.saddle_gap(t)
    assert np.all(f[1][g[1] > 0] == 0.0)
    assert nl.saddles[1]["open_fraction"] == pytest.approx(np.mean(g[1] > 0), abs=0.01)


def test_stability_is_reported(steep):
    nl, li = steep
    assert nl["stable"] is True and nl["critical_exponent"][0] < 0
    assert li["stable"] is None


def test_linear_variant_pulls_where_the_contact_opens(steep):
    nl, li = steep
    assert li["linear"] and not nl["linear"]
    assert li.saddle_force(np.linspace(0, li.period, 500))[1].min() < -1e5
    assert sum(s["force"] for s in nl["static"]["saddles"]) == pytest.approx(
        7850.0 * np.pi * (16.0 - 3.92**2) * 74.0 * 9.81, rel=1e-9
    )


def test_hdf5_and_modes(tmp_path, steep):
    import h5py

    nl, _ = steep
    nl.to_hdf5(tmp_path / "r.h5")
    with h5py.File(tmp_path / "r.h5") as f:
        assert f["coefficients"].shape == nl.coefficients.shape
        assert np.array_equal(f["coefficients"][()], nl.coefficients)
    m = scenario.load(PATH).modes(4, dry=True)
    assert np.all((m.hull_energy_fraction > 0) & (m.hull_energy_fraction <= 1))


def test_bad_input():
    with pytest.raises(shipcargo.InputError):
        scenario.load(PATH, mode="sideways")
    ow = scenario.load(PATH, mode="one-way").run()
    assert ow["mode"] == "one-way"
    with pytest.raises(shipcargo.InputError) as e:
        scenario.load(PATH).run(omega=-1.0, amplitude=1.0)
    assert e.value.argument == "waves.omega"


def test_saddle_force_plot(steep, tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    from shipcargo import plot

    nl, li = steep
    ax = plot.saddle_forces(nl, li)
    assert "MN" in ax.get_ylabel()
    ax.figure.savefig(tmp_path / "f.png")
