//! The step driver: Hairer's step-size control with rejections, FSAL,
//! landing on stops (the end of the span and time events), the step limits
//! and the typed failures. What happens after an accepted step (events,
//! output, dense output) is in `events.rs`, the first step in `hinit.rs`.
//!
//! A [`Solver`] owns every buffer it needs; after the first solve of a given
//! number of events (and, for RODAS, of a given state dimension), a solve
//! allocates nothing (the observer may).
//!
//! The explicit methods step here with `stages.rs`, RODAS with `rodas.rs`
//! (a Jacobian at each new step's start, W factored for each trial
//! step); a solve of a system that may turn stiff ([`OdeSystem::stiff`])
//! switches from the one to the other ([`Options::stiff_method`]) when
//! `stiffness.rs` finds it stiff (theory (V.81)).

use super::options::{check_rtol, Method, Options, OptionsError, StepControl};
use super::outcome::{Outcome, SolveError, Stats, StopReason};
use super::rodas::{self, RodasWork};
use super::stages::{self, Dense, Work};
use super::state::State;
use super::stiffness::StiffnessTest;
use super::system::{EventKind, Observer, OdeSystem, OutputMode};

/// Where |t| exceeds this multiple of the step, a step is taken as the
/// exact difference (t + h) − t of the floating-point times: t + h rounds
/// by up to ε |t| / 2, more than 1e-13 of h from here on (the test costs
/// less than the subtraction, which holds up the stages).
const ROUNDING_RATIO: f64 = 1e3;

/// A reusable integrator for states of type `S`.
#[derive(Debug, Clone)]
pub struct Solver<S> {
    pub(super) options: Options,
    /// The method of the current (or last) solve.
    pub(super) method: Method,
    component_tolerances: Option<(S, S)>,
    /// Event function values at the start of the current step.
    pub(super) g_old: Vec<f64>,
    /// ... and at its end.
    pub(super) g_new: Vec<f64>,
    /// Events found in the current step: (time, index).
    pub(super) hits: Vec<(f64, usize)>,
    /// The stage and dense-output buffers of the last solve, kept for the
    /// next one (they are large for a `DynState`: no need to rebuild them).
    spare: Option<Buffers<S>>,
    /// RODAS's Jacobian and factors, made by the first RODAS solve.
    rodas: Option<Box<RodasWork>>,
}

/// The stage and dense-output buffers of one solve.
type Buffers<S> = (Box<Work<S>>, Box<Dense<S>>);

/// Everything that changes during one solve.
pub(super) struct Run<'o, S, O> {
    pub work: Box<Work<S>>,
    pub dense: Box<Dense<S>>,
    pub dense_ready: bool,
    pub stats: Stats,
    pub direction: f64,
    pub observer: &'o mut O,
    pub mode: OutputMode,
    pub grid_next: usize,
}

impl<S: State> Solver<S> {
    /// A solver with the given options, checked.
    pub fn new(options: Options) -> Result<Self, OptionsError> {
        options.validate()?;
        Ok(Self {
            method: options.method,
            options,
            component_tolerances: None,
            g_old: Vec::new(),
            g_new: Vec::new(),
            hits: Vec::new(),
            spare: None,
            rodas: None,
        })
    }

    /// The options in force.
    pub fn options(&self) -> &Options {
        &self.options
    }

    /// Sets per-component relative and absolute tolerances, which replace the
    /// scalar ones of the options. Each must be positive and finite, and
    /// each relative one at least [`MIN_RTOL`](super::MIN_RTOL).
    pub fn set_component_tolerances(&mut self, rtol: S, atol: S) -> Result<(), OptionsError> {
        for (name, v) in [("rtol", &rtol), ("atol", &atol)] {
            if v.dim() != rtol.dim() || v.dim() != atol.dim() {
                return Err(OptionsError::ToleranceLength {
                    given: atol.dim(),
                    expected: rtol.dim(),
                });
            }
            if let Some(&bad) = v.as_slice().iter().find(|x| !(**x > 0.0 && x.is_finite())) {
                return Err(OptionsError::NotPositive { name, value: bad });
            }
        }
        for &r in rtol.as_slice() {
            check_rtol(r)?;
        }
        self.component_tolerances = Some((rtol, atol));
        Ok(())
    }

