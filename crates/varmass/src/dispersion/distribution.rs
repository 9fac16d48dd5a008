//! A [`Distribution`] of one input: normal, normal truncated to bounds,
//! uniform, triangular, lognormal, or a choice among values with weights.
//! Constructors validate their parameters ([`DistributionError`]); drawing
//! is by the inverse CDF ([`Distribution::quantile`]) of one uniform number,
//! so every distribution uses exactly one number of the random stream.

use thiserror::Error;

use super::normal::{
    standard_normal_cdf, standard_normal_quantile, standard_normal_quantile_from_tail,
    standard_normal_upper_tail,
};

/// Why a distribution's parameters are refused.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DistributionError {
    /// A parameter is NaN or infinite.
    #[error("`{name}` must be finite, got {value}")]
    NotFinite {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A standard deviation below zero.
    #[error("the standard deviation must not be negative, got {sd}")]
    NegativeDeviation {
        /// The value given.
        sd: f64,
    },
    /// A lower bound not below the upper bound.
    #[error("the lower bound {low} must be below the upper bound {high}")]
    EmptyRange {
        /// Lower bound.
        low: f64,
        /// Upper bound.
        high: f64,
    },
    /// Bounds of a truncated normal that leave its mean outside.
    #[error("the bounds [{low}, {high}] exclude the mean {mean}")]
    BoundsExcludeMean {
        /// Lower bound (−∞ when none).
        low: f64,
        /// Upper bound (+∞ when none).
        high: f64,
        /// The mean of the normal before truncation.
        mean: f64,
    },
    /// A triangular mode outside its bounds.
    #[error("the mode {mode} is outside [{low}, {high}]")]
    ModeOutside {
        /// Lower bound.
        low: f64,
        /// The mode.
        mode: f64,
        /// Upper bound.
        high: f64,
    },
    /// A lognormal with a mean that is not positive.
    #[error("a lognormal value is positive: its mean must be > 0, got {mean}")]
    NonPositiveMean {
        /// The mean given.
        mean: f64,
    },
    /// A choice among no values.
    #[error("a choice needs at least one value")]
    EmptyChoice,
    /// Weights that do not match the values.
    #[error("{weights} weights for {values} values")]
    WeightCount {
        /// Number of weights.
        weights: usize,
        /// Number of values.
        values: usize,
    },
    /// A negative or non-finite weight, or weights summing to zero.
    #[error("weight {index} is {weight}: weights must be finite, >= 0, and not all 0")]
    BadWeight {
        /// Its index (from 0).
        index: usize,
        /// Its value.
        weight: f64,
    },
}

/// The laws, with their parameters already checked and derived.
#[derive(Debug, Clone, PartialEq)]
enum Law {
    Normal {
        mean: f64,
        sd: f64,
    },
    TruncatedNormal {
        mean: f64,
        sd: f64,
        low: f64,
        high: f64,
        /// Φ((low − mean)/sd) and 1 − Φ((high − mean)/sd): the tails cut off.
        below: f64,
        above: f64,
    },
    Uniform {
        low: f64,
        high: f64,
    },
    Triangular {
        low: f64,
        mode: f64,
        high: f64,
    },
    LogNormal {
        /// Mean and standard deviation of ln X.
        mu: f64,
        sigma: f64,
    },
    Choice {
        values: Vec<f64>,
        /// Cumulative weights, normalised, the last exactly 1.
        cumulative: Vec<f64>,
    },
}

/// The distribution of one input.
#[derive(Debug, Clone, PartialEq)]
pub struct Distribution {
    law: Law,
}

fn finite(name: &'static str, value: f64) -> Result<f64, DistributionError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(DistributionError::NotFinite { name, value })
    }
}

fn deviation(sd: f64) -> Result<f64, DistributionError> {
    finite("sd", sd)?;
    if sd < 0.0 {
        Err(DistributionError::NegativeDeviation { sd })
    } else {
        Ok(sd)
    }
}

impl Distribution {
    /// The normal distribution of mean `mean` and standard deviation `sd` (>= 0;
    /// 0 gives the mean every time).
    pub fn normal(mean: f64, sd: f64) -> Result<Self, DistributionError> {
        Ok(Self {
            law: Law::Normal {
                mean: finite("mean", mean)?,
                sd: deviation(sd)?,
            },
        })
    }

