//! The actions a [`ParticleSystem`] carries out at events
//! ([`Model::act`](crate::model::Model::act), theory (V.7)): start, stop or switch a stream, scale a
//! force, drop a mass. Each is checked first ([`Model::check_action`](crate::model::Model::check_action)),
//! so that a scenario naming a stream or force that does not exist is
//! refused before it runs.

use super::ParticleSystem;
use crate::integrate::DynState;
use crate::model::error::{non_negative, ModelError};
use crate::model::stream::{RateLaw, StreamVelocity};
use crate::model::ModelAction;

impl ParticleSystem {
    fn stream_named(&self, name: &str) -> Result<usize, ModelError> {
        self.config
            .stream_index(name)
            .ok_or_else(|| ModelError::UnknownReference {
                parameter: "actions".into(),
                name: name.to_string(),
            })
    }

    fn force_named(&self, name: &str) -> Result<usize, ModelError> {
        self.force_labels
            .iter()
            .position(|l| l == name)
            .ok_or_else(|| ModelError::UnknownReference {
                parameter: "actions".into(),
                name: name.to_string(),
            })
    }

    pub(super) fn check(&self, action: &ModelAction) -> Result<(), ModelError> {
        match action {
            ModelAction::StartStream(name) | ModelAction::StopStream(name) => {
                self.stream_named(name).map(|_| ())
            }
            ModelAction::SetForceFactor { name, factor } => {
                self.force_named(name)?;
                non_negative("actions.factor", *factor)
            }
            ModelAction::SwitchStream {
                name,
                rate,
                velocity,
            } => {
                let k = self.stream_named(name)?;
                if let Some(rate) = rate {
                    rate.validate("actions.rate")?;
                }
                let stream = &self.config.streams[k];
                thrust_agrees(
                    rate.as_ref().unwrap_or(&stream.rate),
                    velocity.as_ref().unwrap_or(&stream.velocity),
                )
            }
            ModelAction::HoldAttitude => Err(ModelError::Inconsistent {
                parameter: "actions".into(),
                reason: "a particle has no attitude to hold".into(),
            }),
            ModelAction::DropElement { name } => Err(ModelError::Inconsistent {
                parameter: "actions".into(),
                reason: format!(
                    "a particle has no mass elements to drop (`{name}`); drop a mass instead"
                ),
            }),
            ModelAction::DropMass { mass_kg } => {
                if mass_kg.is_finite() && *mass_kg >= 0.0 && *mass_kg < self.config.mass_kg {
                    Ok(())
                } else {
                    Err(ModelError::OutOfRange {
                        parameter: "actions.drop_mass".into(),
                        value: *mass_kg,
                        expected: "finite, >= 0 and below the initial mass",
                    })
                }
            }
        }
    }

    /// Carries out `action` at t. A stream started here starts its law's
    /// clock at t (a stream whose reservoir is used up stays stopped); a
    /// dropped mass leaves with the body's velocity, so v is unchanged
    /// (theory (V.7)); it may not take the mass to zero or below; a
    /// switched stream is described under [`Self::switch_stream`].
    pub(super) fn carry_out(
        &mut self,
        action: &ModelAction,
        t: f64,
        y: &mut DynState,
    ) -> Result<(), ModelError> {
        self.check(action)?;
        match action {
            ModelAction::StartStream(name) => {
                let k = self.stream_named(name)?;
                let dry = self.config.streams[k]
                    .reservoir_kg
                    .is_some_and(|r| y[self.transferred + k] >= r);
                if !dry && !self.active[k] {
                    self.active[k] = true;
                    self.started_at_s[k] = t;
                }
            }
            ModelAction::StopStream(name) => {
                let k = self.stream_named(name)?;
                self.active[k] = false;
            }
            ModelAction::SetForceFactor { name, factor } => {
                let i = self.force_named(name)?;
                self.force_factor[i] = *factor;
                self.forces_scaled = self.force_factor.iter().any(|f| *f != 1.0);
            }
            ModelAction::SwitchStream {
                name,
                rate,
                velocity,
            } => {
                let k = self.stream_named(name)?;
                self.switch_stream(k, rate.as_ref(), velocity.as_ref(), t, y);
            }
            ModelAction::DropMass { mass_kg } => {
                let left = y[self.mass] - mass_kg;
                if left <= 0.0 {
                    return Err(ModelError::OutOfRange {
                        parameter: "actions.drop_mass".into(),
                        value: *mass_kg,
                        expected: "less than the mass at the event",
                    });
                }
                y[self.mass] = left;
                self.action_dropped_kg += mass_kg;
            }
            // Refused by `check`.
            ModelAction::DropElement { .. } | ModelAction::HoldAttitude => {}
        }
        self.refresh(t, y);
        Ok(())
    }

    /// Switches stream k to another rate law and/or velocity at t (theory
    /// (V.7): a change of the model, not of the state). The stream keeps
    /// what it has moved and its reservoir; the new law's clock starts at
    /// t, and the stream runs from t unless its reservoir is used up. A law
    /// with an end of its own that would move more than the reservoir
    /// still holds ends when the reservoir is empty (a state event), not at
    /// its own end. The laws as built come back at [`Model::start`](crate::model::Model::start).
    fn switch_stream(
        &mut self,
        k: usize,
        rate: Option<&RateLaw>,
        velocity: Option<&StreamVelocity>,
        t: f64,
        y: &DynState,
    ) {
        if self.built_streams.is_none() {
            self.built_streams = Some(self.config.streams.clone());
        }
        let stream = &mut self.config.streams[k];
        if let Some(rate) = rate {
            stream.rate = rate.clone();
        }
        if let Some(velocity) = velocity {
            stream.velocity = velocity.clone();
        }
        let remaining = stream.reservoir_kg.map(|r| r - y[self.transferred + k]);
        self.law_outlasts_reservoir[k] = match (stream.rate.total_mass_kg(), remaining) {
            (Some(total), Some(left)) => total > left,
            (None, Some(_)) => stream.rate.end_time_s().is_some(),
            _ => false,
        };
        let dry = remaining.is_some_and(|left| left <= 0.0);
        self.active[k] = !dry;
        self.started_at_s[k] = t;
    }
}

/// A `thrust` law sets both the rate and the thrust through its exhaust
/// speed c (q = T / c): the stream's relative velocity must have speed c,
/// or the thrust would not be the curve's.
fn thrust_agrees(rate: &RateLaw, velocity: &StreamVelocity) -> Result<(), ModelError> {
    let RateLaw::Thrust {
        exhaust_speed_m_s: c,
        ..
    } = rate
    else {
        return Ok(());
    };
    let speed = match velocity {
        StreamVelocity::Relative(w) => Some(w.norm()),
        StreamVelocity::AlongVelocity { speed_m_s, .. } => Some(speed_m_s.abs()),
        _ => None,
    };
    match speed {
        Some(s) if (s - c).abs() <= 1e-9 * c => Ok(()),
        _ => Err(ModelError::Inconsistent {
            parameter: "actions.velocity".into(),
            reason: format!(
                "a stream with a `thrust` law needs a constant relative velocity of its exhaust speed, {c} m/s"
            ),
        }),
    }
}
