//! Fuzzes the beam-model TOML front-end: parse, validate (size limits included), assemble and solve the
//! static state. Every input must end in a model or a typed error, never a panic, a hang or an allocation
//! beyond the element limit (lowered here so that one input stays small).
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    std::env::set_var("SHIPCARGO_MAX_ELEMENTS", "20000");
    let text = String::from_utf8_lossy(data);
    if let Ok(model) = shipcargo_beam::schema::parse_model(&text) {
        if let Ok(asm) = model.assemble() {
            let _ = asm.solve_static();
        }
    }
});
