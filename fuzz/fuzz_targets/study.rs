//! Fuzzes the study TOML (`shipcargo study`): parse and check the study (the base scenario read from
//! data/scenarios), count its cases, and expand them when there are few, applying every case's values to
//! the base scenario's text.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../data/scenarios");
    let Ok(study) = shipcargo_study::Study::from_str_in(&text, &dir, "fuzz.toml") else {
        return;
    };
    if shipcargo_study::cases::count(&study) <= 1000 {
        for case in shipcargo_study::expand(&study) {
            let _ = shipcargo_study::runner::case_scenario(&study, &case);
        }
    }
});
