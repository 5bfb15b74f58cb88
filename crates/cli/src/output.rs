//! Printing command output: lines are gathered in a buffer and written at once, so a reader that goes
//! away (`| head`) ends the program quietly instead of making every later `println!` fail.

use crate::CliError;

/// Appends a line to the output buffer (printed at once by [`emit`], so a closed pipe is not a panic).
#[macro_export]
macro_rules! outln {
    ($s:expr, $($arg:tt)*) => {{
        use std::fmt::Write as _;
        let _ = writeln!($s, $($arg)*);
    }};
}

/// Writes the output; a reader that went away (`| head`) is not an error.
pub fn emit(text: &str) -> Result<(), CliError> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(CliError::failed(format!("writing the output: {e}"))),
    }
}
