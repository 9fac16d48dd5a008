//! A launch rail for a rigid body in free flight (theory (V.28)): the rail
//! phase is the free body's own state and equations, constrained — the
//! body does not turn, and its acceleration is the free one's part along
//! the rail, or none while it is held at rest — until the event
//! `rail_exit` frees it. The state's layout is the free flight's
//! throughout, so the rail phase and the flight make one trajectory.

use super::body::Support;
use crate::math::Vec3;
use crate::model::error::{finite, positive, ModelError};

/// A launch rail for a body in free flight (theory (V.28)): until the body
/// has travelled `travel_m` along `direction` from where it starts, the
/// body neither turns nor leaves the line. Its acceleration is the part of
/// the free one along the rail, and it is held (no acceleration) while it
/// is at rest and that part points down the rail: a rocket whose thrust
/// does not yet exceed its weight's component along the rail waits on the
/// rail instead of sinking through it. A body that starts at rest is held
/// until the event `lift_off` (the part along the rail rising through zero,
/// located, so that no step straddles the switch). Then the event
/// `rail_exit` frees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rail {
    /// Direction up the rail, inertial (normalised when built).
    pub direction: Vec3,
    /// How far the body's origin B travels along the rail before the body
    /// is free (the rail's length less the upper button's distance from
    /// its end, as the user measures it), m.
    pub travel_m: f64,
}

impl Rail {
    /// Checks the rail against the body: free flight only, a direction
    /// and a travel that make sense, no initial rotation, and an initial
    /// velocity along the rail (or zero).
    pub(crate) fn validate(&self, support: &Support, omega_rad_s: &Vec3) -> Result<(), ModelError> {
        let Support::Free { velocity_m_s, .. } = support else {
            return Err(ModelError::Inconsistent {
                parameter: "rail".into(),
                reason: "a launch rail holds a body in free flight only".into(),
            });
        };
        for (i, c) in self.direction.iter().enumerate() {
            finite(format!("rail.direction[{i}]"), *c)?;
        }
        positive("rail.direction (length)", self.direction.norm())?;
        finite("rail.travel_m", self.travel_m)?;
        positive("rail.travel_m", self.travel_m)?;
        if omega_rad_s.norm() != 0.0 {
            return Err(ModelError::Inconsistent {
                parameter: "angular_velocity_rad_s".into(),
                reason: "a body on a launch rail does not turn: its initial angular velocity must be zero".into(),
            });
        }
        let d = self.direction / self.direction.norm();
        let across = velocity_m_s - d * d.dot(velocity_m_s);
        if across.norm() > 1e-12 * velocity_m_s.norm() {
            return Err(ModelError::Inconsistent {
                parameter: "support.velocity_m_s".into(),
                reason: "a body on a launch rail starts moving along the rail (or at rest)".into(),
            });
        }
        Ok(())
    }

    /// The rail's constraint on the free body's acceleration (V.28):
    /// the part along the rail, or zero while the body is at rest (or
    /// sliding back) and that part points down the rail. `direction` is
    /// normalised; inertial frame.
    #[inline]
    pub(crate) fn acceleration_m_s2(&self, free_m_s2: &Vec3, velocity_m_s: &Vec3) -> Vec3 {
        let along = self.direction.dot(free_m_s2);
        if along < 0.0 && self.direction.dot(velocity_m_s) <= 0.0 {
            Vec3::zeros()
        } else {
            self.direction * along
        }
    }

    /// How far the body still has to travel along the rail from `start_m`
    /// to `position_m` (inertial, m): the event function of `rail_exit`,
    /// falling through zero.
    #[inline]
    pub(crate) fn remaining_m(&self, start_m: &Vec3, position_m: &Vec3) -> f64 {
        self.travel_m - self.direction.dot(&(position_m - start_m))
    }
}
