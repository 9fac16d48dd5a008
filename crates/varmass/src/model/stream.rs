//! Mass streams: mass that leaves a body (expulsion) or enters it
//! (absorption), each with its own rate law and velocity (theory §1, (8.1)).
//!
//! Sign conventions. A stream's rate q >= 0 is always a magnitude, in kg/s:
//! an expelled stream has mdot1 = q, an absorbed one mdot2 = q, and the body's
//! mass changes by dm/dt = Σ q_absorbed − Σ q_expelled (8.1). A stream's
//! velocity is that of the mass as it leaves or arrives, either absolute (u,
//! in the inertial frame) or relative to the body (w = u − v, (8.17)). Its
//! reactive force is F1R = −q u1 for expulsion and F2R = +q u2 for absorption
//! (8.14); in the particle's equation of motion only the relative velocity
//! enters (8.18).

use std::fmt;
use std::sync::Arc;

use super::error::{non_negative, positive, ModelError};
use super::kinematics::Kinematics;
use crate::math::Vec3;

/// Whether a stream takes mass out of the body or brings it in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StreamKind {
    /// Mass leaves the body (rate mdot1 of (8.1)).
    Expel,
    /// Mass joins the body (rate mdot2 of (8.1)).
    Absorb,
}

/// A rate law given as a closure of the body's kinematics; returns kg/s.
pub type RateFunction = Arc<dyn Fn(&Kinematics) -> f64 + Send + Sync>;
/// A velocity given as a closure of the body's kinematics; returns m/s.
pub type VelocityFunction = Arc<dyn Fn(&Kinematics) -> Vec3 + Send + Sync>;

/// A quantity of the body's state that a proportional rate law follows.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum StateQuantity {
    /// The speed |v|, m/s.
    Speed,
    /// The vertical velocity v_z (the 1-D velocity), m/s; negative values
    /// count as zero.
    UpwardVelocity,
}

/// A piecewise-linear table y(t), with y constant beyond its ends.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    times_s: Vec<f64>,
    values: Vec<f64>,
}

impl Table {
    /// A table from strictly increasing times and their values; `None` when
    /// the lengths differ, fewer than two points are given, the times are not
    /// strictly increasing, or a value is not finite.
    pub fn new(times_s: Vec<f64>, values: Vec<f64>) -> Option<Self> {
        let ok = times_s.len() == values.len()
            && times_s.len() >= 2
            && times_s.windows(2).all(|w| w[1] > w[0])
            && times_s.iter().chain(values.iter()).all(|v| v.is_finite());
        ok.then_some(Self { times_s, values })
    }

    /// The abscissae, s.
    pub fn times_s(&self) -> &[f64] {
        &self.times_s
    }

    /// True when t lies within the table's times (ends included).
    #[inline]
    pub fn covers(&self, t: f64) -> bool {
        t >= self.times_s[0] && t <= self.times_s[self.times_s.len() - 1]
    }

    /// The last abscissa, s.
    pub fn last_time_s(&self) -> f64 {
        self.times_s[self.times_s.len() - 1]
    }

    /// The ordinates.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Index i of the segment [t_i, t_i+1] holding t (clamped to the ends).
    #[inline]
    fn segment(&self, t: f64) -> usize {
        let n = self.times_s.len();
        match self.times_s.partition_point(|&x| x <= t) {
            0 => 0,
            i if i >= n => n - 2,
            i => i - 1,
        }
    }

    /// Linear interpolation, constant beyond the ends.
    #[inline]
    pub fn value(&self, t: f64) -> f64 {
        let (ts, vs) = (&self.times_s, &self.values);
        if t <= ts[0] {
            return vs[0];
        }
        if t >= ts[ts.len() - 1] {
            return vs[vs.len() - 1];
        }
        let i = self.segment(t);
        let s = (t - ts[i]) / (ts[i + 1] - ts[i]);
        vs[i] + s * (vs[i + 1] - vs[i])
    }

    /// Slope of the segment holding t (the last segment at the last time:
    /// the left limit, as a step landing there needs); zero beyond the ends.
    #[inline]
    pub fn slope(&self, t: f64) -> f64 {
        let ts = &self.times_s;
        if t < ts[0] || t > ts[ts.len() - 1] {
            return 0.0;
        }
        let i = self.segment(t);
        (self.values[i + 1] - self.values[i]) / (ts[i + 1] - ts[i])
    }

