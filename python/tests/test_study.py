"""shipcargo.study: the single-machine runner and the Dask runner give the same study file; a Dask run
interrupted halfway and resumed equals an uninterrupted one; bad input is an InputError."""

import json
import pathlib

import h5py
import numpy as np
import pytest

import shipcargo
from shipcargo import study

ROOT = pathlib.Path(__file__).resolve().parents[2]
BASE = ROOT / "data" / "scenarios" / "base-case.toml"

STUDY = f"""base = {json.dumps(str(BASE))}
name = "dask-check"
[[grid]]
generator = "saddles"
values = [3, 4]
[[grid]]
path = "saddle.*.stiffness"
values = [1.1e8, 1.1e9, 1.1e10]
[run]
mode = ["one-way", "two-way"]
"""


def cases(h5):
    """name -> (parameters, status, saddle_force_max) of every case."""
    out = {}
    with h5py.File(h5) as f:
        for k in f["cases"]:
            g = f["cases"][k]
            v = g["saddle_force_max"][()] if "saddle_force_max" in g else None
            out[k] = (json.loads(g.attrs["parameters"]), g.attrs["status"], v)
    return out


@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_dask_runner_writes_the_same_file_as_the_local_runner(tmp_path, client):
    s = tmp_path / "s.toml"
    s.write_text(STUDY)
    assert study.case_names(s)[:2] == ["case-000000", "case-000001"]
    local = study.run(s, tmp_path / "local.h5", jobs=2)
    assert (local.total, local.completed, local.failed) == (12, 12, 0)
    seen = []
    dask = study.run_dask(s, client, tmp_path / "dask.h5", progress=lambda d, t: seen.append((d, t)))
    assert (dask.total, dask.completed, dask.failed) == (12, 12, 0)
    assert seen[-1] == (12, 12)
    a, b = cases(tmp_path / "local.h5"), cases(tmp_path / "dask.h5")
    assert a.keys() == b.keys()
    for k in a:
        assert a[k][0] == b[k][0] and a[k][1] == b[k][1] == "complete"
        np.testing.assert_array_equal(a[k][2], b[k][2])
    # the labelled arrays, identical too
    da, db = study.open_dataset(tmp_path / "local.h5"), study.open_dataset(tmp_path / "dask.h5")
    np.testing.assert_array_equal(da.saddle_force_max.values, db.saddle_force_max.values)
    assert list(db["saddles.count"].values) == [3, 4]
    f = db.saddle_force_max.sel({"saddles.count": 4, "saddle.*.stiffness": 1.1e9, "mode": "two-way"}).values
    assert np.isfinite(f).all() and f.shape == (4,)


def test_interrupted_dask_run_resumes_to_the_same_cases(tmp_path, client):
    s = tmp_path / "s.toml"
    s.write_text(STUDY)
    study.run(s, tmp_path / "full.h5", jobs=2)

    def stop(done, total):
        if done >= 4:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        study.run_dask(s, client, tmp_path / "part.h5", progress=stop)
    part = cases(tmp_path / "part.h5")
    assert 4 <= len(part) < 12, len(part)
    with pytest.raises(shipcargo.InputError, match="--resume"):
        study.run_dask(s, client, tmp_path / "part.h5")
    r = study.run_dask(s, client, tmp_path / "part.h5", resume=True)
    assert r.skipped == len(part) and r.completed == 12 - len(part)
    full, resumed = cases(tmp_path / "full.h5"), cases(tmp_path / "part.h5")
    assert full.keys() == resumed.keys()
    for k in full:
        assert full[k][0] == resumed[k][0]
        np.testing.assert_array_equal(full[k][2], resumed[k][2])


def test_bad_study_is_an_input_error(tmp_path):
    s = tmp_path / "bad.toml"
    s.write_text(STUDY.replace("saddle.*.stiffness", "saddle.S9.stiffness"))
    with pytest.raises(shipcargo.InputError, match="S9"):
        study.run(s, tmp_path / "x.h5")
    ok = tmp_path / "ok.toml"
    ok.write_text(STUDY)
    with pytest.raises(shipcargo.InputError, match="study with 12 cases"):
        shipcargo._core.study_run_case(str(ok), 10_000)


def test_design_search_from_python_matches_its_feasibility(tmp_path):
    d = tmp_path / "d.toml"
    d.write_text(f"""base = {json.dumps(str(BASE))}
mode = "two-way"
[limits]
saddle_force = 6.0e6
bending_stress = 30e6
[search]
saddles = [2, 3]
stiffness = {{ from = 1.1e7, to = 1.1e10 }}
grid = 5
iterations = 0
""")
    r = study.design(d)
    c = r["chosen"]
    assert c["saddles"] == 3 and c["feasible"]
    # every evaluation's verdict follows from its numbers and the limits
    for e in r["evaluations"]:
        assert e["feasible"] == (e["saddle_force_max"] <= 6.0e6 and e["bending_stress_max"] <= 30e6)
    assert all(e["saddles"] == 2 and not e["feasible"] for e in r["evaluations"] if e["saddles"] == 2)
    assert min(e["saddle_force_max"] for e in r["evaluations"] if e["feasible"]) == c["saddle_force_max"]