    /// Integrates `system` from (t0, y0) towards `t_end` (which may lie before
    /// `t0`), reporting samples and events to `observer`. Stops at `t_end` or
    /// at the first terminal event, and returns the state there.
    pub fn solve<Sys, O>(
        &mut self,
        system: &mut Sys,
        t0: f64,
        y0: S,
        t_end: f64,
        observer: &mut O,
    ) -> Result<Outcome<S>, SolveError<S>>
    where
        Sys: OdeSystem<State = S>,
        O: Observer<S>,
    {
        if !(t0.is_finite() && t_end.is_finite() && y0.is_finite()) {
            return Err(SolveError::NonFiniteInput { t: t0, y: y0 });
        }
        let (mut work, dense) = match self.spare.take() {
            Some((work, dense)) if work.y_new.dim() == y0.dim() => (work, dense),
            _ => (Box::new(Work::new(y0)), Box::new(Dense::new(y0))),
        };
        match self.component_tolerances {
            Some((rtol, atol)) => {
                if rtol.dim() != y0.dim() {
                    return Err(OptionsError::ToleranceLength {
                        given: rtol.dim(),
                        expected: y0.dim(),
                    }
                    .into());
                }
                work.rtol.assign_from(&rtol);
                work.atol.assign_from(&atol);
            }
            None => {
                work.rtol.as_mut_slice().fill(self.options.rtol);
                work.atol.as_mut_slice().fill(self.options.atol);
            }
        }
        let direction = if t_end >= t0 { 1.0 } else { -1.0 };
        let mode = observer.mode();
        let grid_next = match mode {
            OutputMode::Grid => observer
                .grid()
                .iter()
                .position(|&tg| direction * (tg - t0) >= 0.0)
                .unwrap_or(observer.grid().len()),
            _ => 0,
        };
        let mut run = Run {
            work,
            dense,
            dense_ready: false,
            stats: Stats::default(),
            direction,
            observer,
            mode,
            grid_next,
        };
        let result = self.integrate(system, t0, y0, t_end, &mut run);
        self.spare = Some((run.work, run.dense));
        result
    }

    fn integrate<Sys, O>(
        &mut self,
        sys: &mut Sys,
        t0: f64,
        y0: S,
        t_end: f64,
        run: &mut Run<'_, S, O>,
    ) -> Result<Outcome<S>, SolveError<S>>
    where
        Sys: OdeSystem<State = S>,
        O: Observer<S>,
    {
        // The stiff method this solve may switch to (V.81).
        let opts = &self.options;
        let switch_to = match opts.stiff_method {
            Some(stiff)
                if opts.step_control == StepControl::Adaptive
                    && stiff != opts.method
                    && sys.stiff(t0, &y0) =>
            {
                Some(stiff)
            }
            _ => None,
        };
        let mut rodas_work = self.rodas.take();
        let result = self.step_loop(sys, t0, y0, t_end, run, switch_to, &mut rodas_work);
        self.rodas = rodas_work;
        result
    }

    /// RODAS's buffers for states like `y` (made once for a dimension,
    /// then kept), readied for a solve from `y`.
    fn ready_rodas<Sys: OdeSystem<State = S>>(slot: &mut Option<Box<RodasWork>>, sys: &Sys, y: &S) {
        if slot.as_ref().is_none_or(|work| work.dim() != y.dim()) {
            *slot = Some(Box::new(RodasWork::new(y.dim())));
        }
        if let Some(work) = slot.as_deref_mut() {
            work.prepare(sys, y);
        }
    }

