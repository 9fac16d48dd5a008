//! Monte Carlo dispersion: distributions of a scenario's inputs, the random
//! numbers of each sample, and the statistics of the outputs.
//!
//! - [`Distribution`]: normal, truncated normal, uniform, triangular,
//!   lognormal, or a choice with weights; validated constructors
//!   ([`DistributionError`]), closed-form [`mean`](Distribution::mean) and
//!   [`sd`](Distribution::sd), drawn by the inverse CDF of one uniform
//!   number ([`Distribution::quantile`]).
//! - [`SampleStream`]: reproducibility. Sample k of a run with seed s reads
//!   ChaCha20 keyed by s on stream k (`rand_chacha`'s `set_stream`), entry j
//!   at the start of block j, so sample k draws the same values whatever
//!   the thread count, the order of the samples or the shard it is in.
//! - [`Dispersion`]: the entries of a scenario drawn together, with
//!   correlated pairs through a Gaussian copula ([`Correlation`]).
//! - [`Statistics`]: mean, sd, standard error of the mean and exact
//!   percentiles of one output, accumulated in sample-index order.
//! - [`normal`]: Φ and Φ⁻¹ (AS 241) in double precision.
//!
//! ```
//! use varmass::dispersion::{Dispersion, Distribution, Statistics};
//!
//! // An exhaust speed of 2500 ± 25 m/s; the burnout speed c ln(4).
//! let dispersion = Dispersion::new(vec![Distribution::normal(2500.0, 25.0)?], &[])?;
//! let speeds: Vec<f64> = (0..4000)
//!     .map(|k| dispersion.draw_vec(7, k)[0] * 4f64.ln())
//!     .collect();
//! let stats = Statistics::of(&speeds).unwrap();
//! let exact = 2500.0 * 4f64.ln();
//! assert!((stats.mean - exact).abs() < 4.0 * stats.standard_error);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod distribution;
pub mod normal;
mod sampler;
mod statistics;

pub use distribution::{Distribution, DistributionError};
pub use sampler::{open_uniform, Correlation, Dispersion, DispersionError, SampleStream};
pub use statistics::{percentile, percentile_ranks, RunningMoments, Statistics, PERCENTILES};
