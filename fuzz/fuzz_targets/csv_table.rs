//! Fuzzes the CSV table reader and the assembly of a single table into a database.
#![no_main]
use libfuzzer_sys::fuzz_target;
use shipcargo_hydro::table::{assemble_tables, parse_table};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(t) = parse_table(&text, "fuzz.csv") {
        let _ = assemble_tables(vec![t]);
    }
});