    /// The step loop of [`integrate`](Self::integrate): the options'
    /// method, switched to `switch_to` when Hairer's test finds the
    /// problem stiff.
    #[allow(clippy::too_many_arguments)]
    fn step_loop<Sys, O>(
        &mut self,
        sys: &mut Sys,
        t0: f64,
        y0: S,
        t_end: f64,
        run: &mut Run<'_, S, O>,
        mut switch_to: Option<Method>,
        rodas_work: &mut Option<Box<RodasWork>>,
    ) -> Result<Outcome<S>, SolveError<S>>
    where
        Sys: OdeSystem<State = S>,
        O: Observer<S>,
    {
        let opts = self.options;
        let dir = run.direction;
        let adaptive = opts.step_control == StepControl::Adaptive;
        let mut method = opts.method;
        self.method = method;
        let mut controller = opts.controller.resolve(method);
        let n_events = sys.event_count();
        self.g_old.clear();
        self.g_old.resize(n_events, 0.0);
        self.g_new.clear();
        self.g_new.resize(n_events, 0.0);
        // Room for every event to fire in one step, so that no later solve
        // with as many events allocates.
        self.hits.clear();
        self.hits.reserve(n_events);
        let mut t = t0;
        let mut y = y0;
        sys.rhs(t, &y, &mut run.work.k[0]);
        run.stats.rhs_evals += 1;
        if !run.work.k[0].is_finite() {
            return Err(SolveError::NonFiniteDerivative { t, y });
        }
        for i in 0..n_events {
            if let EventKind::State(_) = sys.event_spec(i).kind {
                self.g_old[i] = sys.event_value_with_derivative(i, t0, &y0, &run.work.k[0]);
                run.stats.event_evals += 1;
            }
        }
        match run.mode {
            OutputMode::EveryStep => run.observer.sample_with_derivative(t, &y, &run.work.k[0]),
            OutputMode::Grid => Self::emit_grid_at(run, t, &y),
            OutputMode::EventsOnly => {}
        }
        if t == t_end {
            return Ok(self.finish(t, y, StopReason::EndTime, run, 0.0));
        }

        let max_step = opts.max_step_s.min((t_end - t0).abs());
        let mut h = match opts.step_control {
            StepControl::Fixed { step_s } => step_s,
            StepControl::Adaptive => match opts.initial_step_s {
                Some(h0) => h0,
                None => self
                    .initial_step(sys, t, &y, dir, max_step, run)
                    .max(opts.min_step_s),
            },
        }
        .min(max_step)
            * dir;
        // ln of the previous accepted step's error, at least ln(1e-4).
        const LN_ERR_OLD_FLOOR: f64 = -9.210340371976182;
        let mut ln_err_old: f64 = LN_ERR_OLD_FLOOR;
        let mut rejected_last = false;
        // The last trial step was rejected for a NaN or an infinity.
        let mut non_finite_last = false;
        let mut steps: u64 = 0;
        // RODAS: whether the Jacobian is that of (t, y); Gustafsson's
        // predictive controller's last accepted step and its error (V.82).
        if method == Method::Rodas {
            Self::ready_rodas(rodas_work, sys, &y);
        }
        let mut jacobian_current = false;
        let mut accepted_step: Option<(f64, f64)> = None;
        let mut stiffness = StiffnessTest::default();

        loop {
            if steps >= opts.max_steps {
                return Err(SolveError::TooManySteps {
                    t,
                    y,
                    max_steps: opts.max_steps,
                    looks_stiff: stiffness.looks_stiff,
                });
            }
            // Land exactly on the next stop: the end of the span or a pending
            // time event (Hairer's rule: stretch up to 1 % to land). `h` stays
            // the controller's step; `h_step` is the one taken.
            let t_stop = self.next_stop(sys, t, t_end, dir);
            let mut h_step = h;
            let landing = dir * (t + 1.01 * h - t_stop) >= 0.0;
            if landing {
                h_step = t_stop - t;
                if 0.1 * h_step.abs() <= t.abs() * f64::EPSILON {
                    // The stop lies within round-off of t: move onto it
                    // without a step, and keep the controller's step.
                    let t_old = t;
                    t = t_stop;
                    jacobian_current = false;
                    if let Some(end) = self.after_step(sys, t, &y, t_old, t_end, run, false) {
                        return Ok(self.end_outcome(end, run, 0.0));
                    }
                    std::mem::swap(&mut self.g_old, &mut self.g_new);
                    continue;
                }
            }
            // The minimum step bounds the controller's steps, but not one
            // that lands on a stop.
            if 0.1 * h_step.abs() <= t.abs() * f64::EPSILON
                || (adaptive && !landing && h.abs() < opts.min_step_s)
            {
                if non_finite_last {
                    // Retrying smaller down to here did not avoid it.
                    return Err(SolveError::NonFiniteDerivative { t, y });
                }
                return Err(SolveError::StepSizeTooSmall {
                    t,
                    y,
                    step_s: h_step,
                    looks_stiff: stiffness.looks_stiff,
                });
            }
            steps += 1;
            // Shortened to land on a stop (before the rounding below).
            let shortened = h_step.abs() < h.abs();
            if !landing && t.abs() > ROUNDING_RATIO * h_step.abs() {
                // The step the time actually advances: t + h rounds to
                // the grid of |t|'s floating-point numbers, and a step of
                // exactly t_new − t keeps y consistent with t where |t| is
                // large against h (x' = 1 from t = 1e12 gains x = t − t0,
                // not the sum of the unrounded steps). Below the ratio the
                // rounding is under 1e-13 of the step, and skipped.
                h_step = (t + h_step) - t;
            }

            let err = match method {
                Method::Dop853 => stages::dop853_step(sys, &mut run.work, t, &y, h_step, adaptive),
                Method::Dopri5 => stages::dopri5_step(sys, &mut run.work, t, &y, h_step, adaptive),
                Method::Rk4 => {
                    stages::rk4_step(sys, &mut run.work, t, &y, h_step);
                    0.0
                }
                Method::Rodas => {
                    let Some(work) = rodas_work.as_deref_mut() else {
                        unreachable!("integrate makes RODAS's buffers");
                    };
                    if !jacobian_current {
                        work.jacobian(sys, &mut run.work, t, &y, dir);
                        run.stats.rhs_evals += work.jacobian_cost();
                        jacobian_current = true;
                    }
                    // A singular W counts as a failed trial (rodas.f halves h).
                    rodas::rodas_step(sys, &mut run.work, work, t, &y, h_step, adaptive)
                        .unwrap_or(f64::NAN)
                }
            };
            run.stats.rhs_evals += match method {
                Method::Dop853 => 11,
                Method::Dopri5 => 6,
                Method::Rk4 => 3,
                Method::Rodas => 5,
            };
            if method == Method::Rodas && !adaptive && !err.is_finite() {
                // A fixed step cannot retry smaller: W = I − hγJ is
                // singular at this step (or J not finite).
                return Err(SolveError::StepSizeTooSmall {
                    t,
                    y,
                    step_s: h_step,
                    looks_stiff: false,
                });
            }

            let mut h_new = h_step;
            if adaptive {
                let c = &controller;
                if !err.is_finite() || !run.work.y_new.is_finite() {
                    // A stage left the domain of the right-hand side: retry smaller.
                    run.stats.steps_rejected += 1;
                    h = h_step / c.inverse_min_factor;
                    rejected_last = true;
                    non_finite_last = true;
                    continue;
                }
                non_finite_last = false;
                // Hairer's controller (DOP853/DOPRI5): fac = err^expo1 / err_old^beta.
                let fac = if c.exponent == 0.125 && c.beta == 0.0 {
                    // DOP853's err^(1/8) as three square roots (a pow is
                    // several times dearer).
                    let fac11 = err.sqrt().sqrt().sqrt();
                    if err > 1.0 {
                        run.stats.steps_rejected += 1;
                        h = h_step / c.inverse_min_factor.min(fac11 / c.safety);
                        rejected_last = true;
                        continue;
                    }
                    fac11 / c.safety
                } else {
                    // err^expo1 / err_old^beta as one exp of logarithms: one
                    // ln and one exp per step instead of two pow calls.
                    let ln_err = err.ln();
                    if err > 1.0 {
                        let fac11 = (c.exponent * ln_err).exp();
                        run.stats.steps_rejected += 1;
                        h = h_step / c.inverse_min_factor.min(fac11 / c.safety);
                        rejected_last = true;
                        continue;
                    }
                    let fac = (c.exponent * ln_err - c.beta * ln_err_old).exp() / c.safety;
                    // ln(max(err, 1e-4)), as Hairer's FACOLD.
                    ln_err_old = ln_err.max(LN_ERR_OLD_FLOOR);
                    if method == Method::Rodas {
                        // Gustafsson's predictive step (rodas.f's PRED):
                        // fac = max(fac, (h_acc/h) (err²/err_acc)^(1/4) / safety).
                        let gustafsson = match accepted_step {
                            Some((h_acc, err_acc)) => {
                                (h_acc / h_step)
                                    * (c.exponent * (2.0 * ln_err - err_acc.ln())).exp()
                                    / c.safety
                            }
                            None => 0.0,
                        };
                        accepted_step = Some((h_step, err.max(1e-2)));
                        fac.max(gustafsson.clamp(c.inverse_max_factor, c.inverse_min_factor))
                    } else {
                        fac
                    }
                }
                .clamp(c.inverse_max_factor, c.inverse_min_factor);
                h_new = h_step / fac;
                if rejected_last {
                    h_new = dir * h_new.abs().min(h_step.abs());
                }
                if shortened {
                    // The step was shortened to land on a stop: its small
                    // error says nothing against the step the controller
                    // had chosen, so go on with that one at least.
                    h_new = dir * h_new.abs().max(h.abs());
                }
            }
            if !adaptive && !run.work.y_new.is_finite() {
                return Err(SolveError::NonFiniteDerivative { t, y });
            }
            rejected_last = false;
            if h_new.abs() > opts.max_step_s {
                h_new = dir * opts.max_step_s;
            }

            // Accepted: the derivative at the new point (FSAL).
            let t_new = if landing { t_stop } else { t + h_step };
            match method {
                Method::Dop853 => {
                    sys.rhs(t_new, &run.work.y_new, &mut run.work.k[12]);
                    run.stats.rhs_evals += 1;
                }
                Method::Rk4 => {
                    sys.rhs(t_new, &run.work.y_new, &mut run.work.k[4]);
                    run.stats.rhs_evals += 1;
                }
                Method::Rodas => {
                    let slot = rodas::DERIVATIVE_SLOT;
                    sys.rhs(t_new, &run.work.y_new, &mut run.work.k[slot]);
                    run.stats.rhs_evals += 1;
                    jacobian_current = false;
                }
                Method::Dopri5 => {}
            }
            if adaptive {
                // Hairer's test for stiffness (V.81), before the events
                // reuse the stage scratch.
                let every_step = switch_to.is_some();
                let accepted = run.stats.steps_accepted + 1;
                stiffness.after_step(method, accepted, h_step, &run.work, every_step);
            }
            let f_slot = method.derivative_slot();
            if !run.work.k[f_slot].is_finite() {
                return Err(SolveError::NonFiniteDerivative {
                    t: t_new,
                    y: run.work.y_new,
                });
            }
            run.stats.steps_accepted += 1;
            run.dense_ready = false;
            run.dense.t_old = t;
            run.dense.h = h_step;
            run.dense.y_old.assign_from(&y);
            y.assign_from(&run.work.y_new);
            if let Some(end) = self.after_step(sys, t_new, &y, t, t_end, run, true) {
                return Ok(self.end_outcome(end, run, h_new));
            }
            let (first, rest) = run.work.k.split_at_mut(1);
            first[0].assign_from(&rest[f_slot - 1]);
            t = t_new;
            std::mem::swap(&mut self.g_old, &mut self.g_new);
            if let Some(stiff) = switch_to.filter(|_| stiffness.switch_due()) {
                // Stability holds the explicit steps: go on with the stiff
                // method from here, with the step the controller proposed.
                switch_to = None;
                method = stiff;
                self.method = stiff;
                controller = opts.controller.resolve(stiff);
                ln_err_old = LN_ERR_OLD_FLOOR;
                if stiff == Method::Rodas {
                    Self::ready_rodas(rodas_work, sys, &y);
                    jacobian_current = false;
                }
            }
            h = match opts.step_control {
                StepControl::Fixed { step_s } => dir * step_s,
                StepControl::Adaptive => h_new,
            };
        }
    }

    /// The nearest of `t_end`, the next time event after `t` and, with an
    /// adaptive step, the system's next break point
    /// ([`OdeSystem::next_break`]).
    fn next_stop<Sys: OdeSystem<State = S>>(&self, sys: &Sys, t: f64, t_end: f64, dir: f64) -> f64 {
        let mut stop = t_end;
        for i in 0..self.g_old.len() {
            if let EventKind::Time { time_s } = sys.event_spec(i).kind {
                if dir * (time_s - t) > 0.0 && dir * (time_s - stop) < 0.0 {
                    stop = time_s;
                }
            }
        }
        if self.options.step_control == StepControl::Adaptive {
            if let Some(time_s) = sys.next_break(t, dir) {
                if dir * (time_s - t) > 0.0 && dir * (time_s - stop) < 0.0 {
                    stop = time_s;
                }
            }
        }
        stop
    }

    pub(super) fn finish<O>(
        &self,
        t: f64,
        y: S,
        stop: StopReason,
        run: &Run<'_, S, O>,
        next_step_s: f64,
    ) -> Outcome<S> {
        Outcome {
            t,
            y,
            stop,
            stats: run.stats,
            next_step_s,
        }
    }
}
