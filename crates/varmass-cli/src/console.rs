//! Checked writes to standard output and standard error.
//!
//! `println!` panics when stdout cannot be written (a closed pipe, as in
//! `varmass examples | head -1`, or a full disk); every command writes
//! through [`print()`] instead, which returns a [`StdoutError`]. `main` then
//! exits quietly with code 0 on a broken pipe (the reader has all it
//! wanted) and with code 1 and a message on any other write error. Messages
//! on stderr go through [`note`], which never fails.

use std::fmt;
use std::io::{self, Write as _};

/// Standard output could not be written.
#[derive(Debug)]
pub struct StdoutError(pub io::Error);

impl StdoutError {
    /// Whether the reader went away (`EPIPE`): not a failure of the run.
    pub fn is_broken_pipe(&self) -> bool {
        self.0.kind() == io::ErrorKind::BrokenPipe
    }
}

impl fmt::Display for StdoutError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // The cause is the error's `source`, which the message's chain
        // prints after this (`: No space left on device`), once.
        write!(f, "cannot write to standard output")
    }
}

impl std::error::Error for StdoutError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&self.0)
    }
}

/// Writes `text` to stdout and flushes it.
pub fn print(text: &str) -> Result<(), StdoutError> {
    let mut out = io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(StdoutError)
}

/// Writes `text` and a line break to stderr, ignoring any error (there is
/// nowhere left to report it).
pub fn note(text: &str) {
    let mut err = io::stderr().lock();
    let _ = err
        .write_all(text.as_bytes())
        .and_then(|()| err.write_all(b"\n"))
        .and_then(|()| err.flush());
}

/// Whether `error` is a broken pipe on stdout anywhere in its chain.
pub fn is_broken_pipe(error: &anyhow::Error) -> bool {
    error.chain().any(|cause| {
        cause
            .downcast_ref::<StdoutError>()
            .is_some_and(StdoutError::is_broken_pipe)
    })
}
