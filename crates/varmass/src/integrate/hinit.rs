//! Hairer's automatic choice of the first step (HINIT), kept finite where
//! its sums of squares would overflow, and raised above the round-off of
//! the start time.

use super::solver::{Run, Solver};
use super::state::State;
use super::system::OdeSystem;

/// The first step is at least this many units of round-off of |t0|
/// (SUNDIALS CVODE's `cvHin` bounds its first step below by
/// 100 · uround · |t|, its HLB_FACTOR = 100): a step the round-off test
/// (0.1 |h| ≤ ε |t|) would refuse at once cannot start a solve.
const ROUND_OFF_FLOOR: f64 = 100.0 * f64::EPSILON;

impl<S: State> Solver<S> {
    /// Hairer's HINIT (HNW I, II.4): a first step from the sizes of y, f and
    /// an estimate of the second derivative. One evaluation.
    ///
    /// Where the sums of squares of Hairer's norms overflow (a derivative
    /// of 1e301 against a tolerance of 1e-12), the same step is computed
    /// from the norms' logarithms, so that it stays a positive step instead
    /// of 0. The step is at least 100 ε |t| (see [`ROUND_OFF_FLOOR`]).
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
        // ln of the norms where a square overflowed (None: Hairer's sums).
        let logs = (!(dnf.is_finite() && dny.is_finite()))
            .then(|| (ln_norm(f0, y0, atol, rtol), ln_norm(y0, y0, atol, rtol)));
        let mut h = match logs {
            None if dnf <= 1e-10 || dny <= 1e-10 => 1e-6,
            None => (dny / dnf).sqrt() * 0.01,
            // sqrt(1e-10) = 1e-5.
            Some((ln_nf, ln_ny)) if ln_nf <= 1e-5f64.ln() || ln_ny <= 1e-5f64.ln() => 1e-6,
            Some((ln_nf, ln_ny)) => (ln_ny - ln_nf + 0.01f64.ln()).exp(),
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
        // A sum that overflowed (+inf) goes to the logarithms; a NaN stays with
        // Hairer's formula, which ignores it in the max.
        let h1 = if logs.is_none() && der2 != f64::INFINITY {
            let der2 = der2.sqrt() / h;
            let der12 = der2.abs().max(dnf.sqrt());
            if der12 <= 1e-15 {
                (h * 1e-3).max(1e-6)
            } else {
                (0.01 / der12).powf(1.0 / order)
            }
        } else {
            // ln der12 = ln max(‖f1 − f0‖ / h, ‖f0‖), from the logarithms.
            let ln_difference = ln_difference_norm(f1, f0, y0, atol, rtol);
            let ln_nf = logs.map_or_else(|| ln_norm(f0, y0, atol, rtol), |(ln_nf, _)| ln_nf);
            let ln_der12 = (ln_difference - h.ln()).max(ln_nf);
            if ln_der12 <= 1e-15f64.ln() {
                (h * 1e-3).max(1e-6)
            } else {
                ((0.01f64.ln() - ln_der12) / order).exp()
            }
        };
        let h_init = (100.0 * h).min(h1).min(max_step);
        let h_init = if h_init > 0.0 {
            h_init
        } else {
            // f at the Euler probe was infinite (or y, f overflowed): keep
            // the probe's own step, and let the step control shrink it.
            h
        };
        h_init.max(ROUND_OFF_FLOOR * t.abs()).min(max_step)
    }
}

/// ln of Hairer's norm sqrt(Σ (v_i / sk_i)²), sk_i = atol_i + rtol_i |y_i|,
/// computed from the logarithms of the terms so that no square overflows
/// (−∞ for a zero vector).
fn ln_norm(v: &[f64], y: &[f64], atol: &[f64], rtol: &[f64]) -> f64 {
    ln_sum_of_squares(v.len(), |i| {
        v[i].abs().ln() - (atol[i] + rtol[i] * y[i].abs()).ln()
    })
}

/// [`ln_norm`] of a − b.
fn ln_difference_norm(a: &[f64], b: &[f64], y: &[f64], atol: &[f64], rtol: &[f64]) -> f64 {
    ln_sum_of_squares(a.len(), |i| {
        (a[i] - b[i]).abs().ln() - (atol[i] + rtol[i] * y[i].abs()).ln()
    })
}

/// ln sqrt(Σ exp(2 l_i)) of the terms' logarithms l_i = `ln_term(i)`,
/// scaled by the largest (the log-sum-exp).
fn ln_sum_of_squares(n: usize, ln_term: impl Fn(usize) -> f64) -> f64 {
    let largest = (0..n).map(&ln_term).fold(f64::NEG_INFINITY, f64::max);
    if !largest.is_finite() {
        return largest;
    }
    let sum: f64 = (0..n).map(|i| (2.0 * (ln_term(i) - largest)).exp()).sum();
    largest + 0.5 * sum.ln()
}
