//! Fuzzes the WAMIT `.hst` and `.gdf` header readers.
#![no_main]
use libfuzzer_sys::fuzz_target;
use shipcargo_hydro::wamit::{parse_gdf_header, parse_hydrostatics, Scales};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let s = Scales {
        rho: 1025.0,
        g: 9.81,
        ulen: 3.0,
    };
    let _ = parse_hydrostatics(&text, "fuzz.hst", &s);
    let _ = parse_gdf_header(&text, "fuzz.gdf");
});
