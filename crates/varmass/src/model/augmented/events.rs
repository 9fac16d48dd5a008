//! [`Augmented`] as a system to integrate and a model to run: its
//! right-hand side (the model's, then the integrands), its events (the
//! model's, the scenario's, and one that stops the run when an action
//! fails), and the actions at its events.

use super::{ActionRecord, Augmented, Entry, Extremum, Resolved, Trigger};
use crate::integrate::{Crossing, DynState, EventSpec, OdeSystem, State};
use crate::model::simulation::{EventAction, Model, ModelEvent, QuantitySpec};
use crate::model::ModelAction;

/// The relative probe of the central difference that gives dQ/dt for an
/// extremum event (theory (V.6)): Q is evaluated at (t ± h, y ± h f) with
/// h = PROBE · max(|t|, 1e-3 s), which balances the truncation error
/// (h² Q‴/6) against round-off (ε Q / h) for Q smooth on the scale of t.
const PROBE: f64 = 1e-6;

/// A rate |dQ/dt| below FLAT · |Q| / max(|t|, 1 s) counts as no change: a
/// maximum is where dQ/dt falls through −that, a minimum where it rises
/// through +that, so that the integration's round-off on a flat Q (a
/// terminal descent) makes no extrema. It moves a located extremum by
/// about FLAT · |Q| / (|Q''| max(|t|, 1 s)).
const FLAT: f64 = 1e-9;

impl<M: Model> Augmented<M> {
    fn terminal(&self, j: usize) -> bool {
        let entry = &self.events[j];
        entry.stops
            || !entry.actions.is_empty()
            || entry.limit.is_some()
            || !self.followers[self.first() + j].is_empty()
    }

    /// Event `index`'s specification now.
    fn spec_now(&self, index: usize) -> EventSpec {
        if index < self.first() {
            let spec = self.model.event_spec(index);
            return EventSpec {
                terminal: spec.terminal || !self.followers[index].is_empty(),
                ..spec
            };
        }
        match self.scenario(index) {
            Some(j) => self.spec_of(j),
            None => EventSpec::time(f64::INFINITY, true),
        }
    }

    /// Brings the kept specifications up to date.
    pub(super) fn refresh_specs(&mut self) {
        let count = self.first() + self.events.len();
        self.specs
            .resize(count, EventSpec::time(f64::INFINITY, false));
        for index in 0..count {
            self.specs[index] = self.spec_now(index);
        }
    }

    /// Whether scenario event j has fired as often as it may.
    fn spent(&self, j: usize) -> bool {
        self.events[j].limit.is_some_and(|n| self.counts[j] >= n)
    }

    /// The rates of the extremum events at (t, y), for the model as it is
    /// now (None for the other events and the spent ones).
    fn extremum_rates(&mut self, t: f64, y: &DynState) -> Vec<Option<f64>> {
        (0..self.events.len())
            .map(|j| {
                let live =
                    matches!(self.events[j].trigger, Trigger::Extremum { .. }) && !self.spent(j);
                live.then(|| self.rate_of(j, t, y))
            })
            .collect()
    }

    /// Marks the extremum events whose rate changed sign across a change
    /// of the model at t (a kink of Q at a transition: the maximum of the
    /// speed at burnout), so that they fire there.
    fn mark_boundary_extrema(&mut self, before: &[Option<f64>], t: f64, y: &DynState) {
        let after = self.extremum_rates(t, y);
        for (j, (left, right)) in before.iter().zip(&after).enumerate() {
            let (Some(left), Some(right)) = (left, right) else {
                continue;
            };
            let Trigger::Extremum { extremum, .. } = self.events[j].trigger else {
                continue;
            };
            let found = match extremum {
                Extremum::Maximum => *left > 0.0 && *right <= 0.0,
                Extremum::Minimum => *left < 0.0 && *right >= 0.0,
                Extremum::Either => left.signum() != right.signum(),
            };
            if found {
                self.due[j] = true;
            }
        }
    }

    fn spec_of(&self, j: usize) -> EventSpec {
        let terminal = self.terminal(j);
        match &self.events[j].trigger {
            Trigger::Zero { crossing, .. } => EventSpec::state(*crossing, terminal),
            Trigger::Time { time_s } => EventSpec::time(*time_s, terminal),
            Trigger::After { .. } => EventSpec::time(self.armed_s[j], terminal),
            Trigger::Extremum { extremum, .. } => EventSpec::state(
                match extremum {
                    Extremum::Maximum => Crossing::Falling,
                    Extremum::Minimum => Crossing::Rising,
                    Extremum::Either => Crossing::Either,
                },
                terminal,
            ),
        }
    }

