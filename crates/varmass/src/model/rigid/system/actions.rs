//! The actions a [`RigidBodySystem`] carries out at events
//! ([`Model::act`](crate::model::Model::act), theory (V.7), (V.24)):
//! start or stop a stream, scale a force or a couple, drop a mass
//! element (a separation), and hold the attitude for a descent (V.29).

use super::RigidBodySystem;
use crate::model::error::non_negative;
use crate::model::{ModelAction, ModelError, StreamKind};

fn unknown(name: &str) -> ModelError {
    ModelError::UnknownReference {
        parameter: "actions".into(),
        name: name.to_string(),
    }
}

impl RigidBodySystem {
    fn stream_named(&self, name: &str) -> Result<usize, ModelError> {
        self.config
            .streams
            .iter()
            .position(|s| s.name == name)
            .ok_or_else(|| unknown(name))
    }

    fn element_named(&self, name: &str) -> Result<usize, ModelError> {
        self.config.element_index(name).ok_or_else(|| unknown(name))
    }

    /// The index in `factor` of the force or couple called `name`.
    fn factor_named(&self, name: &str) -> Result<usize, ModelError> {
        self.force_labels
            .iter()
            .chain(self.moment_labels.iter())
            .chain(self.load_labels.iter())
            .position(|l| l == name)
            .ok_or_else(|| unknown(name))
    }

    /// Whether element `e` has been dropped in this run.
    pub fn element_dropped(&self, e: usize) -> bool {
        self.dropped[e]
    }

    pub(super) fn check(&self, action: &ModelAction) -> Result<(), ModelError> {
        match action {
            ModelAction::StartStream(name) | ModelAction::StopStream(name) => {
                self.stream_named(name).map(|_| ())
            }
            ModelAction::SetForceFactor { name, factor } => {
                self.factor_named(name)?;
                non_negative("actions.factor", *factor)
            }
            ModelAction::DropElement { name } => self.element_named(name).map(|_| ()),
            ModelAction::DropMass { .. } => Err(ModelError::Inconsistent {
                parameter: "actions".into(),
                reason: "a rigid body separates a named mass element (drop an element), \
                         not an amount of mass"
                    .into(),
            }),
            ModelAction::HoldAttitude => match self.layout.translation {
                Some(_) => Ok(()),
                None => Err(ModelError::Inconsistent {
                    parameter: "actions".into(),
                    reason: "only a body in free flight can hold its attitude".into(),
                }),
            },
            ModelAction::SwitchStream { name, .. } => Err(ModelError::Inconsistent {
                parameter: "actions".into(),
                reason: format!(
                    "a rigid body's stream `{name}` cannot switch its law yet; stop it and start another"
                ),
            }),
        }
    }

    /// Carries out `action` at t on the model and the state slice `y`.
    ///
    /// A stream started here starts its law's clock at t; one whose element
    /// is empty (expelled) or full (absorbed), or was dropped, stays
    /// stopped. A dropped element (theory (V.24)) leaves with the velocity
    /// of its own place in the body: its mass becomes 0, its streams stop
    /// for the rest of the run, and the velocity of B and ω are unchanged.
    pub(super) fn carry_out(
        &mut self,
        action: &ModelAction,
        t: f64,
        y: &mut [f64],
    ) -> Result<(), ModelError> {
        self.check(action)?;
        match action {
            ModelAction::StartStream(name) => {
                let k = self.stream_named(name)?;
                let e = self.stream_element[k];
                let m = y[self.layout.masses + e];
                let exhausted = match self.config.streams[k].kind {
                    StreamKind::Expel => m <= 0.0,
                    StreamKind::Absorb => m >= self.config.elements[e].capacity_kg,
                };
                if !exhausted && !self.dropped[e] && !self.active[k] {
                    self.active[k] = true;
                    self.started_at_s[k] = t;
                }
            }
            ModelAction::StopStream(name) => {
                let k = self.stream_named(name)?;
                self.active[k] = false;
            }
            ModelAction::SetForceFactor { name, factor } => {
                let i = self.factor_named(name)?;
                self.factor[i] = *factor;
            }
            ModelAction::DropElement { name } => {
                let e = self.element_named(name)?;
                self.dropped[e] = true;
                y[self.layout.masses + e] = 0.0;
                for k in 0..self.active.len() {
                    if self.stream_element[k] == e {
                        self.active[k] = false;
                    }
                }
            }
            ModelAction::HoldAttitude => {
                self.attitude_held = true;
                y[self.layout.omega..self.layout.omega + 3].fill(0.0);
            }
            // Refused by `check`.
            ModelAction::DropMass { .. } | ModelAction::SwitchStream { .. } => {}
        }
        Ok(())
    }
}
