"""HBM from Python against the NLvib reference curves (independent MATLAB/Octave tool) and the
documented exceptions."""

import csv
import json

import numpy as np
import pytest

import shipcargo
from shipcargo import hbm
from shipcargo.errors import ConvergenceError, InputError, ShipcargoError


def system_from_nlvib(path):
    """Rebuilds the NLvib system from its JSON description (cubic springs only, real Fex1)."""
    d = json.loads(path.read_text())
    nl = [dict(type="cubic_spring", direction=e["force_direction"], stiffness=e["stiffness"])
          for e in d["nonlinear_elements"]]
    assert all(e["type"] == "cubicSpring" for e in d["nonlinear_elements"])
    s = hbm.System(d["M"], d["D"], d["K"], nonlinear=nl, excitation=dict(cos=d["Fex1"]))
    return s, d


def read_polished(path, n_dof, h):
    rows = list(csv.DictReader(path.open()))
    om = np.array([float(r["Om"]) for r in rows])
    amp = np.array([[np.hypot(float(r[f"qc1_dof{d + 1}"]), float(r[f"qs1_dof{d + 1}"])) for d in range(n_dof)]
                    for r in rows])
    return om, amp


def distance_to_curve(px, py, cx, cy):
    """Smallest distance from point (px, py) to the polyline (cx, cy)."""
    ax, ay, bx, by = cx[:-1], cy[:-1], cx[1:], cy[1:]
    dx, dy = bx - ax, by - ay
    t = np.clip(((px - ax) * dx + (py - ay) * dy) / np.maximum(dx * dx + dy * dy, 1e-300), 0, 1)
    return np.min(np.hypot(ax + t * dx - px, ay + t * dy - py))


@pytest.mark.parametrize("case,dof", [("01_duffing", 0), ("02_2dof_cubic", 0), ("02_2dof_cubic", 1)])
def test_frequency_response_matches_nlvib(nlvib_dir, case, dof):
    s, d = system_from_nlvib(nlvib_dir / f"{case}_system.json")
    c = d["continuation"]
    b = s.continue_frequency(c["lam_s"], c["lam_e"], c["ds"], harmonics=d["H"], samples=d["N"])
    assert b.complete, b.termination_json
    peaks = json.loads((nlvib_dir / "peaks.json").read_text())[case]
    key = "refined_peak" if case == "01_duffing" else None
    ref = peaks[key] if key else peaks[f"a_fund_dof{dof + 1}"]["refined_peak"]
    amp = b.amplitude[:, dof]
    k = int(np.argmax(amp))
    # the required agreement with NLvib: peak amplitude and frequency within 0.1 %
    assert amp[k] == pytest.approx(ref["amplitude"], rel=1e-3)
    assert b.omega[k] == pytest.approx(ref["Om"], rel=1e-3)
    # every NLvib point lies on our curve (scaled distance), through both folds
    om, a = read_polished(nlvib_dir / f"{case}_hb_polished.csv", d["n_dof"], d["H"])
    scale_w, scale_a = np.ptp(b.omega), np.max(amp)
    inside = (om >= b.omega.min()) & (om <= b.omega.max())  # NLvib stops one step past lam_e
    assert inside.sum() >= len(om) - 1
    worst = max(distance_to_curve(w / scale_w, y / scale_a, b.omega / scale_w, amp / scale_a)
                for w, y in zip(om[inside], a[inside, dof]))
    assert worst < 5e-4  # chord error of the discrete branch included
    if case == "01_duffing":
        # the hardening Duffing curve overhangs: two folds, the middle part unstable
        assert len(b.folds) == 2
        assert b.stable is not None and not b.stable.all() and b.stable[0] and b.stable[-1]


def test_single_solution_and_harmonic_ordering(nlvib_dir):
    s, d = system_from_nlvib(nlvib_dir / "01_duffing_system.json")
    rows = list(csv.DictReader((nlvib_dir / "01_duffing_hb_polished.csv").open()))
    r = rows[0]  # Om = 0.5: a single solution exists there, the linear guess reaches it
    sol = s.solve(float(r["Om"]), harmonics=7, samples=29)
    ref = [float(r["q0_dof1"])] + [float(r[f"q{cs}{h}_dof1"]) for h in range(1, 8) for cs in ("c", "s")]
    assert sol.coefficients.shape == (1, 15)
    np.testing.assert_allclose(sol.coefficients[0], ref, atol=1e-9 * max(map(abs, ref)))
    assert sol.stable is True


def test_progress_callback_sees_points_and_can_stop():
    s = hbm.System([[1.0]], [[0.05]], [[1.0]], nonlinear=[dict(type="cubic_spring", direction=[1.0], stiffness=0.1)],
                   excitation=dict(cos=[0.18]))
    seen = []

    def progress(info):
        seen.append(info)
        return info["index"] < 9

    b = s.continue_frequency(0.5, 1.6, 0.01, harmonics=3, progress=progress)
    assert len(b) == 10 and len(seen) == 10
    assert b.termination == "cancelled" and not b.complete
    assert [p["index"] for p in seen] == list(range(10))
    assert seen[3]["omega"] == pytest.approx(b.omega[3])

    def boom(info):
        raise KeyError("from the callback")

    with pytest.raises(KeyError, match="from the callback"):
        s.continue_frequency(0.5, 1.6, 0.01, harmonics=3, progress=boom)


