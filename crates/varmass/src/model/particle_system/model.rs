//! The particle system as a [`Model`] for the phase driver: its event
//! names and actions, the changes its events make (a stream running dry
//! stops, a staging drops its mass), the events already due at an instant,
//! the start, and the names of its state components; the quantities and
//! actions of `quantities.rs` and `actions.rs`.

use super::{ParticleSystem, Role};
use crate::integrate::{DynState, State};
use crate::model::error::ModelError;
use crate::model::particle::{Condition, Dimension, Trigger};
use crate::model::simulation::{EventAction, Model, ModelEvent};
use crate::model::StreamKind;

impl Model for ParticleSystem {
    fn event(&self, index: usize) -> ModelEvent<'_> {
        let e = &self.events[index];
        ModelEvent {
            name: &e.name,
            action: e.action,
        }
    }

    fn fired(&mut self, index: usize, t: f64, y: &mut DynState) {
        self.fired[index] = true;
        if self.events[index].action == EventAction::Record {
            return;
        }
        match self.events[index].role {
            Role::StreamEmpty(k) => {
                // A burn within round-off of its start: its mass moves now,
                // in closed form (V.83).
                self.impulsive_burn(k, t, y);
                self.active[k] = false;
                let mut leftover = 0.0;
                if let Some(r) = self.config.streams[k].reservoir_kg {
                    let moved = y[self.transferred + k];
                    if self.predicted_end_s[k].is_some() {
                        // The closed-form time of the end: the reservoir is
                        // empty there, and what the integrated transferred
                        // mass leaves in it (or takes beyond it) is the
                        // integration's error. Move it, keeping m +
                        // transferred, which the Runge–Kutta step conserves
                        // to round-off, so that m is the mass without the
                        // reservoir.
                        y[self.mass] += moved - r;
                        y[self.transferred + k] = r;
                    } else {
                        // The located event may sit a hair past the exact zero.
                        y[self.transferred + k] = moved.min(r);
                        leftover = r - y[self.transferred + k];
                    }
                }
                if !self.triggered[k].is_empty() && self.config.streams[k].kind == StreamKind::Expel
                {
                    // The stream's unused reservoir leaves with the
                    // separated part (a stage's unburnt propellant).
                    y[self.mass] -= leftover;
                }
                for i in 0..self.triggered[k].len() {
                    let j = self.triggered[k][i];
                    self.separate(j, t, y);
                }
            }
            Role::SeparationAtTime(j) => self.separate(j, t, y),
            Role::Watch(_) | Role::RoundWatch(_) => {}
        }
        self.refresh(t, y);
    }

    /// Predicts the end of an exponential burn from (t, y) (see
    /// `ParticleSystem::refresh`).
    fn prepare(&mut self, t: f64, y: &DynState) {
        self.refresh(t, y);
    }

    /// The mass, dry-mass and reservoir invariants
    /// (`particle_system/invariants.rs`).
    fn check(&self, _t: f64, y: &DynState) -> Result<(), crate::model::InvariantViolation> {
        self.check_invariants(y)
    }

    fn pending(&self, t: f64, y: &DynState) -> Option<usize> {
        let s = y.as_slice();
        let at = |time: f64| crate::model::simulation::reached(time, t);
        self.events.iter().enumerate().find_map(|(i, e)| {
            let holds = match e.role {
                Role::StreamEmpty(k) => {
                    let stream = &self.config.streams[k];
                    self.active[k]
                        && (self.end_time_s(k).is_some_and(at)
                            || stream
                                .reservoir_kg
                                .is_some_and(|r| r - s[self.transferred + k] <= 1e-12 * r.max(1.0)))
                }
                Role::SeparationAtTime(j) => match self.config.separations[j].trigger {
                    Trigger::Time(time) => !self.fired[i] && at(time),
                    Trigger::StreamEmpty(_) => false,
                },
                Role::Watch(w) => match self.config.watches[w].condition {
                    Condition::Time { time_s } => {
                        !self.fired[i] && at(time_s) && time_s >= self.config.start_time_s
                    }
                    _ => false,
                },
                Role::RoundWatch(_) => false,
            };
            holds.then_some(i)
        })
    }

    fn start(&mut self) -> (f64, DynState) {
        if let Some(built) = self.built_streams.take() {
            self.config.streams = built;
        }
        self.law_outlasts_reservoir.fill(false);
        self.action_dropped_kg = 0.0;
        self.impulse_failure = None;
        self.fired.fill(false);
        for (label, factor) in self.force_labels.iter().zip(&mut self.force_factor) {
            *factor = if self.config.forces_off.contains(label) {
                0.0
            } else {
                1.0
            };
        }
        self.forces_scaled = self.force_factor.iter().any(|f| *f != 1.0);
        let t0 = self.config.start_time_s;
        for (k, s) in self.config.streams.iter().enumerate() {
            self.active[k] = s.starts_active;
            self.started_at_s[k] = if s.starts_active { t0 } else { f64::INFINITY };
        }
        let (t, y) = self.initial();
        self.refresh(t, &y);
        (t, y)
    }

    fn quantities(&self) -> Vec<crate::model::QuantitySpec> {
        self.quantity_specs()
    }

    fn evaluate_quantities(&mut self, t: f64, y: &DynState, out: &mut [f64]) {
        self.quantity_values(t, y, out);
    }

    fn check_action(&self, action: &crate::model::ModelAction) -> Result<(), ModelError> {
        self.check(action)
    }

    fn act(
        &mut self,
        action: &crate::model::ModelAction,
        t: f64,
        y: &mut DynState,
    ) -> Result<(), ModelError> {
        self.carry_out(action, t, y)
    }

    fn state_names(&self) -> Vec<String> {
        let mut names: Vec<String> = match self.config.dimension {
            Dimension::One => vec!["x".into(), "v".into(), "m".into()],
            Dimension::Three => ["x", "y", "z", "vx", "vy", "vz", "m"]
                .iter()
                .map(|s| s.to_string())
                .collect(),
        };
        for s in &self.config.streams {
            names.push(format!("transferred_{}", s.name));
        }
        if self.impulse.is_some() {
            match self.config.dimension {
                Dimension::One => names.push("impulse".into()),
                Dimension::Three => {
                    for axis in ["x", "y", "z"] {
                        names.push(format!("impulse_{axis}"));
                    }
                }
            }
        }
        names
    }
}
