//! Solving without the GIL, with Ctrl-C watched: the work runs on a solver
//! thread that belongs to the calling Python thread (started on its first
//! run and kept, so that the reader's per-thread caches of parsed formulas
//! serve every later run, and a run costs no thread start), while the calling thread, holding the GIL only for an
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

use std::cell::RefCell;
use std::sync::{mpsc, Mutex, PoisonError};
use std::time::Duration;

use pyo3::prelude::*;

/// How often the calling thread looks for a pending signal.
pub const POLL: Duration = Duration::from_millis(50);

/// A job for a solver thread.
type Job = Box<dyn FnOnce() + Send>;

thread_local! {
    /// The calling thread's solver thread, by the sending end of its jobs
    /// (dropped with the calling thread, which ends the solver thread).
    static SOLVER: RefCell<Option<mpsc::Sender<Job>>> = const { RefCell::new(None) };
}

/// Hands `job` to the calling thread's solver thread, starting one if it
/// has none (or its last one is gone).
fn submit(job: Job) -> PyResult<()> {
    SOLVER.with(|slot| {
        let mut slot = slot.borrow_mut();
        let job = match slot.as_ref() {
            Some(jobs) => match jobs.send(job) {
                Ok(()) => return Ok(()),
                Err(mpsc::SendError(job)) => job,
            },
            None => job,
        };
        let (jobs, queue) = mpsc::channel::<Job>();
        std::thread::Builder::new()
            .name("varmass-solver".into())
            .spawn(move || {
                for job in queue {
                    job();
                }
            })
            .map_err(|e| {
                pyo3::exceptions::PyRuntimeError::new_err(format!("cannot start a thread: {e}"))
            })?;
        // A new channel's receiver is alive: the send cannot fail.
        let _ = jobs.send(job);
        *slot = Some(jobs);
        Ok(())
    })
}

/// Forgets the calling thread's solver thread (busy with an abandoned
/// run): the next run starts a new one, and the old one ends after its job.
fn abandon_solver() {
    SOLVER.with(|slot| slot.borrow_mut().take());
}

/// Runs `work` on the solver thread without the GIL and returns its result; a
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
    submit(Box::new(move || {
        // A panic (a bug) is caught, so that the solver thread lives on: it
        // drops the sender, and the caller raises.
        if let Ok(result) = std::panic::catch_unwind(std::panic::AssertUnwindSafe(work)) {
            // The receiver is gone only if the caller was interrupted.
            let _ = sender.send(result);
        }
    }))?;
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
                    } else {
                        abandon_solver();
                    }
                    return Err(signal);
                }
            }
        }
    }
}
