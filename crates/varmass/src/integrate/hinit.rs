//! Hairer's automatic choice of the first step (HINIT).

use super::solver::{Run, Solver};
use super::state::State;
use super::system::OdeSystem;

impl<S: State> Solver<S> {
    /// Hairer's HINIT (HNW I, II.4): a first step from the sizes of y, f and
    /// an estimate of the second derivative. One evaluation.
    pub(super) fn initial_step<Sys, O>(
        &self,
        sys: &mut Sys,
        t: f64,
        y: &S,
        dir: f64,
        max_step: f64,
        run: &mut Run<'_, S, O>,
    ) -> f64
    where
        Sys: OdeSystem<State = S>,
    {
        let order = self.method.order() as f64;
        let w = &mut run.work;
        let (y0, f0) = (y.as_slice(), w.k[0].as_slice());
        let (rtol, atol) = (w.rtol.as_slice(), w.atol.as_slice());
        let mut dnf = 0.0;
        let mut dny = 0.0;
        for i in 0..y0.len() {
            let sk = atol[i] + rtol[i] * y0[i].abs();
            dnf += (f0[i] / sk).powi(2);
            dny += (y0[i] / sk).powi(2);
        }
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            (dny / dnf).sqrt() * 0.01
        };
        h = h.min(max_step);
        for i in 0..y0.len() {
            w.y_stage.as_mut_slice()[i] = y0[i] + dir * h * f0[i];
        }
        sys.rhs(t + dir * h, &w.y_stage, &mut w.k[1]);
        run.stats.rhs_evals += 1;
        let f1 = w.k[1].as_slice();
        let f0 = w.k[0].as_slice();
        let mut der2 = 0.0;
        for i in 0..y0.len() {
            let sk = atol[i] + rtol[i] * y0[i].abs();
            der2 += ((f1[i] - f0[i]) / sk).powi(2);
        }
        let der2 = der2.sqrt() / h;
        let der12 = der2.abs().max(dnf.sqrt());
        let h1 = if der12 <= 1e-15 {
            (h * 1e-3).max(1e-6)
        } else {
            (0.01 / der12).powf(1.0 / order)
        };
        let h_init = (100.0 * h).min(h1).min(max_step);
        if h_init > 0.0 {
            h_init
        } else {
            // f at the Euler probe was infinite (or y, f overflowed): keep
            // the probe's own step, and let the step control shrink it.
            h
        }
    }
}