    /// dQ/dt at (t, y) by a central difference along the solution's
    /// tangent (theory (V.6)).
    fn rate_of(&mut self, j: usize, t: f64, y: &DynState) -> f64 {
        if !matches!(self.events[j].trigger, Trigger::Extremum { .. }) {
            return 0.0;
        }
        let mut f = *y;
        self.rhs(t, y, &mut f);
        self.rate_given(j, t, y, &f)
    }

    /// [`rate_of`](Self::rate_of) with the derivative f = f(t, y) given.
    fn rate_given(&mut self, j: usize, t: f64, y: &DynState, f: &DynState) -> f64 {
        let Trigger::Extremum { function, .. } = &self.events[j].trigger else {
            return 0.0;
        };
        let function = function.clone();
        let reads = function.reads_quantities();
        let h = PROBE * t.abs().max(1e-3);
        let mut probe = *y;
        for (p, (a, b)) in probe
            .as_mut_slice()
            .iter_mut()
            .zip(y.as_slice().iter().zip(f.as_slice()))
        {
            *p = a + h * b;
        }
        self.fill(t + h, &probe, reads);
        let ahead = function.value(&self.values);
        for (p, (a, b)) in probe
            .as_mut_slice()
            .iter_mut()
            .zip(y.as_slice().iter().zip(f.as_slice()))
        {
            *p = a - h * b;
        }
        self.fill(t - h, &probe, reads);
        let behind = function.value(&self.values);
        let rate = (ahead - behind) / (2.0 * h);
        let flat = FLAT * 0.5 * (ahead + behind).abs() / t.abs().max(1.0);
        match self.events[j].trigger {
            Trigger::Extremum {
                extremum: Extremum::Maximum,
                ..
            } => rate + flat,
            Trigger::Extremum {
                extremum: Extremum::Minimum,
                ..
            } => rate - flat,
            _ => rate,
        }
    }

    /// Arms the scenario events that follow system event `index`.
    fn arm_followers(&mut self, index: usize, t: f64) {
        for k in 0..self.followers[index].len() {
            let j = self.followers[index][k];
            if let Trigger::After { delay_s, .. } = self.events[j].trigger {
                if !self.spent(j) {
                    self.armed_s[j] = t + delay_s;
                }
            }
        }
    }

    /// Runs scenario event j's actions at (t, y).
    fn run_actions(&mut self, j: usize, t: f64, y: &mut DynState) {
        let Entry { name, actions, .. } = self.events[j].clone();
        // Every `Set` sees the state at the event.
        self.fill(t, y, true);
        let at_event = self.values.clone();
        for action in &actions {
            match action {
                Resolved::Set { index, value } => {
                    let v = value.value(&at_event);
                    let variable = self.state_names()[*index].clone();
                    if !v.is_finite() {
                        self.fail(t, format!("`{name}` would set {variable} to {v}"));
                        return;
                    }
                    y[*index] = v;
                    self.record(&name, t, format!("set {variable} = {v}"));
                }
                Resolved::Model(action) => {
                    let mut sub = self.model_state(y);
                    match self.model.act(action, t, &mut sub) {
                        Ok(()) => {
                            y.as_mut_slice()[..self.n].copy_from_slice(sub.as_slice());
                            self.record(&name, t, describe(action));
                        }
                        Err(e) => {
                            self.fail(t, format!("`{name}` could not {}: {e}", describe(action)));
                            return;
                        }
                    }
                }
                Resolved::Stop => self.record(&name, t, "stop the run".to_string()),
            }
        }
    }

    /// Tells the model that its event `index` fired, on its part of `y`.
    fn fire_model(&mut self, index: usize, t: f64, y: &mut DynState) {
        if self.integrals.is_empty() {
            self.model.fired(index, t, y);
        } else {
            let mut sub = self.model_state(y);
            self.model.fired(index, t, &mut sub);
            y.as_mut_slice()[..self.n].copy_from_slice(sub.as_slice());
        }
    }

    /// Notes that scenario event `index` fired: counted, no longer due,
    /// a delayed one disarmed.
    fn note_scenario(&mut self, index: usize) {
        if let Some(j) = self.scenario(index) {
            self.fired[j] = true;
            self.due[j] = false;
            self.counts[j] = self.counts[j].saturating_add(1);
            if matches!(self.events[j].trigger, Trigger::After { .. }) {
                self.armed_s[j] = f64::INFINITY;
            }
        }
    }

    /// The change of system event `index` at t: the model's own change or
    /// the scenario event's actions; then the events that follow it are
    /// armed.
    fn apply_change(&mut self, index: usize, t: f64, y: &mut DynState) {
        if index < self.first() {
            self.fire_model(index, t, y);
            self.arm_followers(index, t);
            return;
        }
        if let Some(j) = self.scenario(index) {
            self.run_actions(j, t, y);
            self.arm_followers(index, t);
        }
    }

