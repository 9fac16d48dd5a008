//! `varmass mc`: Monte Carlo dispersion of a scenario. Each sample draws the
//! values of the file's `[[dispersion]]` ([`crate::dispersion`]) from its
//! own random stream (the library's
//! [`SampleStream`](varmass::dispersion::SampleStream): seed and sample
//! index), writes them into the file's text at their keys, reads the text
//! again through the normal reader and runs it as `varmass run` does
//! ([`sample`]). The samples run in parallel and reach the table in index
//! order ([`runner`]); the table is streamed to `samples.csv` ([`table`])
//! with the columns of the nominal run ([`columns`]), and the statistics
//! go to `mc_summary.json` and the text summary ([`report`]); the plots
//! (histograms, landing ellipses, running mean) are drawn from the rows as
//! they stream ([`plots`], [`ellipse`]).

pub mod columns;
pub mod ellipse;
pub mod plots;
pub mod report;
pub mod runner;
pub mod sample;
pub mod table;
