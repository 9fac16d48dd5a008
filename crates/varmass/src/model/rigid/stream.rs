//! Mass streams of a rigid body: each draws from (or feeds) one element, at a
//! rate, through a point of the body, with a velocity (theory §5, (8.56)).
//!
//! Sign conventions as for the particle ([`crate::model::MassStream`]): the
//! rate q >= 0 is a magnitude, s = −1 for an expelled stream (its element
//! loses q), +1 for an absorbed one (its element gains q). The velocity of the
//! stream's mass relative to the body point p it passes, w = u − (v_B + ω × p)
//! in body axes, is the w_1n / w_2n of (8.56).

use std::fmt;
use std::sync::Arc;

use super::kinematics::BodyKinematics;
use crate::math::Vec3;
use crate::model::{RateLaw, StreamKind};

/// A rate law given as a closure of the body's kinematics; kg/s.
pub type BodyRateFunction = Arc<dyn Fn(&BodyKinematics<'_>) -> f64 + Send + Sync>;
/// A vector given as a closure of the body's kinematics.
pub type BodyVectorFunction = Arc<dyn Fn(&BodyKinematics<'_>) -> Vec3 + Send + Sync>;

/// How fast a body's stream moves mass, q >= 0 in kg/s.
#[derive(Clone)]
#[non_exhaustive]
pub enum BodyRate {
    /// Any of the particle's laws ([`RateLaw`]), on the stream's clock
    /// τ = t − start time, seeing the centre of mass as a particle
    /// ([`BodyKinematics::centre_of_mass`]: `Exponential` takes alpha times
    /// the body's total mass, `Proportional` the speed of the centre of mass).
    Law(RateLaw),
    /// q = `coefficient_kg_per_rad` · max(ω · a, 0) for a unit body axis a:
    /// a rope of λ kg/m leaving a drum of radius r turning at ω about a
    /// leaves at λ r ω.
    Spin {
        /// kg per radian turned.
        coefficient_kg_per_rad: f64,
        /// The axis a, body axes (normalised when built).
        axis: Vec3,
    },
    /// Any law of the body's kinematics; negative values count as zero.
    Custom(BodyRateFunction),
}

impl fmt::Debug for BodyRate {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Law(law) => write!(f, "Law({law:?})"),
            Self::Spin {
                coefficient_kg_per_rad,
                axis,
            } => write!(f, "Spin({coefficient_kg_per_rad} kg/rad about {axis:?})"),
            Self::Custom(_) => write!(f, "Custom(..)"),
        }
    }
}

impl BodyRate {
    /// The rate q >= 0, kg/s, at stream time `tau_s`.
    #[inline]
    pub fn rate_kg_s(&self, tau_s: f64, k: &BodyKinematics<'_>) -> f64 {
        let q = match self {
            Self::Law(law) => law.rate_kg_s(tau_s, &k.centre_of_mass()),
            Self::Spin {
                coefficient_kg_per_rad,
                axis,
            } => coefficient_kg_per_rad * k.angular_velocity_rad_s.dot(axis),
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

    /// Stream time at which the law ends by itself, if it does.
    pub fn end_time_s(&self) -> Option<f64> {
        match self {
            Self::Law(law) => law.end_time_s(),
            _ => None,
        }
    }

    /// Mass the law moves over its life when fixed by the law alone.
    pub fn total_mass_kg(&self) -> Option<f64> {
        match self {
            Self::Law(law) => law.total_mass_kg(),
            _ => None,
        }
    }
}

/// The velocity of a body stream's mass as it passes its point.
#[derive(Clone)]
#[non_exhaustive]
pub enum JetVelocity {
    /// Relative to the body point, in body axes, m/s: a nozzle along body
    /// axis e with exhaust speed c is `Relative(−c e)`; mass leaving with the
    /// body point's own velocity (a rope leaving the rim) is `Relative(0)`.
    Relative(Vec3),
    /// Absolute, in the inertial frame, m/s (mass picked up at rest: 0).
    Absolute(Vec3),
    /// Relative, body axes, as a closure.
    RelativeFunction(BodyVectorFunction),
}

impl fmt::Debug for JetVelocity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Relative(w) => write!(f, "Relative({w:?})"),
            Self::Absolute(u) => write!(f, "Absolute({u:?})"),
            Self::RelativeFunction(_) => write!(f, "RelativeFunction(..)"),
        }
    }
}

impl JetVelocity {
    /// w = u − (v_B + ω × p) in body axes, m/s, for the point `point_m`.
    #[inline]
    pub fn relative_m_s(&self, point_m: &Vec3, k: &BodyKinematics<'_>) -> Vec3 {
        match self {
            Self::Relative(w) => *w,
            Self::Absolute(u) => k.rotation.transpose() * (u - k.point_velocity_m_s(point_m)),
            Self::RelativeFunction(f) => f(k),
        }
    }
}

/// One mass stream of a rigid body.
#[derive(Debug, Clone)]
pub struct BodyStream {
    /// Name (events `<name> end`).
    pub name: String,
    /// Expelled or absorbed.
    pub kind: StreamKind,
    /// The element it draws from (expelled) or feeds (absorbed).
    pub element: String,
    /// How fast.
    pub rate: BodyRate,
    /// With what velocity.
    pub velocity: JetVelocity,
    /// The point of the body where the mass leaves or enters, body axes, m
    /// (the r_n of (8.56); the exit r_e of the jet-damping model).
    pub point_m: Vec3,
}

impl BodyStream {
    /// An expelled stream drawing from `element`, leaving at `point_m`.
    pub fn expel(
        name: &str,
        element: &str,
        rate: BodyRate,
        velocity: JetVelocity,
        point_m: Vec3,
    ) -> Self {
        Self::new(StreamKind::Expel, name, element, rate, velocity, point_m)
    }

    /// An absorbed stream feeding `element`, entering at `point_m`.
    pub fn absorb(
        name: &str,
        element: &str,
        rate: BodyRate,
        velocity: JetVelocity,
        point_m: Vec3,
    ) -> Self {
        Self::new(StreamKind::Absorb, name, element, rate, velocity, point_m)
    }

    fn new(
        kind: StreamKind,
        name: &str,
        element: &str,
        rate: BodyRate,
        velocity: JetVelocity,
        point_m: Vec3,
    ) -> Self {
        Self {
            name: name.to_string(),
            kind,
            element: element.to_string(),
            rate,
            velocity,
            point_m,
        }
    }

    /// s = −1 (expelled) or +1 (absorbed).
    #[inline]
    pub fn sign(&self) -> f64 {
        match self.kind {
            StreamKind::Expel => -1.0,
            StreamKind::Absorb => 1.0,
        }
    }
}
