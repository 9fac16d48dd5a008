//! Solving without the GIL, with Ctrl-C watched: the work runs on a thread
//! of rayon's global pool (threads that live as long as the process, so the
//! reader's per-thread caches of parsed formulas serve every later run),
//! while the calling thread, holding the GIL only for an
//! instant every [`POLL`], asks Python whether a signal is pending
//! (`PyErr_CheckSignals`, which runs Python's SIGINT handler: a
//! `KeyboardInterrupt`).
//!
//! The library's solver has no cancellation point, so an interrupted single
//! run is abandoned: the exception is raised at once and the solve, which
//! owns its data, finishes on its thread and is dropped (at most the
//! scenario's `max_steps` later). A Monte Carlo run stops cleanly instead:
//! `interrupt` asks it to claim no new sample, and the samples under way
//! finish before the exception is raised.

use std::sync::{mpsc, Mutex, PoisonError};
use std::time::Duration;

use pyo3::prelude::*;

/// How often the calling thread looks for a pending signal.
pub const POLL: Duration = Duration::from_millis(50);

/// Runs `work` on a pool thread without the GIL and returns its result; a
/// pending signal's exception (Ctrl-C: `KeyboardInterrupt`) is raised
/// instead. With `wait_after_interrupt`, `interrupt` is called and the work
/// is waited for before raising it; without, the work is abandoned.
pub fn run_watched<T, W, I>(
    py: Python<'_>,
    work: W,
    interrupt: I,
    wait_after_interrupt: bool,
) -> PyResult<T>
where
    T: Send + 'static,
    W: FnOnce() -> T + Send + 'static,
    I: Fn(),
{
    let (sender, receiver) = mpsc::channel();
    // In a mutex, so that the closures that wait without the GIL may
    // borrow it (a receiver is `Send` but not `Sync`).
    let receiver = Mutex::new(receiver);
    let wait = |timeout: Option<Duration>| {
        let receiver = receiver.lock().unwrap_or_else(PoisonError::into_inner);
        match timeout {
            Some(timeout) => receiver.recv_timeout(timeout),
            None => receiver
                .recv()
                .map_err(|_| mpsc::RecvTimeoutError::Disconnected),
        }
    };
    rayon::spawn(move || {
        // A panic (a bug) must not reach rayon, whose default is to abort
        // the process: caught, it drops the sender, and the caller raises.
        if let Ok(result) = std::panic::catch_unwind(std::panic::AssertUnwindSafe(work)) {
            // The receiver is gone only if the caller was interrupted.
            let _ = sender.send(result);
        }
    });
    loop {
        match py.detach(|| wait(Some(POLL))) {
            Ok(result) => return Ok(result),
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err(pyo3::exceptions::PyRuntimeError::new_err(
                    "internal error: the solve's thread ended without a result (please report it)",
                ))
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {
                if let Err(signal) = py.check_signals() {
                    interrupt();
                    if wait_after_interrupt {
                        let _ = py.detach(|| wait(None));
                    }
                    return Err(signal);
                }
            }
        }
    }
}
