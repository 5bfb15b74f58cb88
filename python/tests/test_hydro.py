"""Reference vessel: WAMIT files and the Capytaine NetCDF of the same solve give the same database after
conversion (independent import paths: Rust WAMIT reader vs xarray + Python Capytaine conversion)."""

import numpy as np
import pytest
import xarray as xr

from shipcargo import hydro
from shipcargo.errors import FileError, InputError

RTOL = 1e-6


def rel(a, b):
    a, b = np.asarray(a), np.asarray(b)
    s = np.max(np.abs(b))
    return np.max(np.abs(a - b)) / s if s else np.max(np.abs(a))


@pytest.fixture(scope="module")
def both():
    import pathlib

    d = pathlib.Path(__file__).resolve().parents[2] / "data" / "reference-vessel"
    w = hydro.read_wamit(d / "mc_like")
    with xr.open_dataset(d / "mc_like.nc") as ds:
        c = hydro.from_capytaine(ds.load())
    return w, c


def test_wamit_and_capytaine_agree(both):
    w, c = both
    assert rel(w.omega, c.omega) < RTOL
    np.testing.assert_array_equal(w.heading, c.heading)
    np.testing.assert_array_equal(w.dofs, c.dofs)
    assert list(np.nonzero(w.dofs)[0]) == [0, 2, 4]  # surge, heave, pitch
    assert w.rho == c.rho and w.g == c.g and w.depth == c.depth == np.inf
    for i in (0, 2, 4):
        for j in (0, 2, 4):
            for q in ("added_mass", "damping"):
                a, b = getattr(w, q)[:, i, j], getattr(c, q)[:, i, j]
                # off-diagonal surge-heave terms are tiny for a fore-aft symmetric-ish hull: scale by the
                # diagonal so round-off of a near-zero entry does not dominate
                scale = np.sqrt(np.max(np.abs(getattr(c, q)[:, i, i])) * np.max(np.abs(getattr(c, q)[:, j, j])))
                assert np.max(np.abs(a - b)) / scale < RTOL, (q, i, j)
    assert rel(w.hydrostatic, c.hydrostatic) < RTOL
    for d in (0, 2, 4):
        assert rel(w.excitation[:, :, d], c.excitation[:, :, d]) < RTOL, d


def test_physics_sanity(both):
    w, _ = both
    # heave added mass and damping positive; hydrostatic C33 = rho g A_wp > 0
    assert np.all(w.added_mass[:, 2, 2] > 0) and np.all(w.damping[:, 2, 2] >= 0)
    assert w.hydrostatic[2, 2] > 0
    # long waves: heave excitation -> C33 (the hull follows the wave), phase -> 0 (e^{+iwt})
    x3 = w.excitation[1, 0, 2]
    assert abs(x3) == pytest.approx(w.hydrostatic[2, 2], rel=0.05)
    assert abs(np.angle(x3)) < 0.1


def test_rao_long_wave_limit(both):
    w, _ = both
    m = 32581674.19935144  # displaced mass of the reference vessel (rho * volume), as in its NetCDF attrs
    r = w.rao(mass=m, centre_of_gravity=[3.2511908, 0.0, 3.0], radii_of_gyration=[15.0, 45.0, 45.0])
    heave = np.abs(r.values[1, 0, 2])
    assert heave == pytest.approx(1.0, abs=0.05)  # heave RAO -> 1 in long waves


def test_save_load_round_trip(both, tmp_path):
    w, _ = both
    w.save(tmp_path / "db.h5")
    b = hydro.load(tmp_path / "db.h5")
    for q in ("omega", "heading", "added_mass", "damping", "hydrostatic", "excitation"):
        np.testing.assert_array_equal(getattr(b, q), getattr(w, q))
    import h5py

    with h5py.File(tmp_path / "db.h5", "r") as f:
        assert f.attrs["kind"] == "hydro_database"
        assert f["added_mass"].shape == (len(w.omega), 6, 6)
        assert f["omega"].attrs["units"] == "rad/s" and f["heading"].attrs["units"] == "rad"
        assert "exp(+i omega t)" in f.attrs["time_convention"]
        np.testing.assert_array_equal(f["excitation"][()], w.excitation)


