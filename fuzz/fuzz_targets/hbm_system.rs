//! Fuzzes the harmonic balance system TOML (`shipcargo hbm`): parse, build the problem (memory limit lowered
//! to 0.5 GB per input), factorise at the first continuation frequency and evaluate the residual of the
//! linear response once.
#![no_main]
use libfuzzer_sys::fuzz_target;
use shipcargo_hbm::SystemSpec;

fuzz_target!(|data: &[u8]| {
    std::env::set_var("SHIPCARGO_MAX_MEMORY_GB", "0.5");
    let text = String::from_utf8_lossy(data);
    let Ok(spec) = SystemSpec::from_toml_str(&text) else {
        return;
    };
    let Ok(problem) = spec.build() else { return };
    let omega = spec.continuation.as_ref().map_or(1.0, |c| c.from);
    if let Ok(mut fd) = problem.frequency_data(omega) {
        let x = problem.linear_guess(&fd, 1.0);
        let _ = problem.eval(&mut fd, &x, 1.0, true);
    }
});
