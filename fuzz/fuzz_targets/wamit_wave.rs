//! Fuzzes the WAMIT `.2/.3/.3fk/.3sc` (excitation) and `.4` (RAO) reader.
#![no_main]
use libfuzzer_sys::fuzz_target;
use shipcargo_hydro::wamit::{parse_wave, Scales, WamitOptions, WaveKind};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let s = Scales {
        rho: 1025.0,
        g: 9.81,
        ulen: 1.0,
    };
    let opt = WamitOptions::default();
    let _ = parse_wave(&text, "fuzz.3", WaveKind::Excitation, &opt, &s);
    let _ = parse_wave(&text, "fuzz.4", WaveKind::Motion, &opt, &s);
});