def test_fit_reproduces_moments(both):
    w, _ = both
    import pathlib

    lines = [ln for ln in (pathlib.Path(__file__).resolve().parents[2] / "data" / "reference-vessel"
                           / "stations.csv").read_text().splitlines() if ln.strip() and not ln.startswith("#")]
    col = lines[0].split(",").index("x_m")
    x = [float(ln.split(",")[col]) for ln in lines[1:]]
    fit = w.fit_distributions(x, 0.6)
    a = fit.added_mass
    assert np.all(a.per_metre > 0)
    A = w.added_mass_at(0.6)
    # integral of a33 equals A33 (trapezoid of the piecewise-linear distribution)
    assert np.trapezoid(a.per_metre, a.x) == pytest.approx(A[2, 2], rel=1e-6)


def test_bad_inputs(tmp_path, both):
    with pytest.raises(FileError):
        hydro.read_wamit(tmp_path / "nothing-here")
    bad = tmp_path / "bad.1"
    bad.write_text("  1.0  3  3  abc 1.0\n")
    with pytest.raises(InputError) as info:
        hydro.read_wamit([bad])
    assert info.value.argument == "prefix" and "bad.1" in str(info.value)
    w, _ = both
    with pytest.raises(InputError) as info:
        w.added_mass_at(5.0)
    assert info.value.argument == "omega"
    with pytest.raises(InputError) as info:
        w.rao(np.eye(5))
    assert info.value.argument == "mass_matrix"
    with pytest.raises(InputError):
        hydro.read_wamit(tmp_path / "x", first_column="hertz")


def test_pressure_distribution_reproduces_its_target(both):
    import pathlib

    w, _ = both
    lines = [ln for ln in (pathlib.Path(__file__).resolve().parents[2] / "data" / "reference-vessel"
                           / "stations.csv").read_text().splitlines() if ln.strip() and not ln.startswith("#")]
    head = lines[0].split(",")
    rows = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    x, b, t = (rows[:, head.index(c)] for c in ("x_m", "breadth_m", "draught_m"))
    p = w.pressure_distribution(x, b, t, 0.6, np.pi, "heave")
    target = w.excitation_at(0.6, np.pi)[2]
    assert p.target == pytest.approx(complex(target))
    assert abs(p.heave_force - target) / abs(target) < 1e-9
    assert p.k == pytest.approx(0.6**2 / w.g, rel=1e-12)  # deep water dispersion
    assert abs(np.sum(p.nodal_force) - p.heave_force) / abs(p.heave_force) < 1e-9
    with pytest.raises(InputError) as info:
        w.pressure_distribution(x, b, t, 0.6, np.pi, "roll")
    assert info.value.argument == "variant"


def test_capytaine_limit_rows_become_zero_and_infinite_added_mass(both, vessel_dir):
    """Capytaine returns omega = 0 and omega = inf as ordinary rows; they must land in added_mass_zero /
    added_mass_infinite, and agree with the WAMIT file's PER = -1 / PER = 0 rows of the same solve."""
    w, _ = both
    assert w.added_mass_zero is not None and w.added_mass_infinite is not None
    index = {"Surge": 0, "Sway": 1, "Heave": 2, "Roll": 3, "Pitch": 4, "Yaw": 5}
    with xr.open_dataset(vessel_dir / "mc_like.nc") as ds:
        ds = ds.load()

    def limit_row(a6, omega):
        row = ds.isel(omega=[0]).copy(deep=True).assign_coords(omega=[omega])
        for i in row.influenced_dof.values:
            for j in row.radiating_dof.values:
                row["added_mass"].loc[dict(influenced_dof=i, radiating_dof=j)] = a6[index[i], index[j]]
                row["radiation_damping"].loc[dict(influenced_dof=i, radiating_dof=j)] = 0.0
        return row

    extended = xr.concat(
        [limit_row(w.added_mass_infinite, np.inf), ds, limit_row(w.added_mass_zero, 0.0)],
        dim="omega",
        data_vars="minimal",
        coords="minimal",
        compat="override",
    )
    c = hydro.from_capytaine(extended)
    assert rel(c.omega, w.omega) < RTOL
    assert rel(c.added_mass_zero, w.added_mass_zero) < RTOL
    assert rel(c.added_mass_infinite, w.added_mass_infinite) < RTOL
    # the two limits differ by far more than the tolerance (a swap would be caught)
    assert rel(w.added_mass_zero, w.added_mass_infinite) > 0.1