    /// The normal distribution of `mean` and `sd` (> 0) conditioned on
    /// `low <= X <= high` (either bound may be infinite, not both NaN); the
    /// bounds must hold the mean.
    pub fn truncated_normal(
        mean: f64,
        sd: f64,
        low: f64,
        high: f64,
    ) -> Result<Self, DistributionError> {
        finite("mean", mean)?;
        deviation(sd)?;
        if low.is_nan() || low == f64::INFINITY {
            return Err(DistributionError::NotFinite {
                name: "low",
                value: low,
            });
        }
        if high.is_nan() || high == f64::NEG_INFINITY {
            return Err(DistributionError::NotFinite {
                name: "high",
                value: high,
            });
        }
        if low >= high {
            return Err(DistributionError::EmptyRange { low, high });
        }
        if !(low <= mean && mean <= high) {
            return Err(DistributionError::BoundsExcludeMean { low, high, mean });
        }
        if sd == 0.0 {
            return Self::normal(mean, 0.0);
        }
        Ok(Self {
            law: Law::TruncatedNormal {
                mean,
                sd,
                low,
                high,
                below: standard_normal_cdf((low - mean) / sd),
                above: standard_normal_upper_tail((high - mean) / sd),
            },
        })
    }

    /// The uniform distribution on [low, high], low < high.
    pub fn uniform(low: f64, high: f64) -> Result<Self, DistributionError> {
        finite("low", low)?;
        finite("high", high)?;
        if low >= high {
            return Err(DistributionError::EmptyRange { low, high });
        }
        Ok(Self {
            law: Law::Uniform { low, high },
        })
    }

    /// The triangular distribution on [low, high] with its peak at `mode`.
    pub fn triangular(low: f64, mode: f64, high: f64) -> Result<Self, DistributionError> {
        finite("low", low)?;
        finite("mode", mode)?;
        finite("high", high)?;
        if low >= high {
            return Err(DistributionError::EmptyRange { low, high });
        }
        if !(low <= mode && mode <= high) {
            return Err(DistributionError::ModeOutside { low, mode, high });
        }
        Ok(Self {
            law: Law::Triangular { low, mode, high },
        })
    }

    /// The lognormal distribution whose values have mean `mean` (> 0) and
    /// standard deviation `sd` (>= 0): ln X is normal with
    /// σ² = ln(1 + sd²/mean²) and μ = ln(mean) − σ²/2.
    pub fn lognormal(mean: f64, sd: f64) -> Result<Self, DistributionError> {
        finite("mean", mean)?;
        deviation(sd)?;
        if mean <= 0.0 {
            return Err(DistributionError::NonPositiveMean { mean });
        }
        let ratio = sd / mean;
        let variance = (ratio * ratio).ln_1p();
        Ok(Self {
            law: Law::LogNormal {
                mu: mean.ln() - 0.5 * variance,
                sigma: variance.sqrt(),
            },
        })
    }

    /// One of `values`, value i with probability `weights[i]` / Σ weights
    /// (equal probabilities when `weights` is `None`).
    pub fn choice(values: Vec<f64>, weights: Option<Vec<f64>>) -> Result<Self, DistributionError> {
        if values.is_empty() {
            return Err(DistributionError::EmptyChoice);
        }
        for &v in &values {
            finite("values", v)?;
        }
        let weights = weights.unwrap_or_else(|| vec![1.0; values.len()]);
        if weights.len() != values.len() {
            return Err(DistributionError::WeightCount {
                weights: weights.len(),
                values: values.len(),
            });
        }
        if let Some((index, &weight)) = weights
            .iter()
            .enumerate()
            .find(|(_, w)| !w.is_finite() || **w < 0.0)
        {
            return Err(DistributionError::BadWeight { index, weight });
        }
        let total: f64 = weights.iter().sum();
        if total <= 0.0 || !total.is_finite() {
            return Err(DistributionError::BadWeight {
                index: 0,
                weight: weights[0],
            });
        }
        let mut running = 0.0;
        let mut cumulative: Vec<f64> = weights
            .iter()
            .map(|w| {
                running += w;
                running / total
            })
            .collect();
        if let Some(last) = cumulative.last_mut() {
            *last = 1.0;
        }
        Ok(Self {
            law: Law::Choice { values, cumulative },
        })
    }

    /// Whether the distribution is continuous (all but a choice), so that a
    /// correlation through a Gaussian copula applies to it.
    pub fn is_continuous(&self) -> bool {
        !matches!(self.law, Law::Choice { .. })
    }

