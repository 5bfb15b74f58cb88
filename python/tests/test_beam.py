"""Beam modal analysis from Python against closed-form Euler-Bernoulli frequencies and mode shapes."""

import numpy as np
import pytest

from shipcargo import beam
from shipcargo.errors import InputError

# thesis Table F.3 strip: L 1.044 m, 23 x 5 mm, rho 7830 kg/m^3, E 205 GPa (bending about the 5 mm side)
L, B, H, RHO, E = 1.044, 0.023, 0.005, 7830.0, 205e9


def strip(supports=("pinned", "pinned"), theory="euler-bernoulli"):
    m = beam.Model()
    m.add_beam("strip", length=L, element_size=L / 60, theory=theory,
               material=dict(youngs_modulus=E, poisson=0.3, density=RHO),
               section=dict(kind="rectangle", width=B, height=H))
    if supports:
        m.add_support("strip", at=0.0, kind=supports[0])
        m.add_support("strip", at=L, kind=supports[1])
    return m


def test_simply_supported_frequencies_and_shapes():
    res = strip().modal(4)
    EI, mu = E * B * H**3 / 12, RHO * B * H
    analytic = np.array([(n * np.pi / L) ** 2 * np.sqrt(EI / mu) for n in (1, 2, 3)])
    bending = res.omega[~res.rigid][:3]
    np.testing.assert_allclose(bending, analytic, rtol=1e-3)
    # shapes: w ~ sin(n pi x / L)
    for n in (1, 2, 3):
        x, w = beam.mode_shape(res, n - 1, "strip", "w")
        ref = np.sin(n * np.pi * x / L)
        corr = abs(np.dot(w, ref)) / (np.linalg.norm(w) * np.linalg.norm(ref))
        assert corr > 0.9999
    assert res.shapes.shape == (4, len(res.node_x), 3)


def test_free_free_has_three_rigid_modes_and_bending_from_toml(tmp_path):
    p = tmp_path / "strip.toml"
    p.write_text(f"""
[[beam]]
name = "strip"
length = {L}
element_size = {L / 60}
theory = "euler-bernoulli"
material = {{ youngs_modulus = {E}, poisson = 0.3, density = {RHO} }}
section = {{ kind = "rectangle", width = {B}, height = {H} }}
""")
    res = beam.Model.from_toml(p).modal(6)
    assert res.rigid.sum() == 3
    EI, mu = E * B * H**3 / 12, RHO * B * H
    beta_l = 4.730040744862704  # first free-free root of cos(bL) cosh(bL) = 1
    assert res.omega[3] == pytest.approx(beta_l**2 / L**2 * np.sqrt(EI / mu), rel=1e-3)
    res.to_hdf5(tmp_path / "modes.h5")
    import h5py

    with h5py.File(tmp_path / "modes.h5", "r") as f:
        np.testing.assert_array_equal(f["omega"][()], res.omega)
        assert f["omega"].attrs["units"] == "rad/s" and f["node_x"].attrs["units"] == "m"
        np.testing.assert_array_equal(f["mode_shapes"][()], res.shapes)


def test_cantilever_static_tip_deflection():
    m = beam.Model()
    q = -1000.0
    m.add_beam("c", length=2.0, element_size=0.1, theory="euler-bernoulli",
               material=dict(youngs_modulus=E, poisson=0.3, density=RHO),
               section=dict(kind="rectangle", width=0.05, height=0.1))
    m.add_support("c", at=0.0, kind="clamped")
    m.add("distributed_load", beam="c", dof="w", value=q)
    try:
        r = m.static()
    except InputError as e:  # schema field names are the beam crate's; report clearly if they differ
        pytest.fail(f"distributed_load schema: {e}")
    EI = E * 0.05 * 0.1**3 / 12
    assert r.max_abs_deflection == pytest.approx(abs(q) * 2.0**4 / (8 * EI), rel=1e-3)


def test_bad_models_raise_input_error():
    m = beam.Model()
    m.add_beam("b", length=-1.0, element_size=0.1, material=dict(youngs_modulus=E, poisson=0.3, density=RHO),
               section=dict(kind="rectangle", width=0.05, height=0.1))
    with pytest.raises(InputError) as info:
        m.modal(3)
    assert info.value.argument == "model" and "-1" in str(info.value)
    with pytest.raises(InputError):
        strip(supports=None).static()  # free-free: a mechanism in statics
    with pytest.raises(InputError) as info:
        strip().modal(0)
    assert info.value.argument == "n"
