//! The study files shipped in studies/ parse, expand to the documented number of cases, and their first and
//! last cases make valid scenarios (paths exist, generated layouts are accepted by the coupled model).
use shipcargo_study::runner::case_scenario;
use shipcargo_study::{expand, Study};

#[test]
fn shipped_study_files_expand_to_valid_scenarios() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    for (file, cases) in [
        ("studies/middle-saddle/study.toml", 56),
        ("studies/thesis-parametric/saddles.toml", 744),
        ("studies/thesis-parametric/lashing.toml", 676),
        ("studies/thesis-parametric/cargo.toml", 324),
        ("studies/thesis-parametric/cargo-115m-8m.toml", 372),
        ("studies/thesis-parametric/cargo-115m-12m.toml", 372),
        ("studies/thesis-parametric/saddle-tolerances.toml", 600),
        ("studies/thesis-parametric/stoppers.toml", 272),
    ] {
        let s = Study::from_path(&root.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        let all = expand(&s);
        assert_eq!(all.len(), cases, "{file}");
        for c in [&all[0], &all[all.len() - 1]] {
            let t = case_scenario(&s, c).unwrap_or_else(|e| panic!("{file} {}: {e}", c.name));
            let text = toml::to_string(&t).unwrap();
            let dir = s.base_path.parent().unwrap();
            let sc = shipcargo_vessel::ScenarioText::parse(&text, &c.name, dir).unwrap();
            shipcargo_coupled::CoupledModel::from_scenario(&sc)
                .unwrap_or_else(|e| panic!("{file} {}: {e}", c.name));
        }
    }
}
