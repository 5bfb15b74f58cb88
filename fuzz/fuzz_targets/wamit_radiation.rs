//! Fuzzes the WAMIT `.1` reader: any text must give a database part or a typed error, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;
use shipcargo_hydro::wamit::{parse_radiation, FirstColumn, Scales, WamitOptions};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let s = Scales {
        rho: 1025.0,
        g: 9.81,
        ulen: 2.0,
    };
    for first_column in [FirstColumn::Period, FirstColumn::Omega] {
        let opt = WamitOptions {
            first_column,
            transpose_radiation: data.len() % 2 == 0,
            ..Default::default()
        };
        let _ = parse_radiation(&text, "fuzz.1", &opt, &s);
    }
});
