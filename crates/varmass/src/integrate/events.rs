//! What happens after an accepted step: state events located on the dense
//! output (Brent), time events, grid and every-step output, and the lazy
//! construction of the dense output.
//!
//! States interpolated here are written into the stage scratch state
//! `Work::y_stage` (free once the step and its dense output are built)
//! rather than into fresh copies: a copy of a whole `DynState` is 264 bytes,
//! a `memcpy` call, and the end of a solve is reported as a small
//! `(time, reason)` with the final state in that scratch state, because a
//! returned `Outcome` was moved (copied) after every step, ended or not.

use super::options::Method;
use super::outcome::{Outcome, StopReason};
use super::rodas;
use super::root::brent;
use super::solver::{Run, Solver};
use super::stages;
use super::state::State;
use super::system::{Crossing, EventKind, EventRecord, Observer, OdeSystem, OutputMode};

impl<S: State> Solver<S> {
    /// Events, output and the end test after the step (t_old -> t_new).
    /// `stepped` is false when t moved onto a stop lying within round-off
    /// of t_old without a step (the state is unchanged). Returns the time
    /// and the reason when the solve ends here, with the state there in
    /// `run.work.y_stage` (see [`Solver::end_outcome`]).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn after_step<Sys, O>(
        &mut self,
        sys: &mut Sys,
        t_new: f64,
        y_new: &S,
        t_old: f64,
        t_end: f64,
        run: &mut Run<'_, S, O>,
        stepped: bool,
    ) -> Option<(f64, StopReason)>
    where
        Sys: OdeSystem<State = S>,
        O: Observer<S>,
    {
        let dir = run.direction;
        self.hits.clear();
        let event_tol = self.options.event_tolerance;
        // The number of events read at the start of the solve.
        for i in 0..self.g_old.len() {
            let spec = sys.event_spec(i);
            match spec.kind {
                EventKind::Time { time_s } => {
                    if time_s == t_new {
                        self.hits.push((time_s, i));
                    }
                }
                EventKind::State(crossing) => {
                    // After a step, f(t_new, y_new) is the FSAL stage.
                    let g1 = if stepped {
                        let slot = self.method.derivative_slot();
                        sys.event_value_with_derivative(i, t_new, y_new, &run.work.k[slot])
                    } else {
                        sys.event_value(i, t_new, y_new)
                    };
                    run.stats.event_evals += 1;
                    self.g_new[i] = g1;
                    let g0 = self.g_old[i];
                    let fired = match crossing {
                        Crossing::Rising => g0 < 0.0 && g1 >= 0.0,
                        Crossing::Falling => g0 > 0.0 && g1 <= 0.0,
                        Crossing::Either => (g0 < 0.0 && g1 >= 0.0) || (g0 > 0.0 && g1 <= 0.0),
                    };
                    if !fired {
                        continue;
                    }
                    if g1 == 0.0 || !stepped {
                        // On the root, or moved within round-off of it.
                        self.hits.push((t_new, i));
                        continue;
                    }
                    self.ensure_dense(sys, run);
                    // |dt| <= event_tol · max(1, |t|) must hold wherever in
                    // the step the root lies: scale by the smallest |t| there.
                    let smallest_t = if t_old * t_new <= 0.0 {
                        0.0
                    } else {
                        t_old.abs().min(t_new.abs())
                    };
                    // And at most 1e-9 of the step: a step far shorter
                    // than the time tolerance (a mass emptied at 1e19 kg/s
                    // near t = 0, steps of 1e-19 s) would otherwise put the
                    // root anywhere in it, past the zero, where the state has
                    // run on (a negative mass). Normal steps (longer than
                    // 1e-5 max(1, |t|) s) keep the time tolerance.
                    let tol =
                        (0.5 * event_tol * smallest_t.max(1.0)).min(1e-9 * (t_new - t_old).abs());
                    let dense = &run.dense;
                    let y_probe = &mut run.work.y_stage;
                    let (t_root, evals) = brent(
                        |tt| {
                            dense.eval(tt, y_probe);
                            sys.event_value(i, tt, y_probe)
                        },
                        t_old,
                        t_new,
                        g0,
                        g1,
                        tol,
                    );
                    run.stats.event_evals += evals;
                    self.hits.push((t_root, i));
                }
            }
        }
        if self.hits.len() > 1 {
            self.hits
                .sort_unstable_by(|a, b| (dir * a.0).total_cmp(&(dir * b.0)).then(a.1.cmp(&b.1)));
        }
        for k in 0..self.hits.len() {
            let (t_hit, index) = self.hits[k];
            // The grid samples first: they use y_stage as scratch too.
            self.emit_grid_until(sys, run, t_hit, y_new, t_new, stepped);
            if t_hit == t_new {
                run.work.y_stage.assign_from(y_new);
            } else {
                self.ensure_dense(sys, run);
                run.dense.eval(t_hit, &mut run.work.y_stage);
            }
            let y_hit = run.work.y_stage;
            let terminal = sys.event_spec(index).terminal;
            run.observer.event(&EventRecord {
                index,
                t: t_hit,
                y: y_hit,
                terminal,
            });
            if terminal {
                // Events located at the same instant (within the location
                // tolerance) are reported too, at the terminal event's time
                // and state, so that the caller can apply them all: after a
                // restart they would not be seen again.
                let same =
                    2.0 * event_tol * t_hit.abs().max(1.0) + 4.0 * f64::EPSILON * t_hit.abs();
                for j in k + 1..self.hits.len() {
                    let (t_other, other) = self.hits[j];
                    if (t_other - t_hit).abs() > same {
                        break;
                    }
                    run.observer.event(&EventRecord {
                        index: other,
                        t: t_hit,
                        y: y_hit,
                        terminal: sys.event_spec(other).terminal,
                    });
                }
                if run.mode == OutputMode::EveryStep {
                    run.observer.sample(t_hit, &y_hit);
                }
                return Some((t_hit, StopReason::Event { index }));
            }
        }
        self.emit_grid_until(sys, run, t_new, y_new, t_new, stepped);
        if run.mode == OutputMode::EveryStep {
            if stepped {
                let slot = self.method.derivative_slot();
                run.observer
                    .sample_with_derivative(t_new, y_new, &run.work.k[slot]);
            } else {
                run.observer.sample(t_new, y_new);
            }
        }
        if t_new == t_end {
            run.work.y_stage.assign_from(y_new);
            return Some((t_new, StopReason::EndTime));
        }
        None
    }

    /// The outcome of a solve that [`after_step`](Self::after_step) ended at
    /// (`t`, `stop`), with its state from `run.work.y_stage`.
    pub(super) fn end_outcome<O>(
        &self,
        (t, stop): (f64, StopReason),
        run: &Run<'_, S, O>,
        next_step_s: f64,
    ) -> Outcome<S> {
        self.finish(t, run.work.y_stage, stop, run, next_step_s)
    }

    /// Delivers the grid samples up to and including `t_until`.
    pub(super) fn emit_grid_until<Sys, O>(
        &mut self,
        sys: &mut Sys,
        run: &mut Run<'_, S, O>,
        t_until: f64,
        y_new: &S,
        t_new: f64,
        stepped: bool,
    ) where
        Sys: OdeSystem<State = S>,
        O: Observer<S>,
    {
        if run.mode != OutputMode::Grid {
            return;
        }
        let dir = run.direction;
        loop {
            let Some(&tg) = run.observer.grid().get(run.grid_next) else {
                return;
            };
            if dir * (tg - t_until) > 0.0 {
                return;
            }
            if tg == t_new || !stepped {
                run.observer.sample(tg, y_new);
            } else {
                self.ensure_dense(sys, run);
                run.dense.eval(tg, &mut run.work.y_stage);
                run.observer.sample(tg, &run.work.y_stage);
            }
            run.grid_next += 1;
        }
    }

    /// Delivers the grid samples at exactly the start time.
    pub(super) fn emit_grid_at<O: Observer<S>>(run: &mut Run<'_, S, O>, t: f64, y: &S) {
        while let Some(&tg) = run.observer.grid().get(run.grid_next) {
            if tg != t {
                return;
            }
            run.observer.sample(tg, y);
            run.grid_next += 1;
        }
    }

    /// Builds the dense output of the last accepted step if not yet built
    /// (DOP853 pays 3 evaluations for it, only in steps that need it).
    pub(super) fn ensure_dense<Sys, O>(&self, sys: &mut Sys, run: &mut Run<'_, S, O>)
    where
        Sys: OdeSystem<State = S>,
    {
        if run.dense_ready {
            return;
        }
        // The step is (dense.t_old, dense.y_old) -> (+ dense.h, work.y_new).
        match self.method {
            Method::Dop853 => {
                stages::dop853_dense(sys, &mut run.work, &mut run.dense);
                run.stats.rhs_evals += 3;
            }
            Method::Dopri5 => stages::dopri5_dense(&run.work, &mut run.dense),
            Method::Rk4 => stages::hermite_dense(&run.work, &mut run.dense),
            Method::Rodas => rodas::rodas_dense(&run.work, &mut run.dense),
        }
        run.dense_ready = true;
    }
}
