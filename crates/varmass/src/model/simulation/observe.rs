//! What the phase driver tells its observer: [`ModelObserver`] (samples
//! with the model's quantities, all of them or the ones it reads, and
//! events), an integrator [`Observer`] seen as one (`Plain`), and the
//! driver's own observer of each phase's solve (`Collect`), which evaluates
//! the quantities on a copy of the model and keeps the events.

use super::{EventRecord, Model};
use crate::integrate::{DynState, Observer, OutputMode, State};

/// Receives a model's run as it is computed: samples with the model's
/// quantities, and events as the integrator reports them.
pub trait ModelObserver {
    /// Which samples to deliver.
    fn mode(&self) -> OutputMode {
        OutputMode::EveryStep
    }
    /// The sample times for [`OutputMode::Grid`], s.
    fn grid(&self) -> &[f64] {
        &[]
    }
    /// Whether samples and events carry the model's quantities (computed
    /// then, at a cost; not in the step loop).
    fn wants_quantities(&self) -> bool {
        false
    }
    /// The quantities each sample reads, as indices into the model's
    /// [`Model::quantities`], when not all of them: only those are then
    /// evaluated at samples ([`Model::evaluate_wanted_quantities`]; the
    /// others hold stale values), while events still carry them all.
    /// `None` (the default): all of them.
    fn sample_quantities(&self) -> Option<&[usize]> {
        None
    }
    /// One point of the trajectory, with the quantities when wanted (else
    /// an empty slice).
    fn sample(&mut self, t: f64, y: &DynState, quantities: &[f64]);
    /// An event as the integrator reports it (the run's [`EventHit`](super::EventHit)s come
    /// back with the outcome, in time order).
    fn event(&mut self, _record: &EventRecord<DynState>) {}
}

/// An integrator [`Observer`] seen as a [`ModelObserver`] (no quantities).
pub(super) struct Plain<'a, O>(pub(super) &'a mut O);

impl<O: Observer<DynState>> ModelObserver for Plain<'_, O> {
    fn mode(&self) -> OutputMode {
        self.0.mode()
    }
    fn grid(&self) -> &[f64] {
        self.0.grid()
    }
    fn sample(&mut self, t: f64, y: &DynState, _quantities: &[f64]) {
        self.0.sample(t, y);
    }
    fn event(&mut self, record: &EventRecord<DynState>) {
        self.0.event(record);
    }
}

/// Forwards samples and events to the caller's observer and keeps the events.
pub(super) struct Collect<'a, O, M> {
    pub(super) inner: &'a mut O,
    pub(super) events: Vec<(usize, f64, DynState, Vec<f64>)>,
    /// The last sample delivered.
    pub(super) last_sample: Option<(f64, DynState)>,
    /// A copy of the model as it is in this phase, to evaluate its
    /// quantities while the solver holds the model (the model changes only
    /// between phases).
    pub(super) snapshot: Option<M>,
    pub(super) buffer: Vec<f64>,
    /// A flag per quantity: the ones samples read
    /// ([`ModelObserver::sample_quantities`]); `None` for all.
    pub(super) wanted: Option<Vec<bool>>,
}

impl<O: ModelObserver, M: Model> Collect<'_, O, M> {
    pub(super) fn quantities(&mut self, t: f64, y: &DynState) {
        if let Some(model) = &mut self.snapshot {
            model.evaluate_quantities(t, y, &mut self.buffer);
        }
    }

    /// A sample, unless it repeats the last one, with the quantities it
    /// reads (from the derivative at (t, y) when the integrator has it).
    fn deliver(&mut self, t: f64, y: &DynState, derivative: Option<&DynState>) {
        if self.repeats(t, y) {
            return;
        }
        match (&mut self.snapshot, &self.wanted) {
            (Some(model), Some(wanted)) => {
                model.evaluate_wanted_quantities(t, y, derivative, wanted, &mut self.buffer)
            }
            (Some(model), None) => model.evaluate_quantities(t, y, &mut self.buffer),
            (None, _) => {}
        }
        self.inner.sample(t, y, &self.buffer);
    }

    /// Whether (t, y) repeats the last sample: a restarted phase begins
    /// where the last one ended; that repeat is skipped unless the
    /// transition really changed the state (a dropped stage shows as a
    /// step), ignoring round-off such as the clamp of a stream's
    /// transferred mass to its reservoir. Otherwise (t, y) becomes the last
    /// sample.
    fn repeats(&mut self, t: f64, y: &DynState) -> bool {
        if let Some((t_last, y_last)) = &self.last_sample {
            let same = *t_last == t
                && y_last
                    .as_slice()
                    .iter()
                    .zip(y.as_slice())
                    .all(|(a, b)| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-300));
            if same {
                return true;
            }
        }
        self.last_sample = Some((t, *y));
        false
    }
}

impl<O: ModelObserver, M: Model> Observer<DynState> for Collect<'_, O, M> {
    fn mode(&self) -> OutputMode {
        self.inner.mode()
    }
    fn grid(&self) -> &[f64] {
        self.inner.grid()
    }
    fn sample(&mut self, t: f64, y: &DynState) {
        self.deliver(t, y, None);
    }
    fn sample_with_derivative(&mut self, t: f64, y: &DynState, derivative: &DynState) {
        self.deliver(t, y, Some(derivative));
    }
    fn event(&mut self, record: &EventRecord<DynState>) {
        self.quantities(record.t, &record.y);
        self.events
            .push((record.index, record.t, record.y, self.buffer.clone()));
        self.inner.event(record);
    }
}
