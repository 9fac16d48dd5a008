//! The random numbers of one sample, and a set of distributions drawn
//! together with optional correlated pairs ([`Dispersion`]).
//!
//! Each sample has its own stream: ChaCha20 keyed by the seed (its eight
//! little-endian bytes, then 24 zero bytes) with the stream number set to
//! the sample's index ([`SampleStream`]). Entry j of a sample reads the one
//! 64-bit number at word 16·j of that stream (the start of block j), so a
//! draw depends only on (seed, sample index, entry index): never on the
//! order in which samples run, the thread that runs them, nor on how many
//! numbers other entries use.

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha20Rng;
use thiserror::Error;

use super::distribution::Distribution;
use super::normal::standard_normal_quantile;

/// A uniform number in the open interval (0, 1) from the next 64 bits of
/// `rng`: the top 53 bits k give (k + 1/2) / 2⁵³, so 0 and 1 never occur
/// and the values are symmetric about 1/2.
pub fn open_uniform(rng: &mut impl RngCore) -> f64 {
    let bits = rng.next_u64() >> 11;
    (bits as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

impl Distribution {
    /// One draw: the quantile of one [`open_uniform`] number of `rng`.
    pub fn sample(&self, rng: &mut impl RngCore) -> f64 {
        self.quantile(open_uniform(rng))
    }
}

/// The random stream of one sample: ChaCha20 keyed by the seed, on the
/// stream numbered by the sample's index.
#[derive(Debug, Clone)]
pub struct SampleStream {
    rng: ChaCha20Rng,
}

impl SampleStream {
    /// Words (32-bit) of the stream between two entries' numbers: one
    /// ChaCha block.
    pub const WORDS_PER_ENTRY: u128 = 16;

    /// The stream of sample `index` under `seed`.
    pub fn new(seed: u64, index: u64) -> Self {
        let mut key = [0u8; 32];
        key[..8].copy_from_slice(&seed.to_le_bytes());
        let mut rng = ChaCha20Rng::from_seed(key);
        rng.set_stream(index);
        Self { rng }
    }

    /// The uniform number (in (0, 1)) of entry `entry`: the 64 bits at word
    /// 16·entry of the stream.
    pub fn uniform(&mut self, entry: usize) -> f64 {
        self.rng.set_word_pos(Self::WORDS_PER_ENTRY * entry as u128);
        open_uniform(&mut self.rng)
    }

    /// The generator itself, positioned where the last call left it.
    pub fn rng(&mut self) -> &mut ChaCha20Rng {
        &mut self.rng
    }
}

/// A correlation between two entries of a [`Dispersion`], through a
/// Gaussian copula: their standard normals have correlation `coefficient`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Correlation {
    /// The first entry's index.
    pub first: usize,
    /// The second entry's index.
    pub second: usize,
    /// The correlation of their underlying standard normals, in [−1, 1]
    /// (for two normal entries, the correlation of the values themselves).
    pub coefficient: f64,
}

/// Why a set of correlations is refused.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DispersionError {
    /// An index beyond the entries.
    #[error("entry {index} does not exist (there are {count})")]
    NoSuchEntry {
        /// The index.
        index: usize,
        /// Number of entries.
        count: usize,
    },
    /// An entry correlated with itself.
    #[error("entry {index} cannot be correlated with itself")]
    SelfCorrelation {
        /// The index.
        index: usize,
    },
    /// An entry in more than one correlation.
    #[error("entry {index} is already in a correlation: each entry may be in one pair")]
    InTwoPairs {
        /// The index.
        index: usize,
    },
    /// A coefficient outside [−1, 1].
    #[error("the correlation coefficient must be in [-1, 1], got {coefficient}")]
    CoefficientRange {
        /// The value given.
        coefficient: f64,
    },
    /// A choice in a correlation.
    #[error(
        "entry {index} is a choice among values: only continuous distributions can be correlated"
    )]
    Discrete {
        /// The index.
        index: usize,
    },
}

/// How entry j is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Role {
    /// On its own: the quantile of its uniform number.
    Alone,
    /// The first of a pair: z = Φ⁻¹(u).
    First,
    /// The second of a pair with `first`: z = ρ z_first + √(1 − ρ²) Φ⁻¹(u).
    Second { first: usize, coefficient: f64 },
}

/// Distributions drawn together for each sample, entry j from the j-th
/// number of the sample's stream, with optional correlated pairs.
#[derive(Debug, Clone, PartialEq)]
pub struct Dispersion {
    distributions: Vec<Distribution>,
    roles: Vec<Role>,
}

impl Dispersion {
    /// The entries `distributions`, with each correlation's pair drawn
    /// through a Gaussian copula. An entry may be in at most one pair.
    pub fn new(
        distributions: Vec<Distribution>,
        correlations: &[Correlation],
    ) -> Result<Self, DispersionError> {
        let count = distributions.len();
        let mut roles = vec![Role::Alone; count];
        for c in correlations {
            for index in [c.first, c.second] {
                if index >= count {
                    return Err(DispersionError::NoSuchEntry { index, count });
                }
                if roles[index] != Role::Alone {
                    return Err(DispersionError::InTwoPairs { index });
                }
                if !distributions[index].is_continuous() {
                    return Err(DispersionError::Discrete { index });
                }
            }
            if c.first == c.second {
                return Err(DispersionError::SelfCorrelation { index: c.first });
            }
            if !(-1.0..=1.0).contains(&c.coefficient) {
                return Err(DispersionError::CoefficientRange {
                    coefficient: c.coefficient,
                });
            }
            // The earlier entry leads, so that each is drawn after its lead.
            let (first, second) = (c.first.min(c.second), c.first.max(c.second));
            roles[first] = Role::First;
            roles[second] = Role::Second {
                first,
                coefficient: c.coefficient,
            };
        }
        Ok(Self {
            distributions,
            roles,
        })
    }

    /// Number of entries.
    pub fn len(&self) -> usize {
        self.distributions.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.distributions.is_empty()
    }

    /// The entries' distributions, in order.
    pub fn distributions(&self) -> &[Distribution] {
        &self.distributions
    }

    /// The values of sample `index` under `seed`, one per entry, into
    /// `values` (of length [`len`](Self::len)). `normals` holds the
    /// standard normals of the pairs' leads; both buffers are the caller's,
    /// so a draw allocates nothing.
    pub fn draw(&self, seed: u64, index: u64, values: &mut [f64], normals: &mut [f64]) {
        let mut stream = SampleStream::new(seed, index);
        for (j, distribution) in self.distributions.iter().enumerate() {
            let u = stream.uniform(j);
            let value = match self.roles[j] {
                Role::Alone => distribution.quantile(u),
                Role::First => {
                    let z = standard_normal_quantile(u);
                    if let Some(slot) = normals.get_mut(j) {
                        *slot = z;
                    }
                    distribution.from_standard_normal(z)
                }
                Role::Second { first, coefficient } => {
                    let lead = normals.get(first).copied().unwrap_or(0.0);
                    let own = standard_normal_quantile(u);
                    let z = coefficient * lead + (1.0 - coefficient * coefficient).sqrt() * own;
                    distribution.from_standard_normal(z)
                }
            };
            if let Some(slot) = values.get_mut(j) {
                *slot = value;
            }
        }
    }

    /// The values of sample `index` under `seed`, in a new vector.
    pub fn draw_vec(&self, seed: u64, index: u64) -> Vec<f64> {
        let mut values = vec![0.0; self.len()];
        let mut normals = vec![0.0; self.len()];
        self.draw(seed, index, &mut values, &mut normals);
        values
    }
}