def test_bad_inputs_raise_input_error_naming_the_field():
    cubic = [dict(type="cubic_spring", direction=[1.0], stiffness=0.1)]
    cases = [
        (lambda: hbm.System([[1.0, 0.0]], [[0.05]], [[1.0]]), "system.mass[0]"),
        (lambda: hbm.System([[1.0]], [[0.05]], [[1.0]], nonlinear=[dict(type="spring_of_doom", direction=[1.0])]),
         "system"),
        (lambda: hbm.System([[1.0]], [[0.05]], [[1.0]], nonlinear=[dict(type="unilateral_spring", direction=[1.0],
                                                                         stiffness=-5.0)]),
         "nonlinear[0].stiffness"),
        (lambda: hbm.System([[1.0]], [[0.05]], [[1.0]], nonlinear=cubic, excitation=dict(cos=[0.1, 0.2])),
         "excitation.cos"),
        (lambda: hbm.System([[1.0]], [[0.05]], [[1.0]], nonlinear=cubic).solve(1.0, harmonics=0), "hbm.harmonics"),
        (lambda: hbm.System([[1.0]], [[0.05]], [[1.0]], nonlinear=cubic).solve(1.0, harmonics=3, samples=4),
         "hbm.samples"),
        (lambda: hbm.System([[1.0]], [[0.05]], [[1.0]], nonlinear=cubic).solve(float("nan")), "omega"),
        (lambda: hbm.System([[1.0]], [[0.05]], [[1.0]], nonlinear=cubic).continue_frequency(1.0, 1.0, 0.01),
         "continuation.to"),
        (lambda: hbm.System([[1.0]], [[0.05]], [[1.0]], nonlinear=cubic).continue_frequency(0.5, 1.0, -0.01),
         "continuation.step"),
        (lambda: hbm.System([[1.0, 2.0], [0.0, 1.0]], None, [[1.0, 0.0], [0.0, 1.0]]), "system.mass"),
    ]
    for make, argument in cases:
        with pytest.raises(InputError) as info:
            make()
        assert isinstance(info.value, ValueError) and isinstance(info.value, ShipcargoError)
        assert info.value.argument == argument, (argument, str(info.value))
        assert str(info.value)


def test_non_convergence_is_a_convergence_error_with_diagnostics():
    # A strongly nonlinear point with a stiff unilateral contact, one Newton iteration allowed and a
    # tolerance below the residual's round-off (about 4e-15 here): neither Newton from the linear response nor
    # the amplitude homotopy behind it can meet it. (With tolerance 1e-14 the homotopy now reaches the
    # solution and the last Newton step meets it.)
    s = hbm.System([[1.0]], [[0.01]], [[1.0]], nonlinear=[dict(type="unilateral_spring", direction=[1.0],
                                                               stiffness=1e4, gap=0.01)],
                   excitation=dict(cos=[1.0]))
    with pytest.raises(ConvergenceError) as info:
        s.solve(1.0, harmonics=5, newton=dict(tolerance=1e-20, max_iterations=1, min_damping=0.5))
    e = info.value
    assert isinstance(e, RuntimeError) and isinstance(e, ShipcargoError)
    assert e.iterations is not None and e.iterations >= 1
    assert e.residual_norm > 0 and e.omega == pytest.approx(1.0)
    assert "iterations" in str(e)


def test_version():
    assert shipcargo.__version__.count(".") == 2


def test_toml_file_and_python_dicts_are_the_same_system():
    import pathlib

    toml = pathlib.Path(__file__).resolve().parents[2] / "data" / "examples" / "hbm-duffing.toml"
    if not toml.exists():
        pytest.skip("data/examples/hbm-duffing.toml not present")
    a = hbm.System.from_toml(toml).run()
    s = hbm.System([[1.0]], [[0.05]], [[1.0]], nonlinear=[dict(type="cubic_spring", direction=[1.0], stiffness=0.1)],
                   excitation=dict(cos=[0.18]))
    b = s.continue_frequency(0.5, 1.6, 0.01, harmonics=7, samples=29)
    np.testing.assert_array_equal(a.omega, b.omega)
    np.testing.assert_array_equal(a.coefficients, b.coefficients)


def test_contact_branch_folds_are_turning_points_not_sampling_kinks():
    """Exact unilateral contact: the discretised branch zig-zags where time samples enter contact. With the
    default fold_resolution only the grazing point and the bent peak are folds; fold_resolution=0 lists every
    tangent reversal. The grazing frequency comes from the linear receptance, independently."""
    import pathlib

    toml = pathlib.Path(__file__).resolve().parents[2] / "data" / "examples" / "hbm-2dof-unilateral-contact.toml"
    system = hbm.System.from_toml(toml)
    kw = dict(harmonics=21, samples=1024, stability=False)
    every = system.continue_frequency(1.5, 0.7, 0.0085, fold_resolution=0.0, **kw)
    filtered = system.continue_frequency(1.5, 0.7, 0.0085, **kw)
    assert len(every.folds) >= 10 and every.minor_reversals == 0
    assert len(filtered.folds) == 2
    assert len(filtered.folds) + filtered.minor_reversals == len(every.folds)

    m, d, k = np.eye(2), np.array([[0.06, -0.03], [-0.03, 0.06]]), np.array([[2.0, -1.0], [-1.0, 2.0]])
    q1 = lambda w: abs(np.linalg.solve(k - w * w * m + 1j * w * d, [0.0, 0.1])[0])
    lo, hi = 1.0, 1.5
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if q1(mid) > 0.5 else (lo, mid)
    assert filtered.folds[0]["omega"] == pytest.approx(0.5 * (lo + hi), rel=1e-3)
    assert filtered.folds[1]["omega"] > filtered.folds[0]["omega"] + 0.1
