//! The `[[dispersion]]` section of a scenario file: which values of the
//! file `varmass mc` draws for each sample, and from what distribution.
//!
//! ```toml
//! [[dispersion]]
//! key = "parameters.w"            # a dotted path to a number of this file
//! distribution = "normal"
//! mean = 2000.0                   # optional: the file's value
//! sd = 20.0
//! correlation = { key = "parameters.alpha", coefficient = 0.5 }   # optional
//! ```
//!
//! [`entries::read`] checks every entry at its place (the key must exist:
//! a missing one is refused with the nearest existing path suggested);
//! [`keys`] finds a path in the parsed file. The sample runs are in
//! [`crate::monte_carlo`].

pub mod entries;
pub mod keys;

pub use entries::{read, Choice, Entry, Plan, DISTRIBUTIONS};