    /// The first of `offset_s` + the table's times strictly after `t` in
    /// `direction` (+1: later, −1: earlier), if any.
    #[inline]
    pub(crate) fn next_time_s(&self, offset_s: f64, t: f64, direction: f64) -> Option<f64> {
        let ts = &self.times_s;
        if direction >= 0.0 {
            let i = ts.partition_point(|&x| offset_s + x <= t);
            ts.get(i).map(|&x| offset_s + x)
        } else {
            let i = ts.partition_point(|&x| offset_s + x < t);
            i.checked_sub(1).map(|i| offset_s + ts[i])
        }
    }

    /// ∫ from the first time to the last of the interpolant (trapezoids).
    pub fn integral(&self) -> f64 {
        self.times_s
            .windows(2)
            .zip(self.values.windows(2))
            .map(|(t, v)| 0.5 * (t[1] - t[0]) * (v[0] + v[1]))
            .sum()
    }
}

/// How fast a stream moves mass, q >= 0 in kg/s. Time-based laws run on the
/// stream's own clock τ = t − (time the stream was started).
#[derive(Clone)]
#[non_exhaustive]
pub enum RateLaw {
    /// q = `rate_kg_s` for 0 <= τ <= `duration_s`, then the stream ends
    /// exactly at τ = `duration_s` (a time event). With `duration_s =
    /// f64::INFINITY` ([`RateLaw::constant`]) the law has no end of its own:
    /// the stream runs until its reservoir (or, on a rigid body, its
    /// element) is empty or full, or for ever when nothing bounds it (an
    /// absorbed stream without a reservoir).
    Constant {
        /// The rate, kg/s.
        rate_kg_s: f64,
        /// How long it lasts, s (`f64::INFINITY`: until stopped).
        duration_s: f64,
    },
    /// q = alpha · m, with m the body's current mass: alone, it is the
    /// exponential law m(t) = m00 e^(−alpha t) of (8.37).
    Exponential {
        /// alpha, 1/s.
        alpha_per_s: f64,
    },
    /// q(τ) interpolated linearly in a table of rates (kg/s against s), zero
    /// before the first time and after the last.
    RateTable(Table),
    /// The stream's transferred mass m_k(τ) given as a table (kg against s,
    /// starting at 0, non-decreasing): q is the slope of its segment.
    MassTable(Table),
    /// q = T(τ) / c for a thrust T (N, linear in a table, zero before the
    /// first time and after the last) and an effective exhaust speed c (m/s;
    /// c = Isp g0).
    Thrust {
        /// Thrust against time, N against s.
        thrust_n: Table,
        /// Effective exhaust speed, m/s.
        exhaust_speed_m_s: f64,
    },
    /// q = `coefficient` · max(quantity, 0): a chain lifted off a heap at
    /// speed v absorbs lambda · v (theory §6.2).
    Proportional {
        /// The factor (kg/m for a speed).
        coefficient: f64,
        /// What it multiplies.
        quantity: StateQuantity,
    },
    /// Any law of the body's kinematics; it sees the absolute time t
    /// (`Kinematics::t_s`), not the stream's clock. Negative values count as
    /// zero.
    Custom(RateFunction),
}

impl fmt::Debug for RateLaw {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Constant {
                rate_kg_s,
                duration_s,
            } if duration_s.is_infinite() => write!(f, "Constant({rate_kg_s} kg/s until stopped)"),
            Self::Constant {
                rate_kg_s,
                duration_s,
            } => write!(f, "Constant({rate_kg_s} kg/s for {duration_s} s)"),
            Self::Exponential { alpha_per_s } => write!(f, "Exponential({alpha_per_s} 1/s)"),
            Self::RateTable(t) => write!(f, "RateTable({} points)", t.times_s.len()),
            Self::MassTable(t) => write!(f, "MassTable({} points)", t.times_s.len()),
            Self::Thrust {
                thrust_n,
                exhaust_speed_m_s,
            } => write!(
                f,
                "Thrust({} points, c = {exhaust_speed_m_s} m/s)",
                thrust_n.times_s.len()
            ),
            Self::Proportional {
                coefficient,
                quantity,
            } => write!(f, "Proportional({coefficient} × {quantity:?})"),
            Self::Custom(_) => write!(f, "Custom(..)"),
        }
    }
}

