//! The samples solved in parallel: a rayon pool of `--threads` threads
//! claims blocks of [`BLOCK`] sample indices in increasing order from a
//! shared counter, and the calling thread receives the finished blocks and
//! hands the rows on in index order (a reorder buffer holds the few that
//! finish early), so the table is streamed in order with memory bounded by
//! the rows in flight. Sending rows by block spares the calling thread a
//! wake-up per sample.
//!
//! The receiver of the rows may stop the run ([`Flow::Stop`], the stop rule
//! of `--until-sem`): no row after that one is handed on. An interruption
//! (see [`interrupt::keep_finished`]) stops the claiming: the samples under
//! way finish, and the rows handed on are exactly samples `start..start +
//! n` for some n, whatever the threads did.

use std::collections::BTreeMap;
use std::ops::Range;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc;

use anyhow::{Context as _, Result};

use crate::monte_carlo::columns::Cell;
use crate::monte_carlo::sample::{SampleContext, SampleRow};
use crate::output::interrupt;

/// Samples a thread claims at a time.
pub const BLOCK: u64 = 8;

/// What the receiver of a row wants next.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    /// The next row.
    Continue,
    /// No more rows: the run is over.
    Stop,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Ending {
    /// Whether an interruption stopped the run before the range was done
    /// (not the receiver's [`Flow::Stop`]).
    pub interrupted: bool,
}

/// Runs samples `range` of `context` on `threads` threads, passing each
/// row to `deliver` in index order until it says [`Flow::Stop`]. An error
/// of `deliver` (a full disk) stops the run and is returned.
pub fn run(
    context: &SampleContext<'_>,
    range: Range<u64>,
    threads: usize,
    mut deliver: impl FnMut(SampleRow) -> Result<Flow>,
) -> Result<Ending> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("varmass-mc-{i}"))
        .build()
        .context("cannot start the threads")?;
    let next = AtomicU64::new(range.start);
    let stop = AtomicBool::new(false);
    let (sender, receiver) = mpsc::channel::<Vec<SampleRow>>();
    let mut outcome: Result<()> = Ok(());
    let mut expected = range.start;
    let mut stopped = false;
    pool.in_place_scope(|scope| {
        for _ in 0..threads {
            let sender = sender.clone();
            let (next, stop, end) = (&next, &stop, range.end);
            scope.spawn(move |_| loop {
                let first = next.fetch_add(BLOCK, Ordering::Relaxed);
                if first >= end {
                    break;
                }
                let mut rows = Vec::with_capacity(BLOCK as usize);
                for index in first..(first + BLOCK).min(end) {
                    if stop.load(Ordering::Relaxed) || interrupt::requested() {
                        break;
                    }
                    rows.push(
                        catch_unwind(AssertUnwindSafe(|| context.run(index)))
                            .unwrap_or_else(|_| panicked(context, index)),
                    );
                }
                let short = rows.len() < ((first + BLOCK).min(end) - first) as usize;
                if sender.send(rows).is_err() || short {
                    break;
                }
            });
        }
        drop(sender);
        let mut pending: BTreeMap<u64, SampleRow> = BTreeMap::new();
        'rows: for rows in receiver {
            for row in rows {
                pending.insert(row.index, row);
            }
            while let Some(row) = pending.remove(&expected) {
                expected += 1;
                match deliver(row) {
                    Ok(Flow::Continue) => {}
                    Ok(Flow::Stop) => {
                        stopped = true;
                        stop.store(true, Ordering::Relaxed);
                        break 'rows;
                    }
                    Err(e) => {
                        stop.store(true, Ordering::Relaxed);
                        outcome = Err(e);
                        break 'rows;
                    }
                }
            }
        }
    });
    outcome?;
    Ok(Ending {
        interrupted: !stopped && expected < range.end,
    })
}

/// The row of a sample whose run panicked (a bug): recorded as its failure.
fn panicked(context: &SampleContext<'_>, index: u64) -> SampleRow {
    SampleRow {
        index,
        inputs: context.draw(index).0,
        failure: Some("internal error: the run panicked (please report it)".into()),
        outputs: vec![Cell::Empty; context.columns.len()],
        unlisted: Vec::new(),
    }
}