    fn record(&mut self, event: &str, t: f64, action: String) {
        self.log.push(ActionRecord {
            event: event.into(),
            t,
            action: action.into(),
        });
    }

    fn fail(&mut self, t: f64, why: String) {
        if self.failure.is_none() {
            self.failure = Some((t, why));
        }
    }
}

fn describe(action: &ModelAction) -> String {
    action.describe()
}

impl<M: Model> OdeSystem for Augmented<M> {
    type State = DynState;

    /// The model's right-hand side, then I' = f for each integral (V.5).
    #[inline(always)]
    fn rhs(&mut self, t: f64, y: &DynState, dydt: &mut DynState) {
        if self.integrals.is_empty() {
            self.model.rhs(t, y, dydt);
            return;
        }
        let sub = self.model_state(y);
        let mut dsub = sub;
        self.model.rhs(t, &sub, &mut dsub);
        let n = self.n;
        dydt.as_mut_slice()[..n].copy_from_slice(dsub.as_slice());
        let reads = self.integrands_read_quantities;
        self.fill(t, y, reads);
        for i in 0..self.integrals.len() {
            dydt[n + i] = self.integrals[i].integrand.value(&self.values);
        }
    }

    /// The model's break points (the integrals are smooth where it is).
    #[inline]
    fn next_break(&self, t: f64, direction: f64) -> Option<f64> {
        self.model.next_break(t, direction)
    }

    /// The model's hint: the integrals change nothing of the dynamics' time
    /// scales.
    #[inline]
    fn stiff(&self, t: f64, y: &DynState) -> bool {
        if self.integrals.is_empty() {
            return self.model.stiff(t, y);
        }
        self.model.stiff(t, &self.model_state(y))
    }

    /// The model's constant components; no integral is constant.
    fn constant_component(&self, y: &DynState, index: usize) -> bool {
        if self.integrals.is_empty() {
            return self.model.constant_component(y, index);
        }
        index < self.n && self.model.constant_component(&self.model_state(y), index)
    }

    /// The model's events and the scenario's. (The stop after a failed
    /// action, index `event_count()`, is never seen by the integrator: an
    /// action fails between phases, and the driver finds the stop pending.)
    #[inline]
    fn event_count(&self) -> usize {
        self.first() + self.events.len()
    }

    /// The specifications kept by [`Model::prepare`] (the integrator reads
    /// them at every step; they change only between phases).
    #[inline]
    fn event_spec(&self, index: usize) -> EventSpec {
        self.specs[index]
    }

    #[inline(always)]
    fn event_value(&mut self, index: usize, t: f64, y: &DynState) -> f64 {
        if index < self.first() {
            if self.integrals.is_empty() {
                return self.model.event_value(index, t, y);
            }
            let sub = self.model_state(y);
            return self.model.event_value(index, t, &sub);
        }
        let Some(j) = self.scenario(index) else {
            return 1.0;
        };
        if self.spent(j) {
            return 1.0;
        }
        match &self.events[j].trigger {
            Trigger::Zero { function, .. } => {
                let function = function.clone();
                self.fill(t, y, function.reads_quantities());
                function.value(&self.values)
            }
            Trigger::Extremum { .. } => self.rate_of(j, t, y),
            Trigger::Time { .. } | Trigger::After { .. } => 1.0,
        }
    }

    /// As [`event_value`](Self::event_value), with an extremum's rate
    /// taken along the given f(t, y) instead of a right-hand side of its
    /// own (the same f: the same value).
    #[inline]
    fn event_value_with_derivative(
        &mut self,
        index: usize,
        t: f64,
        y: &DynState,
        dydt: &DynState,
    ) -> f64 {
        match self.scenario(index) {
            Some(j)
                if !self.spent(j) && matches!(self.events[j].trigger, Trigger::Extremum { .. }) =>
            {
                self.rate_given(j, t, y, dydt)
            }
            _ => self.event_value(index, t, y),
        }
    }
}

impl<M: Model> Model for Augmented<M> {
    fn start(&mut self) -> (f64, DynState) {
        self.fired.fill(false);
        self.counts.fill(0);
        self.due.fill(false);
        self.armed_s.fill(f64::INFINITY);
        self.log.clear();
        self.failure = None;
        // The specifications are brought up to date by `prepare`, before
        // the first phase.
        let (t0, sub) = self.model.start();
        if self.integrals.is_empty() {
            return (t0, sub);
        }
        let Ok(mut y) = DynState::zeros(self.n + self.integrals.len()) else {
            return (t0, sub);
        };
        y.as_mut_slice()[..self.n].copy_from_slice(sub.as_slice());
        for (slot, integral) in y.as_mut_slice()[self.n..].iter_mut().zip(&self.integrals) {
            *slot = integral.initial_value;
        }
        (t0, y)
    }