impl RateLaw {
    /// A constant rate with no end of its own (`duration_s = f64::INFINITY`):
    /// the stream runs until its reservoir or element stops it.
    pub fn constant(rate_kg_s: f64) -> Self {
        Self::Constant {
            rate_kg_s,
            duration_s: f64::INFINITY,
        }
    }

    /// The law's next break point ([`crate::integrate::OdeSystem::next_break`])
    /// strictly after `t` in `direction`, for a stream started at
    /// `started_s`: a time of the table of a [`RateLaw::Thrust`] or a
    /// [`RateLaw::RateTable`] (q is linear between them, continuous at the
    /// inner ones, and its ends are the stream's own). `None` for the
    /// other laws (a [`RateLaw::MassTable`]'s q jumps at its times).
    #[inline]
    pub fn next_break_s(&self, started_s: f64, t: f64, direction: f64) -> Option<f64> {
        match self {
            Self::Thrust {
                thrust_n: table, ..
            }
            | Self::RateTable(table) => table.next_time_s(started_s, t, direction),
            _ => None,
        }
    }

    /// The rate q >= 0, kg/s, at stream time `tau_s` and body kinematics `k`.
    #[inline]
    pub fn rate_kg_s(&self, tau_s: f64, k: &Kinematics) -> f64 {
        let q = match self {
            Self::Constant {
                rate_kg_s,
                duration_s,
            } => {
                // Closed at the end: the step that lands on the end time uses
                // the left limit; the stream is stopped by its event there.
                if tau_s <= *duration_s {
                    *rate_kg_s
                } else {
                    0.0
                }
            }
            Self::Exponential { alpha_per_s } => alpha_per_s * k.mass_kg,
            Self::RateTable(table) => {
                if table.covers(tau_s) {
                    table.value(tau_s)
                } else {
                    0.0
                }
            }
            Self::MassTable(table) => table.slope(tau_s),
            Self::Thrust {
                thrust_n,
                exhaust_speed_m_s,
            } => {
                if thrust_n.covers(tau_s) {
                    thrust_n.value(tau_s) / exhaust_speed_m_s
                } else {
                    0.0
                }
            }
            Self::Proportional {
                coefficient,
                quantity,
            } => {
                let x = match quantity {
                    StateQuantity::Speed => k.speed_m_s(),
                    StateQuantity::UpwardVelocity => k.velocity_m_s.z,
                };
                coefficient * x
            }
            Self::Custom(f) => f(k),
        };
        // Negative rates count as zero (a stream never reverses); a NaN is
        // passed on, so that the solve fails at it instead of hiding it.
        if q.is_nan() {
            q
        } else {
            q.max(0.0)
        }
    }

    /// Checks the law's parameters; errors name them under `p` (such as
    /// `streams[0]`).
    pub(crate) fn validate(&self, p: &str) -> Result<(), ModelError> {
        match self {
            RateLaw::Constant {
                rate_kg_s,
                duration_s,
            } => {
                non_negative(format!("{p}.rate_kg_s"), *rate_kg_s)?;
                if *duration_s == f64::INFINITY {
                    return Ok(());
                }
                non_negative(format!("{p}.duration_s"), *duration_s)
            }
            RateLaw::Exponential { alpha_per_s } => {
                positive(format!("{p}.alpha_per_s"), *alpha_per_s)
            }
            RateLaw::RateTable(table) => {
                if let Some(&bad) = table.values().iter().find(|v| **v < 0.0) {
                    return Err(ModelError::OutOfRange {
                        parameter: format!("{p}.rates_kg_s"),
                        value: bad,
                        expected: "non-negative",
                    });
                }
                Ok(())
            }
            RateLaw::MassTable(table) => {
                let v = table.values();
                if v[0] != 0.0 || v.windows(2).any(|w| w[1] < w[0]) {
                    return Err(ModelError::Inconsistent {
                        parameter: format!("{p}.masses_kg"),
                        reason: "a transferred-mass table starts at 0 and never decreases".into(),
                    });
                }
                Ok(())
            }
            RateLaw::Thrust {
                thrust_n,
                exhaust_speed_m_s,
            } => {
                positive(format!("{p}.exhaust_speed_m_s"), *exhaust_speed_m_s)?;
                if let Some(&bad) = thrust_n.values().iter().find(|v| **v < 0.0) {
                    return Err(ModelError::OutOfRange {
                        parameter: format!("{p}.thrust_n"),
                        value: bad,
                        expected: "non-negative",
                    });
                }
                Ok(())
            }
            RateLaw::Proportional { coefficient, .. } => {
                non_negative(format!("{p}.coefficient"), *coefficient)
            }
            RateLaw::Custom(_) => Ok(()),
        }
    }

