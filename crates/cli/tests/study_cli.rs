//! `shipcargo study`: a grid over a one-way pile on moving saddle bases, against direct runs of the edited
//! scenarios; a study killed halfway (SIGKILL) and resumed equals an uninterrupted one; bad study input is
//! refused before any case runs; a failing case is recorded and the study goes on.

mod common;
#[path = "../../coupled/tests/fixtures/pile.rs"]
mod pile;
use common::{root, run};
use pile::pile_group;
use std::path::Path;

/// The base case's pile group (4 m elements, no k_z or k_theta, a dashpot on every saddle) on one-way
/// bases, the middle one heaving against the outer two.
fn pile() -> String {
    format!(
        r#"mode = "one-way"
gravity = 9.81
rayleigh = {{ alpha = 0.0, beta = 1e-4 }}
{}
[[deck_motion]]
saddle = "S1"
cos = 0.002
[[deck_motion]]
saddle = "S2"
cos = -0.002
[[deck_motion]]
saddle = "S3"
cos = 0.002

[waves]
omega = 20.0
amplitude = 1.0

[analysis]
harmonics = 8
"#,
        pile_group(4.0, false, "damping = 2e6")
    )
}

fn write(dir: &Path, grid: &str) -> std::path::PathBuf {
    std::fs::write(dir.join("pile.toml"), pile()).unwrap();
    let p = dir.join("study.toml");
    std::fs::write(&p, format!("base = \"pile.toml\"\n{grid}")).unwrap();
    p
}

const GRID: &str = r#"
[[grid]]
path = "saddle.S2.stiffness"
from = 1.1e8
to = 1.1e10
count = 5
scale = "log"

[[grid]]
path = "saddle.S2.gap"
values = [0.0, 0.001, 0.002]

[run]
linear = [false, true]
"#;

/// Runs a Python snippet (h5py, xarray) and returns its standard output.
fn python(code: &str) -> String {
    let out = std::process::Command::new("python3")
        .arg("-c")
        .arg(code)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// (name, parameters, status, saddle_force_max) of every case, sorted by name.
fn cases(h5: &Path) -> Vec<(String, String, String, Vec<f64>)> {
    let py = format!(
        "import h5py, json\nf = h5py.File({:?})\nfor k in sorted(f['cases']):\n    g = f['cases'][k]\n    v = list(g['saddle_force_max'][()]) if 'saddle_force_max' in g else []\n    print(k, '|', g.attrs['parameters'], '|', g.attrs['status'], '|', json.dumps(v))\n",
        h5.display().to_string()
    );
    python(&py)
        .lines()
        .map(|l| {
            let p: Vec<&str> = l.split(" | ").collect();
            let v: Vec<f64> = serde_json::from_str(p[3]).unwrap();
            (p[0].to_string(), p[1].to_string(), p[2].to_string(), v)
        })
        .collect()
}

/// Cases finished by a study that may still run or was killed: those in the file plus those in its
/// journal (one complete file per case; temporary files start with '.').
fn finished(h5: &Path) -> usize {
    let mut journal = h5.as_os_str().to_owned();
    journal.push(".journal");
    let names: std::collections::BTreeSet<String> = std::fs::read_dir(&journal)
        .map(|rd| {
            rd.flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.ends_with(".h5") && !n.starts_with('.'))
                .map(|n| n.trim_end_matches(".h5").to_string())
                .collect()
        })
        .unwrap_or_default();
    let in_file: std::collections::BTreeSet<String> = cases(h5).into_iter().map(|c| c.0).collect();
    names.union(&in_file).count()
}

