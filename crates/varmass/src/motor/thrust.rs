//! A motor's thrust against time ([`ThrustCurve`]): linear between the
//! points, zero outside them, with its exact trapezoid impulse, average and
//! peak thrust, burn time and NAR/TRA impulse class ([`ImpulseClass`]);
//! theory §9.1, (V.30) and (V.31).

use std::fmt;

use crate::model::ModelError;

/// Thrust against time on the motor's clock (ignition at 0), linearly
/// interpolated between the points and zero outside them (RocketPy's
/// `interpolation="linear"`, `extrapolation="zero"`), (V.30).
///
/// The cumulative impulse at every point is computed once, so the impulse up
/// to any time, and the propellant mass a motor derives from it, cost one
/// binary search and no allocation.
#[derive(Debug, Clone, PartialEq)]
pub struct ThrustCurve {
    times_s: Vec<f64>,
    thrust_n: Vec<f64>,
    /// ∫ T dt from the first point to each point, N s.
    cumulative_impulse_n_s: Vec<f64>,
}

impl ThrustCurve {
    /// A curve through the points (t_k, T_k): at least two, times finite,
    /// non-negative and strictly increasing, thrusts finite and non-negative,
    /// and a positive total impulse. The points are used as given (a file
    /// reader that adds RocketPy's (0, 0) point does so before).
    pub fn new(times_s: Vec<f64>, thrust_n: Vec<f64>) -> Result<Self, ModelError> {
        if times_s.len() != thrust_n.len() {
            return Err(ModelError::Inconsistent {
                parameter: "thrust_n".into(),
                reason: format!(
                    "{} thrust values for {} times",
                    thrust_n.len(),
                    times_s.len()
                ),
            });
        }
        if times_s.len() < 2 {
            return Err(ModelError::Inconsistent {
                parameter: "times_s".into(),
                reason: format!(
                    "a thrust curve needs two points or more, got {}",
                    times_s.len()
                ),
            });
        }
        for (k, &t) in times_s.iter().enumerate() {
            if !(t.is_finite() && t >= 0.0) {
                return Err(ModelError::OutOfRange {
                    parameter: format!("times_s[{k}]"),
                    value: t,
                    expected: "finite and >= 0",
                });
            }
            if k > 0 && t <= times_s[k - 1] {
                return Err(ModelError::OutOfRange {
                    parameter: format!("times_s[{k}]"),
                    value: t,
                    expected: "above the time before it (times strictly increasing)",
                });
            }
        }
        for (k, &f) in thrust_n.iter().enumerate() {
            if !(f.is_finite() && f >= 0.0) {
                return Err(ModelError::OutOfRange {
                    parameter: format!("thrust_n[{k}]"),
                    value: f,
                    expected: "finite and >= 0",
                });
            }
        }
        let mut cumulative_impulse_n_s = Vec::with_capacity(times_s.len());
        let mut sum = 0.0;
        cumulative_impulse_n_s.push(0.0);
        for k in 1..times_s.len() {
            sum += 0.5 * (times_s[k] - times_s[k - 1]) * (thrust_n[k] + thrust_n[k - 1]);
            cumulative_impulse_n_s.push(sum);
        }
        if sum <= 0.0 {
            return Err(ModelError::OutOfRange {
                parameter: "thrust_n".into(),
                value: sum,
                expected: "a curve of positive total impulse",
            });
        }
        Ok(Self {
            times_s,
            thrust_n,
            cumulative_impulse_n_s,
        })
    }

    /// The points' times, s.
    pub fn times_s(&self) -> &[f64] {
        &self.times_s
    }