    /// Stream time at which the law stops by itself, when it does so at a
    /// known time (constant rate: its duration; tables: their last time).
    pub fn end_time_s(&self) -> Option<f64> {
        match self {
            Self::Constant { duration_s, .. } => duration_s.is_finite().then_some(*duration_s),
            Self::RateTable(table) | Self::MassTable(table) => Some(table.last_time_s()),
            Self::Thrust { thrust_n, .. } => Some(thrust_n.last_time_s()),
            _ => None,
        }
    }

    /// The mass the law moves over its whole life when that is fixed by the
    /// law alone (constant rate, tables); `None` for state-dependent laws.
    pub fn total_mass_kg(&self) -> Option<f64> {
        match self {
            Self::Constant {
                rate_kg_s,
                duration_s,
            } => {
                if duration_s.is_finite() {
                    Some(rate_kg_s * duration_s)
                } else {
                    (*rate_kg_s == 0.0).then_some(0.0)
                }
            }
            Self::RateTable(table) => Some(table.integral()),
            Self::MassTable(table) => Some(table.values[table.values.len() - 1] - table.values[0]),
            Self::Thrust {
                thrust_n,
                exhaust_speed_m_s,
            } => Some(thrust_n.integral() / exhaust_speed_m_s),
            _ => None,
        }
    }
}

/// The velocity of a stream's mass as it leaves or arrives.
#[derive(Clone)]
#[non_exhaustive]
pub enum StreamVelocity {
    /// A constant absolute velocity u, m/s (chain links at rest: u = 0).
    Absolute(Vec3),
    /// A constant velocity relative to the body, w = u − v, m/s (a rocket's
    /// exhaust: w = −c times the thrust direction).
    Relative(Vec3),
    /// Relative, along the body's velocity: w = `speed_m_s` · v/|v|
    /// (negative: against it, as a rocket thrusting along its path); when
    /// the body is at rest, along `fallback_direction` instead.
    AlongVelocity {
        /// Signed relative speed, m/s.
        speed_m_s: f64,
        /// Unit direction used when |v| = 0.
        fallback_direction: Vec3,
    },
    /// Absolute velocity given as a closure.
    AbsoluteFunction(VelocityFunction),
    /// Relative velocity given as a closure.
    RelativeFunction(VelocityFunction),
}

impl fmt::Debug for StreamVelocity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Absolute(u) => write!(f, "Absolute({u:?})"),
            Self::Relative(w) => write!(f, "Relative({w:?})"),
            Self::AlongVelocity { speed_m_s, .. } => write!(f, "AlongVelocity({speed_m_s} m/s)"),
            Self::AbsoluteFunction(_) => write!(f, "AbsoluteFunction(..)"),
            Self::RelativeFunction(_) => write!(f, "RelativeFunction(..)"),
        }
    }
}

impl StreamVelocity {
    /// The exhaust of a 1-D rocket thrusting up: its mass leaves downwards
    /// at `exhaust_speed_m_s` relative to the body, w = −c ẑ, so the thrust
    /// is q c upwards (8.19)–(8.21).
    pub fn exhaust_1d(exhaust_speed_m_s: f64) -> Self {
        Self::Relative(Vec3::new(0.0, 0.0, -exhaust_speed_m_s))
    }

    /// A relative velocity w (m/s, up positive) along a 1-D particle's
    /// vertical line (8.17).
    pub fn relative_1d(w_m_s: f64) -> Self {
        Self::Relative(Vec3::new(0.0, 0.0, w_m_s))
    }

    /// An absolute velocity u (m/s, up positive) along a 1-D particle's
    /// vertical line (mass picked up at rest: 0).
    pub fn absolute_1d(u_m_s: f64) -> Self {
        Self::Absolute(Vec3::new(0.0, 0.0, u_m_s))
    }