#[test]
fn study_cases_equal_direct_runs_and_a_killed_study_resumes_to_the_same_file() {
    let dir = tempfile::tempdir().unwrap();
    let study = write(dir.path(), GRID);
    let full = dir.path().join("full.h5");
    let (code, out, err) = run(&[
        "study",
        study.to_str().unwrap(),
        "--out",
        full.to_str().unwrap(),
        "--jobs",
        "2",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("30 cases"), "{out}");
    let all = cases(&full);
    assert_eq!(all.len(), 30);
    assert!(all.iter().all(|c| c.2 == "complete"));
    // the first grid varies slowest, then the second, then the variant: case 15 = stiffness index 2 (1.1e9,
    // the middle of the log axis), gap index 1 (1 mm), linear; checked against a direct run of its scenario
    let (name, params, _, forces) = &all[15];
    let p: serde_json::Value = serde_json::from_str(params).unwrap();
    assert_eq!(name, "case-000015");
    assert_eq!(p["linear"], true);
    assert_eq!(p["saddle.S2.gap"], 0.001);
    let k = p["saddle.S2.stiffness"].as_f64().unwrap();
    assert!((k / 1.1e9 - 1.0).abs() < 1e-12, "{k}");
    let edited = pile()
        .replacen(
            "at = 37.0\nstiffness = 1.1e9",
            &format!("at = 37.0\nstiffness = {k:e}\ngap = 0.001"),
            1,
        )
        .replacen("mode = \"one-way\"", "mode = \"one-way\"\nlinear = true", 1);
    std::fs::write(dir.path().join("direct.toml"), &edited).unwrap();
    let (code, json, err) = run(&[
        "run",
        dir.path().join("direct.toml").to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(&json).unwrap();
    for (i, f) in forces.iter().enumerate() {
        let d = j["saddles"][i]["force_max"].as_f64().unwrap();
        assert!(
            (f - d).abs() < 1e-9 * d.abs(),
            "saddle {i}: study {f} vs run {d}"
        );
    }

    // a longer study, killed after a few cases (SIGKILL), then resumed: the same file as an uninterrupted run
    let study = write(dir.path(), &GRID.replace("count = 5", "count = 60"));
    let full = dir.path().join("full-long.h5");
    let (code, _, err) = run(&[
        "study",
        study.to_str().unwrap(),
        "--out",
        full.to_str().unwrap(),
        "--jobs",
        "2",
    ]);
    assert_eq!(code, 0, "{err}");
    let all = cases(&full);
    assert_eq!(all.len(), 360);
    let part = dir.path().join("part.h5");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_shipcargo"))
        .args([
            "study",
            study.to_str().unwrap(),
            "--out",
            part.to_str().unwrap(),
            "--jobs",
            "1",
        ])
        .current_dir(root())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let t = std::time::Instant::now();
    loop {
        std::thread::sleep(std::time::Duration::from_millis(50));
        let n = if part.exists() { finished(&part) } else { 0 };
        if n >= 5 || t.elapsed().as_secs() > 60 {
            break;
        }
    }
    child.kill().unwrap();
    let _ = child.wait();
    let before = finished(&part);
    assert!((1..360).contains(&before), "{before} cases before the kill");
    // without --resume an existing file is refused
    let (code, _, err) = run(&[
        "study",
        study.to_str().unwrap(),
        "--out",
        part.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--resume"), "{err}");
    let (code, out, err) = run(&[
        "study",
        study.to_str().unwrap(),
        "--out",
        part.to_str().unwrap(),
        "--resume",
        "--jobs",
        "2",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains(&format!("{} already in the file", before)),
        "{out}"
    );
    let resumed = cases(&part);
    assert_eq!(resumed.len(), 360);
    for (a, b) in all.iter().zip(&resumed) {
        assert_eq!(a.0, b.0);
        assert_eq!(a.1, b.1);
        assert_eq!(a.2, b.2);
        assert_eq!(a.3, b.3, "{}", a.0);
    }
    println!("killed after {before} of 360 cases; resumed to the same 360");
}

#[test]
fn bad_study_input_is_refused_before_any_case_and_failing_cases_are_recorded() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.h5");
    for (grid, want) in [
        ("[[grid]]\npath = \"saddle.S9.stiffness\"\nvalues = [1e9]\n", "no [[saddle]] named 'S9'"),
        ("[[grid]]\npath = \"saddle.S2.stiffness\"\nvalues = []\n", "grid[0] (saddle.S2.stiffness).values: is empty"),
        ("[[grid]]\npath = \"saddle.S2.stiffness\"\nvalues = [\"stiff\"]\n", "is a float in the scenario"),
        (
            "[[random]]\npath = \"saddle.S2.gap\"\ndistribution = \"normal\"\nmean = 0.0\nstd = -1.0\nsamples = 10\n",
            "random[0] (saddle.S2.gap).std: -1 must be > 0",
        ),
        ("[[grid]]\npath = \"saddle.S2.stifness\"\nvalues = [1e9]\n", "stifness"),
    ] {
        let study = write(dir.path(), grid);
        let (code, _, err) = run(&["study", study.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        assert_eq!(code, 2, "{grid}: {err}");
        assert!(err.contains(want), "{grid}: {err}");
        assert!(!out.exists(), "nothing may be written before the input is checked");
    }
    // one value makes the model invalid: that case fails with its message, the others complete
    let study = write(
        dir.path(),
        "[[grid]]\npath = \"saddle.S2.stiffness\"\nvalues = [1.1e9, -1.0, 2.2e9]\n",
    );
    let (code, _, err) = run(&[
        "study",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let c = cases(&out);
    assert_eq!(
        c.iter().map(|x| x.2.as_str()).collect::<Vec<_>>(),
        ["complete", "failed", "complete"]
    );
}

#[test]
fn monte_carlo_draws_are_reproducible_from_the_seed() {
    let dir = tempfile::tempdir().unwrap();
    let mc = "[[random]]\npath = \"saddle.S2.gap\"\ndistribution = \"uniform\"\nlow = -0.002\nhigh = 0.002\nsamples = 6\nseed = 7\n";
    let study = write(dir.path(), mc);
    let (a, b) = (dir.path().join("a.h5"), dir.path().join("b.h5"));
    for p in [&a, &b] {
        let (code, _, err) = run(&[
            "study",
            study.to_str().unwrap(),
            "--out",
            p.to_str().unwrap(),
            "--jobs",
            "2",
        ]);
        assert_eq!(code, 0, "{err}");
    }
    let (ca, cb) = (cases(&a), cases(&b));
    assert_eq!(ca.len(), 6);
    assert_eq!(ca, cb);
    let gaps: Vec<f64> = ca
        .iter()
        .map(|c| {
            serde_json::from_str::<serde_json::Value>(&c.1).unwrap()["saddle.S2.gap"]
                .as_f64()
                .unwrap()
        })
        .collect();
    assert!(gaps.iter().all(|g| (-0.002..0.002).contains(g)));
    assert!(gaps.windows(2).any(|w| w[0] != w[1]));
}

/// The base case (reference vessel) with its three saddles replaced by `layout`: (at, stiffness, outer).
fn base_case_with(layout: &[(f64, f64, bool)]) -> String {
    let base = std::fs::read_to_string(root().join("data/scenarios/base-case.toml")).unwrap();
    let vessel = root().join("data/reference-vessel");
    let base = base.replace("../reference-vessel", &vessel.display().to_string());
    let head = &base[..base.find("[[saddle]]").unwrap()];
    let tail = &base[base.find("[[lashing]]").unwrap()..];
    let mut s = head.to_string();
    for (i, (at, k, outer)) in layout.iter().enumerate() {
        s += &format!(
            "[[saddle]]\nname = \"S{}\"\ncargo = \"pile\"\nat = {at:?}\nstiffness = {k:e}\n",
            i + 1
        );
        if *outer {
            s += "linear_stiffness = 6.5e3\nrotational_stiffness = 1.46e6\n";
        }
        s += "\n";
    }
    s + tail
}

/// `shipcargo run --json` of the base case with the saddle `layout` written by hand, in `mode`.
fn run_layout(dir: &Path, layout: &[(f64, f64, bool)], mode: &str) -> serde_json::Value {
    let p = dir.join("layout.toml");
    std::fs::write(&p, base_case_with(layout)).unwrap();
    let (code, json, err) = run(&[
        "run",
        p.to_str().unwrap(),
        "--mode",
        mode,
        "--json",
        "--no-stability",
    ]);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&json).unwrap()
}

#[test]
fn generated_saddle_layouts_equal_hand_written_ones_and_xarray_labels_the_axes() {
    let dir = tempfile::tempdir().unwrap();
    let base = root().join("data/scenarios/base-case.toml");
    let study = dir.path().join("saddles.toml");
    std::fs::write(
        &study,
        format!(
            r#"base = {:?}
[[grid]]
generator = "saddles"
values = [2, 4]
[[grid]]
path = "saddle.*.stiffness"
values = [1.1e8, 1.1e9]
[run]
mode = ["one-way", "two-way"]
"#,
            base.display().to_string()
        ),
    )
    .unwrap();
    let out = dir.path().join("saddles.h5");
    let (code, text, err) = run(&[
        "study",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("8 cases"), "{text}");
    assert!(
        !Path::new(&format!("{}.journal", out.display())).exists(),
        "the journal is merged and removed"
    );
    // the labelled arrays, read by xarray
    let py = format!(
        r#"import xarray as xr, json
ds = xr.open_dataset({:?}, engine="h5netcdf")
f = ds["saddle_force_max"]
assert f.dims == ("saddles.count", "saddle.*.stiffness", "mode", "saddle"), f.dims
assert list(ds["saddles.count"].values) == [2, 4]
assert list(ds["mode"].values) == ["one-way", "two-way"]
assert ds["saddle_force_max"].attrs["units"] == "N"
def js(a):
    return json.dumps(a.values.tolist()).replace("NaN", "null")
print(js(f.sel({{"saddles.count": 4, "saddle.*.stiffness": 1.1e9}})))
print(js(f.sel({{"saddles.count": 2, "saddle.*.stiffness": 1.1e8, "mode": "two-way"}})))
print(int(ds["case_index"].sel({{"saddles.count": 4, "saddle.*.stiffness": 1.1e9, "mode": "two-way"}})))
"#,
        out.display().to_string()
    );
    let lines: Vec<String> = python(&py).lines().map(String::from).collect();
    let four: Vec<Vec<Option<f64>>> = serde_json::from_str(&lines[0]).unwrap();
    let two: Vec<Option<f64>> = serde_json::from_str(&lines[1]).unwrap();
    let four: Vec<Vec<f64>> = four
        .iter()
        .map(|r| r.iter().map(|v| v.unwrap_or(f64::NAN)).collect())
        .collect();
    let two: Vec<f64> = two.iter().map(|v| v.unwrap_or(f64::NAN)).collect();
    assert_eq!(lines[2], "7", "case number of the last grid point");
    // the same layouts written by hand: four saddles from 14.8 m to 59.2 m, the ends with the outer
    // saddles' k_z and k_theta, the interior ones the middle saddle's properties
    let direct = |layout: &[(f64, f64, bool)], mode: &str| -> Vec<f64> {
        run_layout(dir.path(), layout, mode)["saddles"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["force_max"].as_f64().unwrap())
            .collect()
    };
    let k = 1.1e9;
    let l4 = [
        (14.8, k, true),
        (29.6, k, false),
        (44.4, k, false),
        (59.2, k, true),
    ];
    for (m, mode) in ["one-way", "two-way"].iter().enumerate() {
        let d = direct(&l4, mode);
        for (i, f) in d.iter().enumerate() {
            let s = four[m][i];
            assert!(
                (s - f).abs() < 1e-9 * f,
                "{mode} saddle {i}: study {s} vs hand-written {f}"
            );
        }
        assert!(
            four[m][4..].iter().all(|v| v.is_nan()),
            "padding: {:?}",
            four[m]
        );
    }
    let d = direct(&[(14.8, 1.1e8, true), (59.2, 1.1e8, true)], "two-way");
    for i in 0..2 {
        assert!(
            (two[i] - d[i]).abs() < 1e-9 * d[i],
            "two saddles: {} vs {}",
            two[i],
            d[i]
        );
    }
    println!(
        "4 generated saddles at 1.1 GN/m, one-way / two-way F_max: {:.3?} / {:.3?} MN",
        four[0][..4].iter().map(|v| v / 1e6).collect::<Vec<_>>(),
        four[1][..4].iter().map(|v| v / 1e6).collect::<Vec<_>>()
    );
}

#[test]
fn design_search_finds_the_fewest_saddles_and_its_design_reruns_to_the_same_forces() {
    let dir = tempfile::tempdir().unwrap();
    let base = root().join("data/scenarios/base-case.toml");
    let design = dir.path().join("design.toml");
    std::fs::write(
        &design,
        format!(
            r#"base = {:?}
mode = "two-way"
[limits]
saddle_force = 6.0e6
bending_stress = 30e6
[search]
saddles = [2, 3, 4]
stiffness = {{ from = 1.1e7, to = 1.1e10 }}
grid = 7
iterations = 12
"#,
            base.display().to_string()
        ),
    )
    .unwrap();
    let csv = dir.path().join("designs.csv");
    let (code, json, err) = run(&[
        "design",
        design.to_str().unwrap(),
        "--json",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(&json).unwrap();
    let chosen = &j["chosen"];
    let n = chosen["saddles"].as_u64().unwrap();
    let k = chosen["stiffness"].as_f64().unwrap();
    let f = chosen["saddle_force_max"].as_f64().unwrap();
    let s = chosen["bending_stress_max"].as_f64().unwrap();
    assert!(f <= 6.0e6 && s <= 30e6, "{chosen}");
    // the search stops at the first count with a feasible design: 4 is never tried
    let ev = j["evaluations"].as_array().unwrap();
    assert!(ev.iter().all(|d| d["saddles"].as_u64().unwrap() <= n));
    assert!(std::fs::read_to_string(&csv).unwrap().lines().count() == ev.len() + 1);
    // independent check 1: the chosen design written by hand and run directly
    let at: Vec<f64> = (0..n)
        .map(|i| 14.8 + (59.2 - 14.8) * i as f64 / (n - 1) as f64)
        .collect();
    let layout: Vec<(f64, f64, bool)> = at
        .iter()
        .enumerate()
        .map(|(i, &x)| (x, k, i == 0 || i as u64 == n - 1))
        .collect();
    let r = run_layout(dir.path(), &layout, "two-way");
    let f_run = r["saddles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["force_max"].as_f64().unwrap())
        .fold(0.0f64, f64::max);
    let s_run = r["cargo"][0]["max_bending_stress"].as_f64().unwrap();
    assert!(
        (f_run - f).abs() < 1e-9 * f,
        "F_max: search {f} vs run {f_run}"
    );
    assert!(
        (s_run - s).abs() < 1e-9 * s,
        "sigma: search {s} vs run {s_run}"
    );
    // independent check 2: a study over the fewer saddles and a finer stiffness grid finds nothing feasible,
    // and at the chosen count nothing better than the chosen design
    let study = dir.path().join("check.toml");
    std::fs::write(
        &study,
        format!(
            r#"base = {:?}
[[grid]]
generator = "saddles"
values = [{}, {n}]
[[grid]]
path = "saddle.*.stiffness"
from = 1.1e7
to = 1.1e10
count = 25
scale = "log"
[run]
mode = "two-way"
"#,
            base.display().to_string(),
            n - 1
        ),
    )
    .unwrap();
    let h5 = dir.path().join("check.h5");
    let (code, _, err) = run(&[
        "study",
        study.to_str().unwrap(),
        "--out",
        h5.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let py = format!(
        r#"import xarray as xr
ds = xr.open_dataset({:?}, engine="h5netcdf")
f = ds.saddle_force_max.max("saddle").squeeze()
s = ds.cargo_max_bending_stress.squeeze()
ok = (f <= 6.0e6) & (s <= 30e6)
print(int(ok.isel({{"saddles.count": 0}}).sum()), float(f.isel({{"saddles.count": 1}}).where(ok.isel({{"saddles.count": 1}})).min()))
"#,
        h5.display().to_string()
    );
    let line = python(&py).trim().to_string();
    let mut it = line.split_whitespace();
    let fewer: usize = it.next().unwrap().parse().unwrap();
    let best: f64 = it.next().unwrap().parse().unwrap();
    assert_eq!(fewer, 0, "a feasible design with {} saddles exists", n - 1);
    assert!(f <= best * (1.0 + 1e-9), "search {f} vs grid best {best}");
    println!(
        "design search: {n} saddles, k = {k:.3e} N/m, F_max {:.3} MN, sigma {:.2} MPa; {} evaluations",
        f / 1e6,
        s / 1e6,
        ev.len()
    );
}

#[test]
fn kept_harmonics_and_period_equal_the_direct_run() {
    let dir = tempfile::tempdir().unwrap();
    let study = write(
        dir.path(),
        "[[grid]]\npath = \"saddle.S2.gap\"\nvalues = [0.0, 0.002]\n[run]\nkeep = [\"harmonics\", \"period\"]\n",
    );
    let out = dir.path().join("keep.h5");
    let (code, _, err) = run(&[
        "study",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let py = format!(
        r#"import h5py, json
g = h5py.File({:?})["cases"]["case-000001"]
print(json.dumps([g["saddle_force_cos"][()].tolist(), g["saddle_force_sin"][()].tolist(), g["saddle_force_period"][()].tolist()]))
"#,
        out.display().to_string()
    );
    let v: Vec<Vec<Vec<f64>>> = serde_json::from_str(&python(&py)).unwrap();
    std::fs::write(
        dir.path().join("direct.toml"),
        pile().replacen(
            "at = 37.0\nstiffness = 1.1e9",
            "at = 37.0\nstiffness = 1.1e9\ngap = 0.002",
            1,
        ),
    )
    .unwrap();
    let (code, json, err) = run(&[
        "run",
        dir.path().join("direct.toml").to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(&json).unwrap();
    for (i, s) in j["saddles"].as_array().unwrap().iter().enumerate() {
        let (c, sn): (Vec<f64>, Vec<f64>) = (
            serde_json::from_value(s["force_cos"].clone()).unwrap(),
            serde_json::from_value(s["force_sin"].clone()).unwrap(),
        );
        let scale = s["force_max"].as_f64().unwrap().abs();
        for k in 0..c.len() {
            assert!(
                (v[0][i][k] - c[k]).abs() <= 1e-9 * scale,
                "saddle {i} cos {k}"
            );
            assert!(
                (v[1][i][k] - sn[k]).abs() <= 1e-9 * scale,
                "saddle {i} sin {k}"
            );
        }
        // the period starts at omega t = 0: the sum of the cos coefficients; its largest sample is no
        // larger than the run's extreme (sampled finer)
        let f0: f64 = c.iter().sum();
        assert!((v[2][i][0] - f0).abs() <= 1e-9 * scale);
        let top = v[2][i].iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        assert!(top <= s["force_max"].as_f64().unwrap() + 1e-9 * scale);
        assert_eq!(v[2][i].len(), 64);
    }
}
