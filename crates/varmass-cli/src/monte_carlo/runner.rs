//! The samples solved in parallel: a rayon pool of `--threads` threads
//! claims sample indices in increasing order from a shared counter, and the
//! calling thread receives the finished rows and hands them on in index
//! order (a reorder buffer holds the few that finish early), so the table is
//! streamed in order with memory bounded by the rows in flight.
//!
//! An interruption (see [`interrupt::keep_finished`]) stops the claiming:
//! the samples under way finish, and since indices were claimed in order,
//! the rows delivered are exactly samples `start..start + n` for some n.

use std::collections::BTreeMap;
use std::ops::Range;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc;

use anyhow::{Context as _, Result};

use crate::monte_carlo::columns::Cell;
use crate::monte_carlo::sample::{SampleContext, SampleRow};
use crate::output::interrupt;

/// Runs samples `range` of `context` on `threads` threads, passing each
/// row to `deliver` in index order. Returns whether an interruption stopped
/// the run early. An error of `deliver` (a full disk) stops the run and is
/// returned.
pub fn run(
    context: &SampleContext,
    range: Range<u64>,
    threads: usize,
    mut deliver: impl FnMut(SampleRow) -> Result<()>,
) -> Result<bool> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("varmass-mc-{i}"))
        .build()
        .context("cannot start the threads")?;
    let next = AtomicU64::new(range.start);
    let stop = AtomicBool::new(false);
    let (sender, receiver) = mpsc::channel::<SampleRow>();
    let mut outcome: Result<()> = Ok(());
    let mut expected = range.start;
    pool.in_place_scope(|scope| {
        for _ in 0..threads {
            let sender = sender.clone();
            let (next, stop, end) = (&next, &stop, range.end);
            scope.spawn(move |_| loop {
                if stop.load(Ordering::Relaxed) || interrupt::requested() {
                    break;
                }
                let index = next.fetch_add(1, Ordering::Relaxed);
                if index >= end {
                    break;
                }
                let row = catch_unwind(AssertUnwindSafe(|| context.run(index)))
                    .unwrap_or_else(|_| panicked(context, index));
                if sender.send(row).is_err() {
                    break;
                }
            });
        }
        drop(sender);
        let mut pending: BTreeMap<u64, SampleRow> = BTreeMap::new();
        'rows: for row in receiver {
            pending.insert(row.index, row);
            while let Some(row) = pending.remove(&expected) {
                if let Err(e) = deliver(row) {
                    stop.store(true, Ordering::Relaxed);
                    outcome = Err(e);
                    break 'rows;
                }
                expected += 1;
            }
        }
    });
    outcome?;
    Ok(expected < range.end)
}

/// The row of a sample whose run panicked (a bug): recorded as its failure.
fn panicked(context: &SampleContext, index: u64) -> SampleRow {
    SampleRow {
        index,
        inputs: context.draw(index).0,
        failure: Some("internal error: the run panicked (please report it)".into()),
        outputs: vec![Cell::Empty; context.columns.len()],
        unlisted: Vec::new(),
    }
}
