//! An interrupted `varmass run --out DIR` (SIGINT, and with the `ctrlc`
//! crate's `termination` feature SIGTERM and SIGHUP) removes its temporary
//! folder before it exits, with code [`EXIT_INTERRUPTED`].
//!
//! The folders being written are registered here ([`watch`], [`forget`]);
//! the handler, on its own thread, takes the same lock, so a swap in
//! progress ([`hold`], held by [`Staging::commit`](super::Staging::commit))
//! finishes before the handler tidies and exits. A process killed outright
//! (SIGKILL) cannot tidy: the next run into the same DIR does
//! ([`tidy_stale`](super::staging::tidy_stale)).
//!
//! `varmass mc` keeps its finished samples instead ([`keep_finished`]): the
//! first signal only asks the run to stop ([`requested`]), so that the
//! samples under way finish and the output is written; a second signal
//! tidies and exits as above.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, MutexGuard, OnceLock, PoisonError};
use std::time::Duration;

use crate::console;
use crate::output::staging::remove_output;

/// Exit code of a run ended by a signal (128 + SIGINT, whichever signal).
pub const EXIT_INTERRUPTED: i32 = 130;

/// Temporary folders being written.
static ACTIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Whether the handler is installed (once per process).
static INSTALLED: OnceLock<bool> = OnceLock::new();

/// Whether the first signal only asks the run to stop ([`keep_finished`]).
static KEEP_FINISHED: AtomicBool = AtomicBool::new(false);

/// Whether a signal asked the run to stop.
static REQUESTED: AtomicBool = AtomicBool::new(false);

/// The registry, locked (a panic elsewhere does not stop the tidying).
pub fn hold() -> MutexGuard<'static, Vec<PathBuf>> {
    ACTIVE.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Registers `folder` to be removed on an interruption, installing the
/// handler on first use. If the handler cannot be installed (another one is
/// already, in a program embedding this library), signals keep their
/// default effect and the next run tidies.
pub fn watch(folder: &Path) {
    install();
    hold().push(folder.to_path_buf());
}

fn install() {
    INSTALLED.get_or_init(|| ctrlc::set_handler(on_signal).is_ok());
}

/// Makes the first signal ask the run to stop rather than end the process
/// ([`requested`] turns true); a second one ends it as before.
pub fn keep_finished() {
    KEEP_FINISHED.store(true, Ordering::SeqCst);
    install();
}

/// Whether a signal has asked the run to stop (under [`keep_finished`]).
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}

/// Asks a run to stop as a first signal does under [`keep_finished`],
/// without a signal: for a program that embeds the command line and
/// watches its own signals (the Python bindings).
pub fn request() {
    REQUESTED.store(true, Ordering::SeqCst);
}

/// Forgets an earlier request to stop, before a new run in the same
/// process (a signal handler's request, or [`request`]).
pub fn clear() {
    REQUESTED.store(false, Ordering::SeqCst);
}

/// Unregisters `folder` (written and moved in, or removed).
pub fn forget(folder: &Path) {
    hold().retain(|p| p != folder);
}

/// The handler: removes every registered folder, then exits.
fn on_signal() {
    if KEEP_FINISHED.load(Ordering::SeqCst) && !REQUESTED.swap(true, Ordering::SeqCst) {
        console::note(
            "varmass: interrupted: finishing the samples under way and keeping those done (interrupt again to abandon them)",
        );
        return;
    }
    let active = hold();
    for folder in active.iter() {
        // The main thread may still be creating a file in it: try again.
        for _ in 0..100 {
            if remove_output(folder).is_ok() || !folder.exists() {
                break;
            }
            std::thread::sleep(Duration::from_millis(10));
        }
        if folder.exists() {
            console::note(&format!(
                "varmass: interrupted; could not remove {}",
                folder.display()
            ));
        }
    }
    console::note("varmass: interrupted");
    std::process::exit(EXIT_INTERRUPTED);
}
