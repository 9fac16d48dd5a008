//! Sample statistics of one output over the samples: mean, standard
//! deviation, standard error of the mean, extremes and percentiles.
//!
//! The mean and the variance are accumulated by Welford's method
//! ([`RunningMoments`]) in the order the values are given — the samples'
//! index order — so that a run gives the same bits whatever its thread
//! count. The standard deviation divides by n − 1, and the standard error
//! of the mean is sd / √n. Percentiles are exact, from the sorted values,
//! interpolated linearly between order statistics (Hyndman and Fan's type 7,
//! NumPy's and R's default): with the n values sorted as x₀ <= ... <= xₙ₋₁,
//! the p-th percentile is x_k + f (x_{k+1} − x_k) where h = (n − 1) p / 100,
//! k = ⌊h⌋ and f = h − k.

/// The percentiles every [`Statistics`] reports, in percent.
pub const PERCENTILES: [f64; 5] = [1.0, 5.0, 50.0, 95.0, 99.0];

/// Mean and variance accumulated one value at a time (Welford).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RunningMoments {
    count: u64,
    mean: f64,
    sum_of_squares: f64,
}

impl RunningMoments {
    /// Adds one value.
    pub fn push(&mut self, value: f64) {
        self.count += 1;
        let delta = value - self.mean;
        self.mean += delta / self.count as f64;
        self.sum_of_squares += delta * (value - self.mean);
    }

    /// Values added.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// Their mean (NaN when there are none).
    pub fn mean(&self) -> f64 {
        if self.count == 0 {
            f64::NAN
        } else {
            self.mean
        }
    }

    /// Their standard deviation, dividing by n − 1 (NaN below two values).
    pub fn sd(&self) -> f64 {
        if self.count < 2 {
            f64::NAN
        } else {
            (self.sum_of_squares / (self.count - 1) as f64).sqrt()
        }
    }

    /// The standard error of the mean, sd / √n.
    pub fn standard_error(&self) -> f64 {
        self.sd() / (self.count as f64).sqrt()
    }
}

/// Where the p-th percentile (p in [0, 100]) of `n` sorted values lies:
/// `(k, f)` with h = (n − 1) p / 100, k = ⌊h⌋ and f = h − k, the percentile
/// being x_k + f (x_{k+1} − x_k), or x_k when k = n − 1 (type 7).
pub fn percentile_ranks(n: usize, percent: f64) -> (usize, f64) {
    let h = n.saturating_sub(1) as f64 * (percent / 100.0).clamp(0.0, 1.0);
    let k = h.floor() as usize;
    (k, h - k as f64)
}

/// The p-th percentile (p in [0, 100]) of `sorted` (ascending, not empty):
/// linear between order statistics (type 7, see the module).
pub fn percentile(sorted: &[f64], percent: f64) -> f64 {
    let Some(&last) = sorted.last() else {
        return f64::NAN;
    };
    let (k, fraction) = percentile_ranks(sorted.len(), percent);
    match sorted.get(k + 1) {
        Some(&next) => sorted[k] + fraction * (next - sorted[k]),
        None => last,
    }
}

/// The statistics of one output.
#[derive(Debug, Clone, PartialEq)]
pub struct Statistics {
    /// Values counted.
    pub count: u64,
    /// Their mean.
    pub mean: f64,
    /// Their standard deviation (n − 1; NaN for one value).
    pub sd: f64,
    /// Standard error of the mean, sd / √n.
    pub standard_error: f64,
    /// Least value.
    pub min: f64,
    /// Greatest value.
    pub max: f64,
    /// The [`PERCENTILES`], in order.
    pub percentiles: [f64; 5],
}

impl Statistics {
    /// The statistics of `values`, given in sample-index order; NaN values
    /// are left out. `None` when no value is left.
    pub fn of(values: &[f64]) -> Option<Self> {
        let mut moments = RunningMoments::default();
        let mut sorted = Vec::with_capacity(values.len());
        for &v in values.iter().filter(|v| !v.is_nan()) {
            moments.push(v);
            sorted.push(v);
        }
        if sorted.is_empty() {
            return None;
        }
        sorted.sort_by(f64::total_cmp);
        Some(Self {
            count: moments.count(),
            mean: moments.mean(),
            sd: moments.sd(),
            standard_error: moments.standard_error(),
            min: sorted[0],
            max: sorted[sorted.len() - 1],
            percentiles: PERCENTILES.map(|p| percentile(&sorted, p)),
        })
    }
}
