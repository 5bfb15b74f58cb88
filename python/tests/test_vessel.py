"""shipcargo.vessel: the flexible hull of a scenario file, from Python."""

import numpy as np
import pytest

import shipcargo
from shipcargo import vessel

from conftest import ROOT

SCENARIO = ROOT / "data" / "examples" / "vessel" / "reference-vessel.toml"


@pytest.fixture(scope="module")
def ship():
    return vessel.load(SCENARIO)


def test_rao_follows_the_database_in_long_waves(ship):
    r = ship.rao(np.array([0.2, 0.3, 0.6, 1.0]))
    assert r.heave.dtype == np.complex128 and r.heave.shape == (4,)
    # Long waves: the hull heaves with the wave (|heave| -> 1) like the rigid-body RAO.
    assert abs(abs(r.heave[0]) / abs(r.database_heave[0]) - 1) < 0.01
    assert abs(r.heave[0]) == pytest.approx(1.0, abs=0.03)
    # Bow-down pitch lags the crest at the reference point by about 90 degrees in long head waves.
    assert np.degrees(np.angle(r.pitch[0])) == pytest.approx(-90.0, abs=3.0)


def test_wave_moment_along_the_hull_contains_the_midship_value(ship):
    r = ship.rao([0.6])
    w = ship.wave_moment(0.6)
    mid = np.argmin(np.abs(w.x - 0.0))
    assert abs(w.moment[mid] - r.midship_moment[0]) < 1e-9 * abs(r.midship_moment[0])
    # Free ends carry no bending moment.
    assert abs(w.moment[0]) < 1e-3 * np.abs(w.moment).max()


def test_modes_dry_frozen_and_self_consistent(ship):
    dry = ship.modes(3, dry=True)
    frozen = ship.modes(3, omega=5.0)
    wet = ship.modes(3)
    assert np.all(wet.omega < dry.omega) and np.all(frozen.omega < dry.omega)
    assert wet.converged.all() and (wet.iterations >= 1).all()
    assert wet.shape_w.shape == (3, len(wet.x))
    with pytest.raises(shipcargo.InputError):
        ship.modes(3, omega=5.0, dry=True)


def test_still_water_balances_weight_and_buoyancy(ship):
    s = ship.still_water()
    assert s.weight == pytest.approx(s.buoyancy, rel=1e-6)
    assert s.moment.shape == s.x.shape == s.deflection.shape
    assert abs(s.moment[0]) < 1e-3 * np.abs(s.moment).max()


def test_bad_scenarios_raise_input_errors(tmp_path):
    ref = ROOT / "data" / "reference-vessel"
    p = tmp_path / "s.toml"
    p.write_text(f'[vessel]\nstations = "{ref / "stations.csv"}"\nhydro = "{ref / "mc_like"}"\nheading_deg = 90\n')
    with pytest.raises(shipcargo.InputError) as e:
        vessel.load(p)
    assert e.value.argument == "vessel.heading_deg"
    with pytest.raises(shipcargo.FileError):
        vessel.load(tmp_path / "missing.toml")
    with pytest.raises(shipcargo.InputError) as e:
        vessel.load(SCENARIO).rao([5.0])
    assert e.value.argument == "omega"


def test_plots(ship, tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    from shipcargo import plot

    axes = plot.vessel_rao(ship.rao(np.linspace(0.2, 1.5, 14)), "pitch")
    assert "pitch" in axes[0].get_ylabel()
    ax = plot.bending_moment(ship.still_water(), ship.wave_moment(0.6), wave_amplitude=3.0)
    assert "MN m" in ax.get_ylabel()
    ax.figure.savefig(tmp_path / "m.png")


def test_a_scenario_with_cargo_loads_the_loaded_ship():
    # The base case carries 4 piles (74 m, D 8 m, t 80 mm, steel): the loaded ship counts their weight once,
    # and its ballast is trimmed so that weight equals buoyancy.
    loaded = vessel.load(ROOT / "data" / "scenarios" / "base-case.toml").loading
    pile = 7850.0 * np.pi / 4 * (8.0**2 - 7.84**2) * 74.0 * 9.81
    assert loaded["cargo_n"] == pytest.approx(4 * pile, rel=1e-9)
    assert loaded["weight_n"] == pytest.approx(loaded["buoyancy_n"], rel=1e-6)