    /// The value whose CDF is `u`, for `u` in (0, 1): the inverse CDF, by
    /// which a uniform number becomes a draw. A choice gives the first value
    /// whose cumulative weight exceeds `u`.
    pub fn quantile(&self, u: f64) -> f64 {
        match &self.law {
            Law::Normal { mean, sd } => mean + sd * standard_normal_quantile(u),
            Law::TruncatedNormal {
                mean,
                sd,
                low,
                high,
                below,
                above,
            } => {
                // The mass kept is [below, 1 − above] of the untruncated CDF
                // (both tails at most 1/2: the bounds hold the mean); u maps
                // into it counted from the nearer end, so that the upper
                // tail keeps its precision as the lower one does.
                let kept = 1.0 - below - above;
                let lower = below + u * kept;
                let z = if lower <= 0.5 {
                    standard_normal_quantile(lower)
                } else {
                    standard_normal_quantile_from_tail(above + (1.0 - u) * kept, false)
                };
                (mean + sd * z).clamp(*low, *high)
            }
            Law::Uniform { low, high } => low + u * (high - low),
            Law::Triangular { low, mode, high } => {
                let width = high - low;
                let split = (mode - low) / width;
                if u < split {
                    low + (u * width * (mode - low)).sqrt()
                } else {
                    high - ((1.0 - u) * width * (high - mode)).sqrt()
                }
            }
            Law::LogNormal { mu, sigma } => (mu + sigma * standard_normal_quantile(u)).exp(),
            Law::Choice { values, cumulative } => {
                let index = cumulative
                    .partition_point(|&c| c <= u)
                    .min(values.len() - 1);
                values[index]
            }
        }
    }

    /// The value for a standard normal number `z` (its quantile at Φ(z)):
    /// how a correlated pair's Gaussian copula maps its normals. Exact for
    /// the normal and lognormal (no round trip through Φ).
    pub fn from_standard_normal(&self, z: f64) -> f64 {
        match &self.law {
            Law::Normal { mean, sd } => mean + sd * z,
            Law::LogNormal { mu, sigma } => (mu + sigma * z).exp(),
            _ if z > 0.0 => self.quantile(1.0 - standard_normal_upper_tail(z)),
            _ => self.quantile(standard_normal_cdf(z)),
        }
    }

    /// The distribution's mean, in closed form.
    pub fn mean(&self) -> f64 {
        match &self.law {
            Law::Normal { mean, .. } => *mean,
            Law::TruncatedNormal { mean, sd, .. } => {
                let (alpha, beta, kept) = self.truncation();
                mean + sd * (density(alpha) - density(beta)) / kept
            }
            Law::Uniform { low, high } => 0.5 * (low + high),
            Law::Triangular { low, mode, high } => (low + mode + high) / 3.0,
            Law::LogNormal { mu, sigma } => (mu + 0.5 * sigma * sigma).exp(),
            Law::Choice { values, cumulative } => {
                let mut previous = 0.0;
                values
                    .iter()
                    .zip(cumulative)
                    .map(|(v, c)| {
                        let p = c - previous;
                        previous = *c;
                        v * p
                    })
                    .sum()
            }
        }
    }

    /// The distribution's standard deviation, in closed form.
    pub fn sd(&self) -> f64 {
        let variance = match &self.law {
            Law::Normal { sd, .. } => sd * sd,
            Law::TruncatedNormal { sd, .. } => {
                let (alpha, beta, kept) = self.truncation();
                let term = |x: f64| if x.is_finite() { x * density(x) } else { 0.0 };
                let shift = (density(alpha) - density(beta)) / kept;
                sd * sd * (1.0 + (term(alpha) - term(beta)) / kept - shift * shift)
            }
            Law::Uniform { low, high } => (high - low).powi(2) / 12.0,
            Law::Triangular { low, mode, high } => {
                (low * low + mode * mode + high * high - low * mode - low * high - mode * high)
                    / 18.0
            }
            Law::LogNormal { mu, sigma } => {
                let s2 = sigma * sigma;
                s2.exp_m1() * (2.0 * mu + s2).exp()
            }
            Law::Choice { values, cumulative } => {
                let mean = self.mean();
                let mut previous = 0.0;
                values
                    .iter()
                    .zip(cumulative)
                    .map(|(v, c)| {
                        let p = c - previous;
                        previous = *c;
                        p * (v - mean).powi(2)
                    })
                    .sum()
            }
        };
        variance.max(0.0).sqrt()
    }

    /// A truncated normal's standardised bounds and the probability kept.
    fn truncation(&self) -> (f64, f64, f64) {
        match &self.law {
            Law::TruncatedNormal {
                mean,
                sd,
                low,
                high,
                below,
                above,
            } => ((low - mean) / sd, (high - mean) / sd, 1.0 - below - above),
            _ => (f64::NEG_INFINITY, f64::INFINITY, 1.0),
        }
    }
}

/// The standard normal density φ(x) (0 at ±∞).
fn density(x: f64) -> f64 {
    if x.is_finite() {
        (-0.5 * x * x).exp() / (2.0 * std::f64::consts::PI).sqrt()
    } else {
        0.0
    }
}