    /// The relative velocity w = u − v (8.17), m/s.
    #[inline]
    pub fn relative_m_s(&self, k: &Kinematics) -> Vec3 {
        match self {
            Self::Absolute(u) => u - k.velocity_m_s,
            Self::Relative(w) => *w,
            Self::AlongVelocity {
                speed_m_s,
                fallback_direction,
            } => {
                let speed = k.velocity_m_s.norm();
                if speed > 0.0 {
                    k.velocity_m_s * (speed_m_s / speed)
                } else {
                    fallback_direction * *speed_m_s
                }
            }
            Self::AbsoluteFunction(f) => f(k) - k.velocity_m_s,
            Self::RelativeFunction(f) => f(k),
        }
    }

    /// The absolute velocity u = v + w, m/s.
    #[inline]
    pub fn absolute_m_s(&self, k: &Kinematics) -> Vec3 {
        match self {
            Self::Absolute(u) => *u,
            Self::AbsoluteFunction(f) => f(k),
            _ => k.velocity_m_s + self.relative_m_s(k),
        }
    }

    /// True when the velocity is given in the inertial frame (it changes
    /// under a Galilean boost).
    pub fn is_absolute(&self) -> bool {
        matches!(self, Self::Absolute(_) | Self::AbsoluteFunction(_))
    }
}

/// One mass stream of a body.
#[derive(Debug, Clone)]
pub struct MassStream {
    /// Its name, used in event names (`<name> empty`).
    pub name: String,
    /// Expelled or absorbed.
    pub kind: StreamKind,
    /// How fast.
    pub rate: RateLaw,
    /// With what velocity.
    pub velocity: StreamVelocity,
    /// The mass it can move before it runs dry, kg (propellant for an
    /// expelled stream, the heap for an absorbed one); `None`: unlimited
    /// (only for absorbed streams, or laws that stop by themselves).
    pub reservoir_kg: Option<f64>,
    /// Whether the stream runs from the start (a later stage's engine does
    /// not: a separation starts it).
    pub starts_active: bool,
    /// Name of the event when the stream runs dry; `None`: the separation's
    /// name when its emptying triggers one, else `burnout` for a body's only
    /// expelled stream, else `<name> empty`.
    pub empty_event_name: Option<String>,
}

impl MassStream {
    /// An expelled stream, active from the start.
    pub fn expel(name: &str, rate: RateLaw, velocity: StreamVelocity, reservoir_kg: f64) -> Self {
        Self {
            name: name.to_string(),
            kind: StreamKind::Expel,
            rate,
            velocity,
            reservoir_kg: Some(reservoir_kg),
            starts_active: true,
            empty_event_name: None,
        }
    }

    /// An absorbed stream, active from the start, with an optional reservoir.
    pub fn absorb(
        name: &str,
        rate: RateLaw,
        velocity: StreamVelocity,
        reservoir_kg: Option<f64>,
    ) -> Self {
        Self {
            name: name.to_string(),
            kind: StreamKind::Absorb,
            rate,
            velocity,
            reservoir_kg,
            starts_active: true,
            empty_event_name: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A thrust table's break points: its times shifted by the stream's
    /// start, strictly beyond t in either direction, none past the ends.
    #[test]
    fn break_points_are_the_tables_times_strictly_beyond_t() {
        let law = RateLaw::Thrust {
            thrust_n: Table::new(vec![0.0, 0.5, 1.0, 3.0], vec![0.0, 10.0, 8.0, 0.0]).unwrap(),
            exhaust_speed_m_s: 2000.0,
        };
        let start = 2.0;
        assert_eq!(law.next_break_s(start, 0.0, 1.0), Some(2.0));
        assert_eq!(law.next_break_s(start, 2.0, 1.0), Some(2.5));
        assert_eq!(law.next_break_s(start, 2.7, 1.0), Some(3.0));
        assert_eq!(law.next_break_s(start, 5.0, 1.0), None);
        assert_eq!(law.next_break_s(start, 5.0, -1.0), Some(3.0));
        assert_eq!(law.next_break_s(start, 2.5, -1.0), Some(2.0));
        assert_eq!(law.next_break_s(start, 2.0, -1.0), None);
        assert_eq!(RateLaw::constant(1.0).next_break_s(0.0, 0.0, 1.0), None);
    }
}
