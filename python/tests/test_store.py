"""Results written from Python and read back with h5py, field by field, against the in-memory values."""

import h5py
import numpy as np
import pytest

from shipcargo import hbm
from shipcargo.errors import FileError, InputError


@pytest.fixture(scope="module")
def branch():
    s = hbm.System([[1.0, 0.0], [0.0, 1.0]], [[0.06, -0.03], [-0.03, 0.06]], [[2.0, -1.0], [-1.0, 2.0]],
                   nonlinear=[dict(type="cubic_spring", direction=[1.0, 0.0], stiffness=0.5)],
                   excitation=dict(cos=[0.0, 0.1]))
    return s.continue_frequency(0.5, 2.0, 0.02, harmonics=5, samples=64)


def test_branch_hdf5_field_by_field(branch, tmp_path):
    p = tmp_path / "branch.h5"
    branch.to_hdf5(p)
    with h5py.File(p, "r") as f:
        assert f.attrs["kind"] == "hbm_branch" and f.attrs["format"] == "shipcargo"
        assert f.attrs["harmonics"] == 5 and f.attrs["samples"] == 64 and f.attrs["n_dof"] == 2
        assert f.attrs["n_points"] == len(branch)
        assert f.attrs["termination"] == branch.termination == "reached_end"
        for name, units in [("omega", "rad/s"), ("coefficients", "DOF units"), ("amplitude", "DOF units"),
                            ("peak", "DOF units"), ("floquet_exponents", "1/s"), ("newton_iterations", "1"),
                            ("residual_norm", "force units")]:
            assert f[name].attrs["units"] == units, name
            assert f[name].attrs["description"]
        # exact equality: HDF5 stores the same doubles
        np.testing.assert_array_equal(f["omega"][()], branch.omega)
        np.testing.assert_array_equal(f["coefficients"][()], branch.coefficients)
        np.testing.assert_array_equal(f["amplitude"][()], branch.amplitude)
        np.testing.assert_array_equal(f["peak"][()], branch.peak)
        np.testing.assert_array_equal(f["stable"][()], branch.stable)
        assert f["stable"].dtype == np.bool_
        np.testing.assert_array_equal(f["floquet_exponents"][()], branch.floquet_exponents)
        assert f["floquet_exponents"].dtype == np.complex128
        np.testing.assert_array_equal(f["newton_iterations"][()], branch.newton_iterations)
        np.testing.assert_array_equal(f["residual_norm"][()], branch.residual_norm)
        np.testing.assert_array_equal(f["step_size"][()], branch.step)
        assert f["coefficients"].shape == (len(branch), 2, 11)
        # amplitude is derivable from the stored coefficients: sqrt(Qc1^2 + Qs1^2)
        c = f["coefficients"][()]
        np.testing.assert_allclose(f["amplitude"][()], np.hypot(c[:, :, 1], c[:, :, 2]), rtol=1e-12)
        folds = f["folds"]
        assert len(folds["omega"]) == len(branch.folds)
        for i, fold in enumerate(branch.folds):
            assert folds["omega"][i] == fold["omega"]
            assert folds["point_index"][i] == fold["index"]
            np.testing.assert_array_equal(folds["amplitude"][i], fold["amplitude"])
        sc = f["stability_changes"]
        assert [k.decode() for k in sc["kind"][()]] == [c["kind"] for c in branch.stability_changes]
        assert list(sc["becomes_stable"][()]) == [int(c["becomes_stable"]) for c in branch.stability_changes]
        # solver settings as attributes
        assert f.attrs["continuation_step"] == 0.02
        assert f.attrs["hbm_formulation"] == "condensed"


def test_solution_hdf5(tmp_path):
    s = hbm.System([[1.0]], [[0.05]], [[1.0]], nonlinear=[dict(type="cubic_spring", direction=[1.0], stiffness=0.1)],
                   excitation=dict(cos=[0.18]))
    sol = s.solve(0.7, harmonics=3)
    sol.to_hdf5(tmp_path / "s.h5")
    with h5py.File(tmp_path / "s.h5", "r") as f:
        assert f.attrs["kind"] == "hbm_solution"
        assert f["omega"][()] == 0.7 and f["omega"].attrs["units"] == "rad/s"
        np.testing.assert_array_equal(f["coefficients"][()], sol.coefficients)
        assert bool(f.attrs["stable"]) == sol.stable
        assert f.attrs["residual_norm"] == sol.residual_norm


def test_write_errors(branch, tmp_path):
    with pytest.raises(FileError) as info:
        branch.to_hdf5(tmp_path / "no-such-dir" / "b.h5")
    assert isinstance(info.value, OSError)
    # a failed write leaves no temporary file behind
    assert list(tmp_path.iterdir()) == []
    from shipcargo import hydro

    branch.to_hdf5(tmp_path / "b.h5")
    with pytest.raises(InputError) as info:
        hydro.load(tmp_path / "b.h5")
    assert "hbm_branch" in str(info.value) and info.value.argument == "path"
