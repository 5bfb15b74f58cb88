//! Every bad input of the table in docs/bad-input.md, run through the command-line program: each must end
//! with exit code 2 (bad input) or 1 (a computation that cannot be done) and one line naming the field and
//! the value. The test writes the table and fails when docs/bad-input.md differs from it, so the document
//! cannot drift; regenerate it with `SHIPCARGO_UPDATE_DOCS=1 cargo test -p shipcargo-cli --test bad_input`.

mod common;
use common::root;

struct Case {
    what: &'static str,
    /// Files written into the case's directory: (name, content).
    files: Vec<(&'static str, Vec<u8>)>,
    /// Arguments; `{dir}` is the case's directory.
    args: Vec<String>,
    exit: i32,
}

fn text(path: &str) -> String {
    std::fs::read_to_string(root().join(path)).unwrap()
}

fn beam(from: &str, to: &str) -> Vec<u8> {
    let t = text("data/examples/monopile-three-saddles.toml");
    assert!(t.contains(from), "{from}");
    t.replacen(from, to, 1).into_bytes()
}

fn hbm(from: &str, to: &str) -> Vec<u8> {
    let t = text("data/examples/hbm-duffing.toml");
    assert!(t.contains(from), "{from}");
    t.replacen(from, to, 1).into_bytes()
}

/// The base case with absolute data paths, `from` replaced by `to`.
fn scenario(from: &str, to: &str) -> Vec<u8> {
    let t = text("data/scenarios/base-case.toml").replace(
        "\"../reference-vessel/",
        &format!("\"{}/", root().join("data/reference-vessel").display()),
    );
    assert!(t.contains(from), "{from}");
    t.replacen(from, to, 1).into_bytes()
}

fn args(a: &[&str]) -> Vec<String> {
    a.iter().map(|s| s.to_string()).collect()
}

fn cases() -> Vec<Case> {
    let c = |what, files: Vec<(&'static str, Vec<u8>)>, a: &[&str], exit| Case {
        what,
        files,
        args: args(a),
        exit,
    };
    let st = |what, content: Vec<u8>| {
        c(
            what,
            vec![("m.toml", content)],
            &["static", "{dir}/m.toml"],
            2,
        )
    };
    let hb = |what, content: Vec<u8>| {
        c(
            what,
            vec![("s.toml", content)],
            &["hbm", "{dir}/s.toml", "--out", "{dir}/b.csv"],
            2,
        )
    };
    let run = |what, content: Vec<u8>| {
        c(
            what,
            vec![("s.toml", content)],
            &["run", "{dir}/s.toml", "--no-stability"],
            2,
        )
    };
    vec![
        st("beam length NaN", beam("length = 74.0", "length = nan")),
        st(
            "element size infinite",
            beam("element_size = 1.0", "element_size = inf"),
        ),
        st("negative length", beam("length = 74.0", "length = -74.0")),
        st(
            "zero element size",
            beam("element_size = 1.0", "element_size = 0.0"),
        ),
        st(
            "huge mesh (element size 1e-9 m)",
            beam("element_size = 1.0", "element_size = 1e-9"),
        ),
        st(
            "wrong type (length as text)",
            beam("length = 74.0", "length = \"seventy-four\""),
        ),
        st(
            "unknown beam name in a spring",
            beam("beam = \"pile\"\nat = 14.8", "beam = \"pole\"\nat = 14.8"),
        ),
        st("position off the beam", beam("at = 59.2", "at = 80.0")),
        st(
            "negative spring stiffness",
            beam("stiffness = 1.1e9", "stiffness = -1.1e9"),
        ),
        st(
            "unknown key",
            beam(
                "theory = \"timoshenko\"",
                "theory = \"timoshenko\"\ncolour = \"red\"",
            ),
        ),
        st(
            "unknown theory",
            beam("theory = \"timoshenko\"", "theory = \"rayleigh\""),
        ),
        st("duplicate beam names", {
            let mut t = beam("gravity = 9.81", "gravity = 9.81");
            let b = text("data/examples/monopile-three-saddles.toml");
            let start = b.find("[[beam]]").unwrap();
            let end = b.find("[[spring]]").unwrap();
            t.extend_from_slice(&b.as_bytes()[start..end]);
            t
        }),
        st("no [[beam]] at all", b"gravity = 9.81\n".to_vec()),
        st("mechanism: no supports or springs", {
            let b = text("data/examples/monopile-three-saddles.toml");
            b.as_bytes()[..b.find("[[spring]]").unwrap()].to_vec()
        }),
        st(
            "truncated file (unterminated string)",
            b"[[beam]]\nname = \"pile\nlength = 74.0\n".to_vec(),
        ),
        st(
            "not UTF-8",
            vec![0x5b, 0x5b, 0x62, 0xff, 0xfe, 0x5d, 0x5d, 0x0a],
        ),
        c(
            "more modes than memory (200 000 modes of a 100 000-element beam)",
            vec![("m.toml", beam("element_size = 1.0", "element_size = 7.4e-4"))],
            &["modal", "{dir}/m.toml", "--modes", "200000"],
            2,
        ),
        c("missing file", vec![], &["static", "{dir}/nothing.toml"], 2),
        c(
            "a directory where a file is expected",
            vec![],
            &["static", "{dir}"],
            2,
        ),
        c(
            "unknown command-line option",
            vec![],
            &["static", "{dir}/m.toml", "--frobnicate"],
            2,
        ),
        hb("negative mass", hbm("mass = [[1.0]]", "mass = [[-1.0]]")),
        hb("zero harmonics", hbm("harmonics = 7", "harmonics = 0")),
        hb("too few AFT samples", hbm("samples = 29", "samples = 8")),
        hb("continuation from = to", hbm("to = 1.6", "to = 0.5")),
        hb(
            "harmonics beyond the memory limit",
            hbm(
                "harmonics = 7\nsamples = 29",
                "harmonics = 400000\nsamples = 800001",
            ),
        ),
        hb(
            "matrix of the wrong size",
            hbm("damping = [[0.05]]", "damping = [[0.05, 0.0]]"),
        ),
        c(
            "unwritable output file",
            vec![(
                "s.toml",
                text("data/examples/hbm-duffing.toml").into_bytes(),
            )],
            &["hbm", "{dir}/s.toml", "--out", "{dir}/no/such/dir/b.csv"],
            1,
        ),
        c(
            "hydrodynamic database that does not exist",
            vec![],
            &["hydro", "import", "--format", "wamit", "{dir}/nothing"],
            2,
        ),
        c(
            "truncated WAMIT radiation file",
            vec![
                ("v.1", {
                    let t = text("data/reference-vessel/mc_like.1");
                    t[..t.len() / 3].to_string().into_bytes()
                }),
                ("v.3", text("data/reference-vessel/mc_like.3").into_bytes()),
                (
                    "v.hst",
                    text("data/reference-vessel/mc_like.hst").into_bytes(),
                ),
            ],
            &["hydro", "import", "--format", "wamit", "{dir}/v"],
            2,
        ),
        run(
            "saddle on an unknown beam",
            scenario("cargo = \"pile\"\nat = 37.0", "cargo = \"pole\"\nat = 37.0"),
        ),
        run("saddle off its beam", scenario("at = 37.0", "at = 80.0")),
        run(
            "cargo off the hull",
            scenario("position = 44.5", "position = 140.0"),
        ),
        run(
            "negative saddle stiffness",
            scenario(
                "at = 37.0\nstiffness = 1.1e9",
                "at = 37.0\nstiffness = -1.1e9",
            ),
        ),
        run("one-way with neither a vessel nor deck motion", {
            let t = String::from_utf8(scenario(
                "gravity = 9.81",
                "mode = \"one-way\"\ngravity = 9.81",
            ))
            .unwrap();
            let a = t.find("[vessel]").unwrap();
            let b = t.find("[[cargo]]").unwrap();
            format!("{}{}", &t[..a], &t[b..]).into_bytes()
        }),
        run(
            "loading condition not balanced (no ballast)",
            scenario("ballast = \"auto\"", "ballast = \"none\""),
        ),
        run(
            "cargo heavier than the displacement allows (negative ballast)",
            scenario("density = 7850 }", "density = 78500 }"),
        ),
        c(
            "station table with a zero ea_n",
            vec![
                (
                    "s.toml",
                    String::from_utf8(scenario("ballast = \"auto\"", "ballast = \"auto\""))
                        .unwrap()
                        .replace(
                            &format!(
                                "\"{}/stations.csv\"",
                                root().join("data/reference-vessel").display()
                            ),
                            "\"st.csv\"",
                        )
                        .into_bytes(),
                ),
                ("st.csv", {
                    let t = text("data/reference-vessel/stations.csv");
                    let mut lines: Vec<String> = t.lines().map(str::to_string).collect();
                    let i = lines.iter().position(|l| l.starts_with("-85.5")).unwrap();
                    let mut f: Vec<String> = lines[i].split(',').map(str::to_string).collect();
                    *f.last_mut().unwrap() = "0".into();
                    lines[i] = f.join(",");
                    (lines.join("\n") + "\n").into_bytes()
                }),
            ],
            &["run", "{dir}/s.toml", "--no-stability"],
            2,
        ),
        run("deck motion for an unknown saddle", {
            let t = String::from_utf8(scenario(
                "gravity = 9.81",
                "mode = \"one-way\"\ngravity = 9.81",
            ))
            .unwrap();
            let a = t.find("[vessel]").unwrap();
            let b = t.find("[[cargo]]").unwrap();
            format!(
                "{}{}\n[[deck_motion]]\nsaddle = \"S9\"\ncos = 0.01\n",
                &t[..a],
                &t[b..]
            )
            .into_bytes()
        }),
        run(
            "negative saddle friction",
            scenario(
                "at = 37.0\n",
                "at = 37.0\nfriction = -0.2\ntangential_stiffness = 1e8\nhull_z = 8.0\ncargo_z = -4.0\n",
            ),
        ),
        run(
            "saddle friction without its shear stiffness",
            scenario("at = 37.0\n", "at = 37.0\nfriction = 0.2\nhull_z = 8.0\ncargo_z = -4.0\n"),
        ),
        run(
            "saddle friction on a linear contact law",
            scenario("at = 37.0\n", "at = 37.0\nfriction = 0.2\ntangential_stiffness = 1e8\nhull_z = 8.0\ncargo_z = -4.0\nlaw = \"linear\"\n"),
        ),
        run(
            "regularized saddle friction without a velocity scale",
            scenario("at = 37.0\n", "at = 37.0\nfriction = 0.2\ntangential_stiffness = 1e8\nhull_z = 8.0\ncargo_z = -4.0\nfriction_law = \"regularized\"\n"),
        ),
        run(
            "non-finite saddle shear stiffness",
            scenario(
                "at = 37.0\n",
                "at = 37.0\nfriction = 0.2\ntangential_stiffness = inf\nhull_z = 8.0\ncargo_z = -4.0\n",
            ),
        ),
        c(
            "saddle friction in one-way mode",
            vec![("s.toml", scenario("at = 37.0\n", "at = 37.0\nfriction = 0.2\ntangential_stiffness = 1e8\nhull_z = 8.0\ncargo_z = -4.0\n"))],
            &["run", "{dir}/s.toml", "--mode", "one-way", "--no-stability"],
            2,
        ),
        run(
            "stopper against aft motion only",
            scenario(
                "[waves]",
                "[[stopper]]\nname = \"X\"\ncargo = \"pile\"\nat = 0.0\nstiffness = 1e9\n\n[waves]",
            ),
        ),
        run(
            "stoppers with free travel between them",
            scenario(
                "[waves]",
                "[[stopper]]\nname = \"A\"\ncargo = \"pile\"\nat = 0.0\nstiffness = 1e9\ngap = 0.01\n\n\
                 [[stopper]]\nname = \"F\"\ncargo = \"pile\"\nat = 74.0\nstiffness = 1e9\n\n[waves]",
            ),
        ),
        run(
            "stopper with a negative stiffness",
            scenario(
                "[waves]",
                "[[stopper]]\nname = \"X\"\ncargo = \"pile\"\nat = 0.0\nstiffness = -1e9\nlaw = \"linear\"\n\n[waves]",
            ),
        ),
        run(
            "stopper on a beam that is no cargo",
            scenario(
                "[waves]",
                "[[stopper]]\nname = \"X\"\ncargo = \"deck\"\nat = 0.0\nstiffness = 1e9\nlaw = \"linear\"\n\n[waves]",
            ),
        ),
        run(
            "unknown key in [vessel]",
            scenario("heading_deg = 180", "heading_deg = 180\nspeed = 12.0"),
        ),
        run(
            "wave heading not in the database",
            scenario("heading_deg = 180", "heading_deg = 137"),
        ),
        c(
            "negative wave frequency on the command line",
            vec![("s.toml", scenario("x", "x"))],
            &["run", "{dir}/s.toml", "--omega", "-1", "--no-stability"],
            2,
        ),
        c(
            "wave frequency outside the database",
            vec![("s.toml", scenario("x", "x"))],
            &["run", "{dir}/s.toml", "--omega", "40", "--no-stability"],
            2,
        ),
        c(
            "sweep with from = to",
            vec![("s.toml", scenario("x", "x"))],
            &[
                "sweep",
                "{dir}/s.toml",
                "--from",
                "0.6",
                "--to",
                "0.6",
                "--step",
                "0.01",
                "--out",
                "{dir}/w.h5",
            ],
            2,
        ),
        c(
            "study: a path that is not in the scenario",
            vec![
                ("s.toml", scenario("x", "x")),
                ("study.toml", b"base = \"s.toml\"\n[[grid]]\npath = \"saddle.S9.stiffness\"\nvalues = [1e9]\n".to_vec()),
            ],
            &["study", "{dir}/study.toml", "--out", "{dir}/st.h5"],
            2,
        ),
        c(
            "study: a distribution with a negative spread",
            vec![
                ("s.toml", scenario("x", "x")),
                ("study.toml", b"base = \"s.toml\"\n[[random]]\npath = \"waves.amplitude\"\ndistribution = \"normal\"\nmean = 3.0\nstd = -1.0\nsamples = 10\n".to_vec()),
            ],
            &["study", "{dir}/study.toml", "--out", "{dir}/st.h5"],
            2,
        ),
        c(
            "a saddle with mass but no support stiffness",
            vec![(
                "s.toml",
                scenario("at = 37.0\nstiffness = 1.1e9", "at = 37.0\nstiffness = 1.1e9\nmass = 2e4"),
            )],
            &["run", "{dir}/s.toml", "--no-stability"],
            2,
        ),
        c(
            "study: a number-of-saddles grid with one saddle",
            vec![
                ("s.toml", scenario("x", "x")),
                ("study.toml", b"base = \"s.toml\"\n[[grid]]\ngenerator = \"saddles\"\nvalues = [1, 3]\n".to_vec()),
            ],
            &["study", "{dir}/study.toml", "--out", "{dir}/st.h5"],
            2,
        ),
        c(
            "study: paths moving together with a value missing",
            vec![
                ("s.toml", scenario("x", "x")),
                ("study.toml", b"base = \"s.toml\"\n[[grid]]\npaths = [\"beam.pile.length\", \"cargo.pile.position\"]\nvalues = [[75.0, 44.0], [80.0]]\n".to_vec()),
            ],
            &["study", "{dir}/study.toml", "--out", "{dir}/st.h5"],
            2,
        ),
        c(
            "study: a generated layout on a cargo without saddles",
            vec![
                ("s.toml", scenario("x", "x")),
                ("study.toml", b"base = \"s.toml\"\n[[grid]]\ngenerator = \"saddles\"\ncargo = \"tower\"\nvalues = [3]\n".to_vec()),
            ],
            &["study", "{dir}/study.toml", "--out", "{dir}/st.h5"],
            2,
        ),
        c(
            "design: a stiffness range that is not positive",
            vec![
                ("s.toml", scenario("x", "x")),
                ("d.toml", b"base = \"s.toml\"\n[limits]\nsaddle_force = 7e6\nbending_stress = 20e6\n[search]\nsaddles = [2, 3]\nstiffness = { from = 0.0, to = 1e9 }\n".to_vec()),
            ],
            &["design", "{dir}/d.toml"],
            2,
        ),
        c(
            "design: a span fraction beyond the middle",
            vec![
                ("s.toml", scenario("x", "x")),
                ("d.toml", b"base = \"s.toml\"\n[limits]\nsaddle_force = 7e6\nbending_stress = 20e6\n[search]\nsaddles = [2, 3]\nstiffness = { from = 1e7, to = 1e9 }\nspan = { from = 0.1, to = 0.6 }\n".to_vec()),
            ],
            &["design", "{dir}/d.toml"],
            2,
        ),
        c(
            "design: limits that are not positive",
            vec![
                ("s.toml", scenario("x", "x")),
                ("d.toml", b"base = \"s.toml\"\n[limits]\nsaddle_force = -7e6\nbending_stress = 20e6\n[search]\nsaddles = [2, 3]\nstiffness = { from = 1e7, to = 1e9 }\n".to_vec()),
            ],
            &["design", "{dir}/d.toml"],
            2,
        ),
        c(
            "an output path that is a directory",
            vec![(
                "s.toml",
                text("data/examples/hbm-duffing.toml").into_bytes(),
            )],
            &["hbm", "{dir}/s.toml", "--out", "{dir}"],
            1,
        ),
        c(
            "sweep to an unwritable HDF5 file",
            vec![("s.toml", scenario("x", "x"))],
            &[
                "sweep",
                "{dir}/s.toml",
                "--linear",
                "--from",
                "0.5",
                "--to",
                "0.6",
                "--step",
                "0.05",
                "--out",
                "{dir}/no/such/dir/w.h5",
            ],
            1,
        ),
    ]
}

fn first_line(s: &str) -> String {
    s.lines()
        .find(|l| !l.trim().is_empty() && !l.starts_with("note:"))
        .unwrap_or("")
        .to_string()
}

#[test]
fn every_bad_input_ends_with_one_clear_line_and_the_table_is_current() {
    let mut table = String::from(
        "# Bad input\n\n\
         Every row is run by `crates/cli/tests/bad_input.rs` (the command-line program, exit code and the first \
         line it prints on stderr); the test fails when this file differs from what the program prints, and \
         `SHIPCARGO_UPDATE_DOCS=1 cargo test -p shipcargo-cli --test bad_input` rewrites it. Exit code 2: bad \
         input, 1: a computation or an output that cannot be done. `<dir>` is the case's directory, `<root>` \
         the repository. The Python package raises the same messages as `InputError` (`.argument` the field), \
         `FileError` (`.filename`) or `SolverError` (docs/python.md); its own table is \
         [bad-input-python.md](bad-input-python.md).\n\n\
         Size limits, checked before anything is allocated: a model may have 2e6 beam elements \
         (`SHIPCARGO_MAX_ELEMENTS` raises it; about 4 kB per element), one harmonic balance problem or modal analysis about \
         12 GB (`SHIPCARGO_MAX_MEMORY_GB`), and 4 194 304 AFT samples per period.\n\n\
         | # | input | command | exit | message |\n|---|---|---|---|---|\n",
    );
    let cases = cases();
    assert!(cases.len() >= 30);
    let root_text = root().canonicalize().unwrap().display().to_string();
    for (i, case) in cases.iter().enumerate() {
        let dir = tempfile::tempdir().unwrap();
        for (name, content) in &case.files {
            std::fs::write(dir.path().join(name), content).unwrap();
        }
        let d = dir.path().display().to_string();
        let a: Vec<String> = case.args.iter().map(|s| s.replace("{dir}", &d)).collect();
        let refs: Vec<&str> = a.iter().map(|s| s.as_str()).collect();
        let t = std::time::Instant::now();
        let (code, _, err) = common::run(&refs);
        let wall = t.elapsed().as_secs_f64();
        let clean = |s: &str| {
            s.replace(&d, "<dir>")
                .replace(&root_text, "<root>")
                .replace(root().display().to_string().as_str(), "<root>")
                .replace('|', "\\|")
        };
        let line = clean(&first_line(&err));
        assert_eq!(code, case.exit, "{}: exit {code}, stderr: {err}", case.what);
        assert!(line.starts_with("error: "), "{}: {err}", case.what);
        assert!(wall < 10.0, "{}: took {wall} s", case.what);
        assert!(!err.contains("panicked"), "{}: {err}", case.what);
        let cmd = clean(&format!("shipcargo {}", a.join(" ")));
        table.push_str(&format!(
            "| {} | {} | `{cmd}` | {code} | {} |\n",
            i + 1,
            case.what,
            line.trim_start_matches("error: ")
        ));
    }
    let doc = root().join("docs/bad-input.md");
    if std::env::var_os("SHIPCARGO_UPDATE_DOCS").is_some() {
        std::fs::write(&doc, &table).unwrap();
    }
    let current = std::fs::read_to_string(&doc).unwrap_or_default();
    assert!(
        current == table,
        "docs/bad-input.md is not what the program prints now; regenerate it with \
         SHIPCARGO_UPDATE_DOCS=1 cargo test -p shipcargo-cli --test bad_input\n--- now:\n{table}"
    );
}

/// Outputs are replaced atomically: a run killed halfway, or one that fails, leaves the previous file as
/// it was.
#[test]
fn a_killed_or_failed_run_leaves_the_previous_output_in_place() {
    let dir = tempfile::tempdir().unwrap();
    let s = dir.path().join("s.toml");
    std::fs::write(&s, scenario("x", "x")).unwrap();
    let out = dir.path().join("w.csv");
    let h5 = dir.path().join("w.h5");
    let (code, _, err) = common::run(&[
        "sweep",
        s.to_str().unwrap(),
        "--linear",
        "--from",
        "0.5",
        "--to",
        "0.6",
        "--step",
        "0.05",
        "--out",
        h5.to_str().unwrap(),
        "--csv",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let (good_csv, good_h5) = (std::fs::read(&out).unwrap(), std::fs::read(&h5).unwrap());
    // a long nonlinear sweep into the same files, killed while it computes
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_shipcargo"))
        .args([
            "sweep",
            s.to_str().unwrap(),
            "--from",
            "0.2",
            "--to",
            "1.5",
            "--step",
            "0.001",
            "--out",
            h5.to_str().unwrap(),
            "--overwrite",
            "--csv",
            out.to_str().unwrap(),
        ])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(700));
    child.kill().unwrap();
    let _ = child.wait();
    assert_eq!(std::fs::read(&out).unwrap(), good_csv);
    assert_eq!(std::fs::read(&h5).unwrap(), good_h5);
    // a run that fails after the computation (the CSV's directory is missing) keeps the HDF5 it replaced
    // complete and writes no partial CSV
    let bad = dir.path().join("missing/w.csv");
    let (code, _, _) = common::run(&[
        "sweep",
        s.to_str().unwrap(),
        "--linear",
        "--from",
        "0.5",
        "--to",
        "0.6",
        "--step",
        "0.05",
        "--out",
        h5.to_str().unwrap(),
        "--overwrite",
        "--csv",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(!bad.exists());
    assert!(shipcargo_store_file_is_complete(&h5));
}

fn shipcargo_store_file_is_complete(p: &std::path::Path) -> bool {
    // an HDF5 file starts with its signature; a half-written one would not open
    let bytes = std::fs::read(p).unwrap();
    bytes.len() > 8 && &bytes[..8] == b"\x89HDF\r\n\x1a\n"
}
