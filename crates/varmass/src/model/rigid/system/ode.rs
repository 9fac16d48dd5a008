//! The rigid body as an [`OdeSystem`]: its right-hand side (the held
//! particle's shortcut or the balance of `evaluate.rs`), its stiffness and
//! constant components under a canopy, the break points of its streams'
//! laws, and its events: their values on a state slice and what they do to
//! the model and the state (shared with composite systems).

use super::{l_mass, AxisLoad, RigidBodySystem, Role, EMPTY_SLACK};
use crate::integrate::{Crossing, DynState, EventSpec, OdeSystem, State};
use crate::math::Vec3;
use crate::model::rigid::body::BodyCondition;
use crate::model::rigid::stream::BodyRate;
use crate::model::{EventAction, StreamKind};

impl RigidBodySystem {
    /// Event value on a state slice (shared with composite systems).
    pub(crate) fn event_value_slice(&self, index: usize, t: f64, y: &[f64]) -> f64 {
        match self.events[index].role {
            Role::ElementEmpty(e) => {
                if self.any_active(e, StreamKind::Expel) {
                    // Empty once below round-off of its capacity: an element
                    // that runs dry just as its stream's law ends (a thrust
                    // curve falling to zero, m ~ (t_end − t)²) touches zero
                    // there, and the sign of the round-off left in m would
                    // otherwise pick which event ends the burn.
                    y[l_mass(&self.layout, e)] + EMPTY_SLACK * self.config.elements[e].capacity_kg
                } else {
                    1.0
                }
            }
            Role::ElementFull(e) => {
                if self.any_active(e, StreamKind::Absorb) {
                    y[l_mass(&self.layout, e)] - self.config.elements[e].capacity_kg
                } else {
                    -1.0
                }
            }
            Role::StreamEnd(_) => 1.0,
            Role::RailExit => match (&self.config.rail, self.layout.translation) {
                (Some(rail), Some(i)) if self.on_rail => rail.remaining_m(
                    &self.start_position_m(),
                    &Vec3::new(y[i], y[i + 1], y[i + 2]),
                ),
                _ => -1.0,
            },
            // The free acceleration's part along the rail while held; then
            // a constant above zero.
            Role::LiftOff => match (&self.config.rail, self.layout.translation) {
                (Some(rail), Some(_)) if self.held_on_rail => rail
                    .direction
                    .dot(&self.unconstrained_acceleration_m_s2(t, y)),
                _ => 1.0,
            },
            Role::Watch(w) => match &self.config.watches[w].condition {
                BodyCondition::Time { .. } => 1.0,
                BodyCondition::State { function, .. } => function(t, y),
                BodyCondition::Function { function, .. } => {
                    let frame = self.frame(y);
                    let masses = self.masses(y);
                    let (mass, first_moment) = self.assembly.mass_and_first_moment(masses);
                    function(&self.kinematics_of(t, &frame, mass, first_moment, masses))
                }
            },
        }
    }

    /// Applies event `index` to the model and a state slice.
    pub(crate) fn apply_slice(&mut self, index: usize, y: &mut [f64]) {
        match self.events[index].role {
            Role::ElementEmpty(e) => {
                self.stop_streams(e, StreamKind::Expel);
                let m = &mut y[l_mass(&self.layout, e)];
                *m = m.max(0.0);
            }
            Role::ElementFull(e) => {
                self.stop_streams(e, StreamKind::Absorb);
                let m = &mut y[l_mass(&self.layout, e)];
                *m = m.min(self.config.elements[e].capacity_kg);
            }
            Role::StreamEnd(k) => {
                self.active[k] = false;
                // Within round-off of empty (see EMPTY_SLACK) counts as empty.
                let e = self.stream_element[k];
                let m = &mut y[l_mass(&self.layout, e)];
                if *m < 0.0 {
                    *m = 0.0;
                }
            }
            Role::RailExit => {
                self.on_rail = false;
                self.held_on_rail = false;
            }
            Role::LiftOff => self.held_on_rail = false,
            Role::Watch(_) => {}
        }
    }
}

impl OdeSystem for RigidBodySystem {
    type State = DynState;

    fn rhs(&mut self, t: f64, y: &DynState, dydt: &mut DynState) {
        if self.holds_as_particle(y.as_slice()) {
            self.held_particle(t, y.as_slice(), dydt.as_mut_slice());
            return;
        }
        self.balance(
            t,
            y.as_slice(),
            dydt.as_mut_slice(),
            AxisLoad::default(),
            false,
        );
    }

    /// A held body with nothing flowing (the descents under a canopy,
    /// `holds_as_particle`, (V.29)) may turn
    /// stiff: a canopy's drag relaxes the velocity to the terminal one at
    /// the rate 2g/v_t, a fraction of a second, while the path changes
    /// over minutes (theory (V.76)).
    fn stiff(&self, _t: f64, y: &DynState) -> bool {
        self.holds_as_particle(y.as_slice())
    }

    /// Held with nothing flowing, only the position and velocity move: the
    /// attitude, ω and the element masses are constant (V.29).
    fn constant_component(&self, y: &DynState, index: usize) -> bool {
        match self.layout.translation {
            Some(first) if self.holds_as_particle(y.as_slice()) => {
                !(first..first + 6).contains(&index)
            }
            _ => false,
        }
    }

    /// The nearest break point of the running streams' rate laws
    /// ([`RateLaw::next_break_s`](crate::model::RateLaw::next_break_s)).
    fn next_break(&self, t: f64, direction: f64) -> Option<f64> {
        let mut next: Option<f64> = None;
        for (k, stream) in self.config.streams.iter().enumerate() {
            if !self.active[k] {
                continue;
            }
            if let BodyRate::Law(law) = &stream.rate {
                if let Some(b) = law.next_break_s(self.started_at_s[k], t, direction) {
                    next = match next {
                        Some(n) if direction * (b - n) >= 0.0 => Some(n),
                        _ => Some(b),
                    };
                }
            }
        }
        next
    }

    fn event_count(&self) -> usize {
        self.events.len()
    }

    fn event_spec(&self, index: usize) -> EventSpec {
        let entry = &self.events[index];
        let terminal = entry.action != EventAction::Record;
        match entry.role {
            Role::ElementEmpty(_) => EventSpec::state(Crossing::Falling, terminal),
            Role::ElementFull(_) => EventSpec::state(Crossing::Rising, terminal),
            Role::StreamEnd(k) => {
                let end = self.config.streams[k]
                    .rate
                    .end_time_s()
                    .unwrap_or(f64::INFINITY);
                let at = if self.active[k] {
                    self.started_at_s[k] + end
                } else {
                    f64::INFINITY
                };
                EventSpec::time(at, terminal)
            }
            Role::Watch(w) => match &self.config.watches[w].condition {
                BodyCondition::Time { time_s } => EventSpec::time(*time_s, terminal),
                BodyCondition::Function { crossing, .. }
                | BodyCondition::State { crossing, .. } => EventSpec::state(*crossing, terminal),
            },
            Role::RailExit => EventSpec::state(Crossing::Falling, terminal),
            Role::LiftOff => EventSpec::state(Crossing::Rising, terminal),
        }
    }

    fn event_value(&mut self, index: usize, t: f64, y: &DynState) -> f64 {
        self.event_value_slice(index, t, y.as_slice())
    }
}
