//! The rigid body of variable mass as a [`Model`] for the phase driver: its
//! initial state, event names and actions, the changes its events make
//! (elements emptying or filling stop their streams), the events that already
//! hold at an instant (`pending`), the names of its state components, and
//! the quantities and actions of `quantities.rs` and `actions.rs`.

use super::{l_mass, BodyCondition, RigidBodySystem, Role, StillMass};
use crate::integrate::{DynState, State};
use crate::math::Vec3;
use crate::model::rigid::body::Support;
use crate::model::simulation::at_least;
use crate::model::{
    EventAction, InvariantViolation, Model, ModelAction, ModelError, ModelEvent, QuantitySpec,
    StreamKind,
};

impl RigidBodySystem {
    /// The initial time (s) and state as configured.
    pub fn initial(&self) -> (f64, DynState) {
        let mut y = DynState::zeros(self.layout.len).expect("length checked when built");
        self.initial_slice(y.as_mut_slice());
        (self.config.start_time_s, y)
    }
}

impl Model for RigidBodySystem {
    fn event(&self, index: usize) -> ModelEvent<'_> {
        let e = &self.events[index];
        ModelEvent {
            name: &e.name,
            action: e.action,
        }
    }

    fn fired(&mut self, index: usize, _t: f64, y: &mut DynState) {
        self.fired[index] = true;
        if self.events[index].action != EventAction::Record {
            self.apply_slice(index, y.as_mut_slice());
        }
    }

    /// Elements that are empty (or full) while a stream still drains (or
    /// fills) them, stream laws already ended, and time watches due now:
    /// what coincided with the event that ended the last phase, or holds
    /// at the start. An element that is empty at the start (within 1e-12
    /// kg) and that only expelled streams draw is empty there: its streams
    /// never start, so its emptying is due at the start rather than never
    /// (a drum whose rope is all unwound by round-off of its initial angle).
    fn pending(&self, t: f64, y: &DynState) -> Option<usize> {
        let y = y.as_slice();
        let at = |time: f64| crate::model::simulation::reached(time, t);
        self.events.iter().enumerate().find_map(|(i, e)| {
            let holds = match e.role {
                Role::ElementEmpty(el) => {
                    let empty = y[l_mass(&self.layout, el)] <= 1e-12;
                    let has = |kind| {
                        self.config
                            .streams
                            .iter()
                            .enumerate()
                            .any(|(k, s)| self.stream_element[k] == el && s.kind == kind)
                    };
                    let at_start = !self.fired[i]
                        && t == self.config.start_time_s
                        && has(StreamKind::Expel)
                        && !has(StreamKind::Absorb);
                    empty && (self.any_active(el, StreamKind::Expel) || at_start)
                }
                Role::ElementFull(el) => {
                    let capacity = self.config.elements[el].capacity_kg;
                    self.any_active(el, StreamKind::Absorb)
                        && y[l_mass(&self.layout, el)] >= capacity - 1e-12 * capacity.max(1.0)
                }
                Role::StreamEnd(k) => {
                    self.active[k]
                        && self.config.streams[k]
                            .rate
                            .end_time_s()
                            .is_some_and(|end| at(self.started_at_s[k] + end))
                }
                Role::RailExit => self.on_rail && self.event_value_slice(i, t, y) <= 0.0,
                // Held at rest with the free acceleration already up the
                // rail (or none): it lifts off at once.
                Role::LiftOff => self.held_on_rail && self.event_value_slice(i, t, y) >= 0.0,
                Role::Watch(w) => match &self.config.watches[w].condition {
                    BodyCondition::Time { time_s } => {
                        !self.fired[i] && at(*time_s) && *time_s >= self.config.start_time_s
                    }
                    BodyCondition::Function { .. } | BodyCondition::State { .. } => false,
                },
            };
            holds.then_some(i)
        })
    }

    /// Every element's mass in [0, capacity], to 1e-6 of its capacity (an
    /// element empties at −1e-13 of it, `EMPTY_SLACK`): so the body's mass
    /// is not negative, nor its inertia of elements (each a mass times a
    /// fixed shape), nor its kinetic energy.
    fn check(&self, _t: f64, y: &DynState) -> Result<(), InvariantViolation> {
        let y = y.as_slice();
        for (e, element) in self.config.elements.iter().enumerate() {
            let m = y[l_mass(&self.layout, e)];
            let capacity = element.capacity_kg;
            let tolerance = 1e-6 * capacity;
            if !(at_least(m, 0.0, tolerance) && at_least(capacity, m, tolerance)) {
                return Err(InvariantViolation::new(
                    "0 <= element mass <= capacity",
                    format!(
                        "the element `{}` holds {m} kg, capacity {capacity} kg",
                        element.name
                    ),
                ));
            }
        }
        Ok(())
    }

    /// All streams run from the start, except those drawing from an empty
    /// element or feeding a full one; no element is dropped, and every force
    /// and couple has its factor 1 (0 for those named in `forces_off`).
    fn start(&mut self) -> (f64, DynState) {
        self.known_inertia.clear();
        self.still = None;
        self.fired.clear();
        self.fired.resize(self.events.len(), false);
        self.on_rail = self.config.rail.is_some();
        // Held at rest on the rail until it lifts off, when it starts at
        // rest (V.28): its position and velocity then stand still.
        self.held_on_rail = matches!(
            (&self.config.rail, &self.config.support),
            (Some(_), Support::Free { velocity_m_s, .. }) if *velocity_m_s == Vec3::zeros()
        );
        self.attitude_held = false;
        self.started_at_s.fill(self.config.start_time_s);
        self.dropped.fill(false);
        for (factor, label) in self.factor.iter_mut().zip(
            self.force_labels
                .iter()
                .chain(self.moment_labels.iter())
                .chain(self.load_labels.iter()),
        ) {
            *factor = if self.config.forces_off.contains(label) {
                0.0
            } else {
                1.0
            };
        }
        for (k, s) in self.config.streams.iter().enumerate() {
            let el = &self.config.elements[self.stream_element[k]];
            self.active[k] = match s.kind {
                StreamKind::Expel => el.mass_kg > 0.0,
                StreamKind::Absorb => el.mass_kg < el.capacity_kg,
            };
        }
        self.initial()
    }

    /// Each element's inertia term at the phase's starting masses, which
    /// the right-hand side takes for the elements that keep them (no stream
    /// draws from them in the phase: an emptied propellant, a payload).
    /// And when no stream runs, the phase's mass properties and the factor
    /// of its inertia about the centre of mass (the coast of a rocket).
    fn prepare(&mut self, _t: f64, y: &DynState) {
        let masses = &y.as_slice()[self.layout.masses..self.layout.len];
        self.assembly.known_inertia(masses, &mut self.known_inertia);
        self.still = (!self.active.contains(&true)).then(|| {
            let properties = self.assembly.properties(masses);
            StillMass {
                masses_kg: masses.to_vec(),
                inertia_factor: properties.inertia_about_centre_of_mass_kg_m2().cholesky(),
                properties,
            }
        });
    }

    /// The body's quantities: the total mass, centre of mass, inertia,
    /// reactive moment (8.56), angular momentum, energies, momentum, and
    /// per stream, force and couple (listed in `rigid/system/quantities.rs`).
    fn quantities(&self) -> Vec<QuantitySpec> {
        self.quantity_specs()
    }

    fn evaluate_quantities(&mut self, t: f64, y: &DynState, out: &mut [f64]) {
        self.quantity_values(t, y.as_slice(), out);
    }

    /// Only the wanted ones, and only what they need (`quantities.rs`):
    /// with `derivative`, ω′ and the acceleration come from it.
    fn evaluate_wanted_quantities(
        &mut self,
        t: f64,
        y: &DynState,
        derivative: Option<&DynState>,
        wanted: &[bool],
        out: &mut [f64],
    ) {
        self.wanted_quantity_values(
            t,
            y.as_slice(),
            derivative.map(|d| d.as_slice()),
            Some(wanted),
            out,
        );
    }

    /// Streams (start, stop), forces and couples (a factor) and elements
    /// (drop) by name; a mass by amount is refused (drop an element).
    fn check_action(&self, action: &ModelAction) -> Result<(), ModelError> {
        self.check(action)
    }

    /// See `rigid/system/actions.rs`: a dropped element keeps v and ω (V.24).
    fn act(&mut self, action: &ModelAction, t: f64, y: &mut DynState) -> Result<(), ModelError> {
        self.carry_out(action, t, y.as_mut_slice())
    }

    fn state_names(&self) -> Vec<String> {
        let mut names: Vec<String> = Vec::new();
        let push = |names: &mut Vec<String>, list: &[&str]| {
            names.extend(list.iter().map(|s| s.to_string()))
        };
        if self.layout.translation.is_some() {
            push(&mut names, &["x", "y", "z", "vx", "vy", "vz"]);
        }
        if self.layout.roll.is_some() {
            push(
                &mut names,
                &[
                    "qw_n",
                    "qx_n",
                    "qy_n",
                    "qz_n",
                    "omega_n_x",
                    "omega_n_y",
                    "omega_n_z",
                    "roll",
                ],
            );
        } else if self.layout.attitude.is_some() {
            push(
                &mut names,
                &["qw", "qx", "qy", "qz", "omega_x", "omega_y", "omega_z"],
            );
        } else {
            push(&mut names, &["phi", "omega"]);
        }
        for el in &self.config.elements {
            names.push(format!("m_{}", el.name));
        }
        names
    }
}
