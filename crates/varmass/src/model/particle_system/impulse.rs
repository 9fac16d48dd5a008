//! Burns too short for the integrator: a stream whose law ends within
//! round-off of the time it started moves its mass at once, in closed form
//! (theory (V.83)).
//!
//! The threshold. A stream's end is due when it lies within 4 ε max(|t|, 1)
//! of the current time t (the phase driver's `pending`, the same test the
//! driver uses for every time event: a later time cannot be stepped to, as
//! t + h rounds to t or the step is below round-off). A law that ends within
//! that of its own start (a constant rate for 1e-20 s, an exponential law
//! q = α m with α = 1e20, whose predicted end is ln(m0 / m1) / α) would so
//! end before any mass has moved: the burn would be lost, its propellant
//! left in the body or dropped with a stage. Such a burn is applied in
//! closed form when its end fires: the mass it moves is what its law moves
//! (`RateLaw::total_mass_kg`, a constant rate times its duration, capped by
//! the reservoir) or, for an exponential law, the rest of the reservoir;
//! the velocity follows from the momentum balance across the burn with the
//! impulse of the finite forces over the vanishing interval neglected, and
//! the position does not change. Frames: v, v0, v1 and an absolute stream
//! velocity u are in the particle's inertial frame (z up); a relative
//! velocity w is the stream's velocity relative to the particle, so the
//! expelled mass leaves at v + w (w along −z: exhaust down, thrust up, as
//! in (8.29)).
//!
//! No closed form exists for a velocity given as a function, for a velocity
//! along v that would pass through zero during the burn, or for two such
//! burns at one instant (their order would matter); the system then notes
//! why, and [`Model::check`](crate::model::Model::check) fails the run at
//! that event rather than give an answer.

use super::ParticleSystem;
use crate::integrate::DynState;
use crate::math::Vec3;
use crate::model::stream::{RateLaw, StreamKind, StreamVelocity};

/// Whether `end_s` lies within round-off of `start_s`: the driver's test
/// for a time already reached (module docs).
pub(super) fn within_round_off(start_s: f64, end_s: f64) -> bool {
    crate::model::simulation::reached(end_s, start_s)
}

impl ParticleSystem {
    /// The mass stream `k` still has to move at its end, kg, when its whole
    /// burn lies within round-off of its start (module docs); `None` when
    /// the burn is not impulsive or moves nothing more.
    fn impulsive_mass_kg(&self, k: usize, y: &DynState) -> Option<f64> {
        if !self.active[k] {
            return None;
        }
        let end = self.end_time_s(k)?;
        if !within_round_off(self.started_at_s[k], end) {
            return None;
        }
        let stream = &self.config.streams[k];
        let reservoir = stream.reservoir_kg.unwrap_or(f64::INFINITY);
        let total = match &stream.rate {
            RateLaw::Exponential { .. } => reservoir,
            law => law.total_mass_kg()?.min(reservoir),
        };
        let remaining = total - y[self.transferred + k];
        (remaining > 0.0 && remaining.is_finite()).then_some(remaining)
    }

    /// Applies stream `k`'s burn in closed form at t if it is impulsive
    /// (module docs, (V.83)): its transferred mass, the body's mass and
    /// velocity, and the tracked impulse. Called when its end fires, before
    /// the end's own bookkeeping.
    pub(super) fn impulsive_burn(&mut self, k: usize, t: f64, y: &mut DynState) {
        let Some(moved) = self.impulsive_mass_kg(k, y) else {
            return;
        };
        let stream = &self.config.streams[k];
        if let Some(other) = (0..self.config.streams.len())
            .find(|&j| j != k && self.impulsive_mass_kg(j, y).is_some())
        {
            self.impulse_failure.get_or_insert(format!(
                "the streams `{}` and `{}` both burn within round-off of t = {t} s; \
                 their order would change the velocity, so no closed form applies",
                stream.name, self.config.streams[other].name
            ));
            return;
        }
        let kin = self.kinematics(t, y);
        let m0 = kin.mass_kg;
        let m1 = match stream.kind {
            StreamKind::Expel => m0 - moved,
            StreamKind::Absorb => m0 + moved,
        };
        if m1.is_nan() || m1 <= 0.0 {
            // The mass invariant reports it.
            y[self.mass] = m1;
            y[self.transferred + k] += moved;
            return;
        }
        let v0 = kin.velocity_m_s;
        // ln(m1 / m0) < 0 when expelling, > 0 when absorbing.
        let log_ratio = (m1 / m0).ln();
        let v1 = match &stream.velocity {
            // dv = w dm / m for either kind: v1 = v0 + w ln(m1 / m0).
            StreamVelocity::Relative(w) => Some(v0 + w * log_ratio),
            // w = s v/|v| keeps v's direction while |v| > 0:
            // |v1| = |v0| + s ln(m1 / m0), if that does not pass zero.
            StreamVelocity::AlongVelocity {
                speed_m_s,
                fallback_direction,
            } => {
                let speed = v0.norm();
                let direction = if speed > 0.0 {
                    v0 / speed
                } else {
                    *fallback_direction
                };
                let speed1 = speed + speed_m_s * log_ratio;
                (speed1 >= 0.0).then(|| direction * speed1)
            }
            // d(m v) = u dm: m1 v1 = m0 v0 + (m1 − m0) u (8.14).
            StreamVelocity::Absolute(u) => Some((v0 * m0 + u * (m1 - m0)) / m1),
            StreamVelocity::AbsoluteFunction(_) | StreamVelocity::RelativeFunction(_) => None,
        };
        let Some(v1) = v1 else {
            self.impulse_failure.get_or_insert(format!(
                "the stream `{}` burns within round-off of t = {t} s with a velocity that has \
                 no closed form across the burn (a function, or along v through zero)",
                stream.name
            ));
            return;
        };
        self.set_velocity(y, v1);
        if let Some(i) = self.impulse {
            // The impulse of the fluxes over the burn is the change of m v.
            let change: Vec3 = v1 * m1 - v0 * m0;
            for (axis, slot) in (0..self.d).zip(i..) {
                y[slot] += if self.d == 1 { change.z } else { change[axis] };
            }
        }
        y[self.mass] = m1;
        y[self.transferred + k] += moved;
    }

    /// Writes velocity `v` into the state (1-D: its z).
    fn set_velocity(&self, y: &mut DynState, v: Vec3) {
        if self.d == 1 {
            y[1] = v.z;
        } else {
            for i in 0..3 {
                y[3 + i] = v[i];
            }
        }
    }
}
