//! `varmass mc`: Monte Carlo dispersion of a scenario. Each sample draws the
//! values of the file's `[[dispersion]]` ([`crate::dispersion`]) from its
//! own random stream (the library's
//! [`SampleStream`](varmass::dispersion::SampleStream): seed and sample
//! index), puts them in place of the values at their keys in the file's
//! document (parsed once), reads the document through the normal reader and
//! runs it as `varmass run` does ([`sample`]). The samples run in parallel and reach the table in index
//! order ([`runner`]); the table is streamed to `samples.csv` ([`table`])
//! with the columns of the nominal run ([`columns`]), and the statistics
//! go to `mc_summary.json` and the text summary ([`report`]; the values
//! wait for them in a [`column_store`], which goes to temporary files once
//! all its columns hold 2^21 values, so memory stays flat). A run may be
//! one block of the samples ([`shard`]), joined with the others by
//! `varmass mc-merge` ([`merge`]), and may stop once an output's standard
//! error is small enough ([`stop_rule`]). With `--out`, the plots
//! (histograms, landing ellipses, running mean) are drawn from the rows as
//! they stream ([`plots`], [`ellipse`]). Built with the cargo feature
//! `parquet`, the table also goes to `samples.parquet` as it streams
//! (`parquet_table`).

pub mod column_store;
pub mod columns;
pub mod ellipse;
pub mod merge;
#[cfg(feature = "parquet")]
pub mod parquet_table;
pub mod plots;
pub mod report;
pub mod runner;
pub mod sample;
pub mod shard;
pub mod stop_rule;
pub mod table;
