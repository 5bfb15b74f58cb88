//! Fuzzes the scenario TOML (`shipcargo run | sweep | modes`, `shipcargo vessel`): parse, the scenario
//! tables, and the coupled model (two-way or one-way, with the vessel when the input names one). Paths are
//! relative to the reference vessel's directory, so inputs may use its station table and database.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    std::env::set_var("SHIPCARGO_MAX_ELEMENTS", "20000");
    std::env::set_var("SHIPCARGO_MAX_MEMORY_GB", "0.5");
    let text = String::from_utf8_lossy(data);
    let base = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../data/reference-vessel");
    if let Ok(s) = shipcargo_vessel::ScenarioText::parse(&text, "fuzz.toml", &base) {
        let _ = shipcargo_coupled::CoupledModel::from_scenario(&s);
    }
});