    /// The same curve with every thrust multiplied by `factor` > 0 (a
    /// dispersion of the total impulse at a fixed burn time, as RocketPy's
    /// `total_impulse` dispersion scales its curve): the impulse (V.30)
    /// scales by it.
    pub fn scaled(&self, factor: f64) -> Result<Self, ModelError> {
        if !(factor.is_finite() && factor > 0.0) {
            return Err(ModelError::OutOfRange {
                parameter: "thrust_factor".into(),
                value: factor,
                expected: "finite and > 0",
            });
        }
        Self::new(
            self.times_s.clone(),
            self.thrust_n.iter().map(|t| t * factor).collect(),
        )
    }

    /// The points' thrusts, N.
    pub fn thrusts_n(&self) -> &[f64] {
        &self.thrust_n
    }

    /// Index i of the segment [t_i, t_i+1] holding `t_s`, for t inside the
    /// curve's span.
    #[inline]
    pub(crate) fn segment(&self, t_s: f64) -> usize {
        let n = self.times_s.len();
        self.times_s.partition_point(|&x| x <= t_s).clamp(1, n - 1) - 1
    }

    /// T(t), N: linear between the points, zero before the first and after
    /// the last (V.30).
    #[inline]
    pub fn thrust_n(&self, t_s: f64) -> f64 {
        let (ts, fs) = (&self.times_s, &self.thrust_n);
        if !(t_s >= ts[0] && t_s <= ts[ts.len() - 1]) {
            return 0.0;
        }
        let i = self.segment(t_s);
        let s = (t_s - ts[i]) / (ts[i + 1] - ts[i]);
        fs[i] + s * (fs[i + 1] - fs[i])
    }

    /// J(t) = ∫ T dt from the first point to `t_s`, N s: exact for the linear
    /// curve (a trapezoid on the last, partial segment), 0 before the curve,
    /// the total impulse after it (V.30).
    #[inline]
    pub fn impulse_until_n_s(&self, t_s: f64) -> f64 {
        let ts = &self.times_s;
        if t_s <= ts[0] {
            return 0.0;
        }
        if t_s >= ts[ts.len() - 1] {
            return self.total_impulse_n_s();
        }
        let i = self.segment(t_s);
        self.cumulative_impulse_n_s[i]
            + 0.5 * (t_s - ts[i]) * (self.thrust_n[i] + self.thrust_n(t_s))
    }

    /// I = ∫ T dt over the curve, N s: the trapezoid sum, exact for the
    /// linear curve (RocketPy's `total_impulse`).
    pub fn total_impulse_n_s(&self) -> f64 {
        self.cumulative_impulse_n_s[self.cumulative_impulse_n_s.len() - 1]
    }

    /// The first point's time, s (RocketPy's burn start).
    pub fn burn_start_s(&self) -> f64 {
        self.times_s[0]
    }

    /// The last point's time, s (RocketPy's burn-out time).
    pub fn burn_end_s(&self) -> f64 {
        self.times_s[self.times_s.len() - 1]
    }

    /// The burn time t_last − t_first, s (RocketPy's `burn_duration`).
    pub fn burn_time_s(&self) -> f64 {
        self.burn_end_s() - self.burn_start_s()
    }

    /// The average thrust I / burn time, N (RocketPy's `average_thrust`).
    pub fn average_thrust_n(&self) -> f64 {
        self.total_impulse_n_s() / self.burn_time_s()
    }

    /// The largest thrust, N, and the first time it is reached, s (a linear
    /// curve peaks at a point).
    pub fn peak_thrust(&self) -> (f64, f64) {
        let mut best = (self.thrust_n[0], self.times_s[0]);
        for (&f, &t) in self.thrust_n.iter().zip(&self.times_s) {
            if f > best.0 {
                best = (f, t);
            }
        }
        best
    }

    /// The largest thrust, N.
    pub fn peak_thrust_n(&self) -> f64 {
        self.peak_thrust().0
    }

    /// The impulse class of the total impulse (V.31); `None` above class Z.
    pub fn impulse_class(&self) -> Option<ImpulseClass> {
        ImpulseClass::of(self.total_impulse_n_s())
    }