    fn event(&self, index: usize) -> ModelEvent<'_> {
        if index < self.first() {
            let event = self.model.event(index);
            if event.action == EventAction::Record && !self.followers[index].is_empty() {
                return ModelEvent {
                    action: EventAction::Transition,
                    ..event
                };
            }
            return event;
        }
        match self.scenario(index) {
            Some(j) => ModelEvent {
                name: &self.events[j].name,
                action: if self.events[j].stops {
                    EventAction::Stop
                } else if self.terminal(j) {
                    EventAction::Transition
                } else {
                    EventAction::Record
                },
            },
            None => ModelEvent {
                name: "action_failed",
                action: EventAction::Stop,
            },
        }
    }

    fn fired(&mut self, index: usize, t: f64, y: &mut DynState) {
        self.note_scenario(index);
        if self.event(index).action == EventAction::Record {
            if index < self.first() {
                self.fire_model(index, t, y);
            }
            return;
        }
        let extrema = self
            .events
            .iter()
            .any(|e| matches!(e.trigger, Trigger::Extremum { .. }));
        // The event specifications follow in `prepare`, before the next
        // phase.
        if !extrema {
            return self.apply_change(index, t, y);
        }
        let before = self.extremum_rates(t, y);
        self.apply_change(index, t, y);
        self.mark_boundary_extrema(&before, t, y);
    }

    fn pending(&self, t: f64, y: &DynState) -> Option<usize> {
        if self.failure.is_some() {
            return Some(self.failure_index());
        }
        let pending = if self.integrals.is_empty() {
            self.model.pending(t, y)
        } else {
            self.model.pending(t, &self.model_state(y))
        };
        if let Some(i) = pending {
            return Some(i);
        }
        let at = |time: f64| crate::model::simulation::reached(time, t);
        (0..self.events.len())
            .find(|&j| match &self.events[j].trigger {
                _ if self.spent(j) => false,
                _ if self.due[j] => true,
                Trigger::Time { time_s } => {
                    !self.fired[j] && at(*time_s) && *time_s >= self.start_time_s
                }
                Trigger::After { .. } => at(self.armed_s[j]),
                _ => false,
            })
            .map(|j| self.first() + j)
    }

    /// Readies the model for a solve from (t, y) and keeps the events'
    /// specifications for it.
    fn prepare(&mut self, t: f64, y: &DynState) {
        if self.integrals.is_empty() {
            self.model.prepare(t, y);
        } else {
            let sub = self.model_state(y);
            self.model.prepare(t, &sub);
        }
        self.refresh_specs();
    }

    /// The model's invariants, on its part of the state (the scenario's
    /// integrals have none).
    fn check(&self, t: f64, y: &DynState) -> Result<(), crate::model::InvariantViolation> {
        self.model.check(t, &self.model_state(y))
    }

    fn state_names(&self) -> Vec<String> {
        let mut names = self.model.state_names();
        names.extend(self.integrals.iter().map(|i| i.name.clone()));
        names
    }

    fn quantities(&self) -> Vec<QuantitySpec> {
        self.quantity_names.to_vec()
    }

    fn evaluate_quantities(&mut self, t: f64, y: &DynState, out: &mut [f64]) {
        let sub = self.model_state(y);
        self.model.evaluate_quantities(t, &sub, out);
    }

    /// The model's own, with the model's part of the derivative (the
    /// integrals' rates come after it).
    fn evaluate_wanted_quantities(
        &mut self,
        t: f64,
        y: &DynState,
        derivative: Option<&DynState>,
        wanted: &[bool],
        out: &mut [f64],
    ) {
        let sub = self.model_state(y);
        let rate = derivative.map(|d| self.model_state(d));
        self.model
            .evaluate_wanted_quantities(t, &sub, rate.as_ref(), wanted, out);
    }

    fn check_action(&self, action: &ModelAction) -> Result<(), crate::model::ModelError> {
        self.model.check_action(action)
    }

    fn act(
        &mut self,
        action: &ModelAction,
        t: f64,
        y: &mut DynState,
    ) -> Result<(), crate::model::ModelError> {
        let mut sub = self.model_state(y);
        self.model.act(action, t, &mut sub)?;
        y.as_mut_slice()[..self.n].copy_from_slice(sub.as_slice());
        Ok(())
    }
}