    /// The curve cut to [start_s, end_s] as RocketPy's `burn_time` does: the
    /// points strictly inside kept, and the ends added with their
    /// interpolated thrusts, so thrust may jump to zero at `end_s` (Bella
    /// Lui's K828FJ cut at 2.43 s ends at 31.7 N). The span must lie within
    /// the curve's.
    pub fn clipped(&self, start_s: f64, end_s: f64) -> Result<Self, ModelError> {
        if !(start_s.is_finite() && start_s >= self.burn_start_s()) {
            return Err(ModelError::OutOfRange {
                parameter: "burn_start_s".into(),
                value: start_s,
                expected: "finite and not before the curve's first point",
            });
        }
        if !(end_s.is_finite() && end_s > start_s && end_s <= self.burn_end_s()) {
            return Err(ModelError::OutOfRange {
                parameter: "burn_end_s".into(),
                value: end_s,
                expected: "after the start and not after the curve's last point",
            });
        }
        let mut times = vec![start_s];
        let mut thrusts = vec![self.thrust_n(start_s)];
        for (&t, &f) in self.times_s.iter().zip(&self.thrust_n) {
            if t > start_s && t < end_s {
                times.push(t);
                thrusts.push(f);
            }
        }
        times.push(end_s);
        thrusts.push(self.thrust_n(end_s));
        Self::new(times, thrusts)
    }
}

/// A motor's total-impulse class after NAR/TRA (V.31): class A spans
/// (1.25, 2.5] N s and each next letter doubles, so letter k (A = 0) spans
/// (2.5·2^(k−1), 2.5·2^k] N s (M: (5120, 10240] N s); below A come 1/2A
/// (0.625, 1.25], 1/4A (0.3125, 0.625], 1/8A, ... The upper bound of each
/// class belongs to it (NAR's tables: A 1.26–2.50, B 2.51–5.00).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImpulseClass {
    /// A letter, `A` to `Z`.
    Letter(char),
    /// 1/denominator A: `Fraction { denominator: 2 }` is 1/2A.
    Fraction {
        /// 2, 4, 8, ...
        denominator: u64,
    },
}

/// The upper bound of class A, N s.
pub const CLASS_A_UPPER_N_S: f64 = 2.5;

impl ImpulseClass {
    /// The class of a total impulse `impulse_n_s` (> 0); `None` for a
    /// non-positive or non-finite impulse, one below 1/2^60 A, or one above
    /// class Z (2.5·2^25 N s = 83.9 MN s).
    pub fn of(impulse_n_s: f64) -> Option<Self> {
        if !(impulse_n_s.is_finite() && impulse_n_s > 0.0) {
            return None;
        }
        // Doubling and halving are exact in binary floating point, so the
        // bounds 2.5·2^k are exact.
        let mut k: i32 = 0;
        let mut upper = CLASS_A_UPPER_N_S;
        while impulse_n_s > upper {
            k += 1;
            upper *= 2.0;
            if k > 25 {
                return None;
            }
        }
        while impulse_n_s <= upper / 2.0 {
            k -= 1;
            upper /= 2.0;
            if k < -60 {
                return None;
            }
        }
        Some(if k >= 0 {
            Self::Letter((b'A' + k as u8) as char)
        } else {
            Self::Fraction {
                denominator: 1u64 << (-k),
            }
        })
    }

    /// The class's range of total impulse (lower bound excluded, upper
    /// included), N s.
    pub fn range_n_s(self) -> (f64, f64) {
        let upper = match self {
            Self::Letter(c) => CLASS_A_UPPER_N_S * 2f64.powi(i32::from(c as u8 - b'A')),
            Self::Fraction { denominator } => CLASS_A_UPPER_N_S / denominator as f64,
        };
        (upper / 2.0, upper)
    }
}

impl fmt::Display for ImpulseClass {
    /// `M`, or `1/2A`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Letter(c) => write!(f, "{c}"),
            Self::Fraction { denominator } => write!(f, "1/{denominator}A"),
        }
    }
}
