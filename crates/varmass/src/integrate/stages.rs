//! The Runge–Kutta steps themselves: stage evaluations, error norms and the
//! coefficients of the continuous extensions, for DOP853, DOPRI5 and RK4.
//!
//! Every function works on a [`Work`] block allocated once per solver; the
//! stage combinations skip the zero coefficients of each tableau, as Hairer's
//! codes do.

use super::dop853_coefficients as d8;
use super::state::{lanes_of, State};
use super::system::OdeSystem;

mod dopri5;
pub(crate) use dopri5::{dopri5_dense, dopri5_step, rk4_step};

/// Stage derivatives and scratch states of one solver.
#[derive(Debug, Clone)]
pub(crate) struct Work<S> {
    /// Stage derivatives. DOP853 uses 0..12 for the step (12 = f at the new
    /// point) and 13..16 for the dense output; DOPRI5 uses 0..7 (6 = f at
    /// the new point); RK4 uses 0..5 (4 = f at the new point).
    pub k: [S; 16],
    /// The stage argument.
    pub y_stage: S,
    /// The proposed new state.
    pub y_new: S,
    /// Per-component relative and absolute tolerances.
    pub rtol: S,
    pub atol: S,
}

impl<S: State> Work<S> {
    pub fn new(template: S) -> Self {
        Self {
            k: [template; 16],
            y_stage: template,
            y_new: template,
            rtol: template,
            atol: template,
        }
    }
}

/// out = y + h · Σ c_j k_j over the given terms.
#[inline(always)]
fn combine<S: State, const M: usize>(out: &mut S, y: &S, h: f64, terms: [(f64, &S); M]) {
    if combine_lanes::<S, M, 4>(out, y, h, &terms)
        || combine_lanes::<S, M, 8>(out, y, h, &terms)
        || combine_lanes::<S, M, 16>(out, y, h, &terms)
    {
        return;
    }
    let y = y.as_slice();
    let n = y.len();
    let out = &mut out.as_mut_slice()[..n];
    // Slices of exactly n, so that the loop below needs no bounds checks.
    let coefficients: [f64; M] = terms.map(|(c, _)| c);
    let stages: [&[f64]; M] = terms.map(|(_, k)| &k.as_slice()[..n]);
    // The last term is the newest stage, the one the others wait for: keep
    // it off the sum of the older ones, so that one multiply and one add
    // (not two of each) stand between it and the next stage.
    let h_last = h * coefficients[M - 1];
    for i in 0..n {
        let mut acc = 0.0;
        for m in 0..M - 1 {
            acc += coefficients[m] * stages[m][i];
        }
        out[i] = (y[i] + h * acc) + h_last * stages[M - 1][i];
    }
}

/// [`combine`] over the first `L` storage values, a loop the compiler
/// unrolls and vectorises, when the states fit in them (a [`DynState`] of
/// at most `L` components; never an array). The used components get the
/// same operations in the same order as in [`combine`]'s loop; the padding
/// gets zeros. Returns false, having done nothing, when they do not fit.
///
/// [`DynState`]: super::state::DynState
#[inline(always)]
fn combine_lanes<S: State, const M: usize, const L: usize>(
    out: &mut S,
    y: &S,
    h: f64,
    terms: &[(f64, &S); M],
) -> bool {
    if out.dim() != y.dim() {
        return false;
    }
    let mut states = [y; M];
    for (state, (_, k)) in states.iter_mut().zip(terms) {
        *state = k;
    }
    let Some((y, stages)) = lanes_of::<S, M, L>(y, states) else {
        return false;
    };
    let Some(out) = out.padded_mut::<L>() else {
        return false;
    };
    let h_last = h * terms[M - 1].0;
    let mut acc = [0.0; L];
    for m in 0..M - 1 {
        let c = terms[m].0;
        for i in 0..L {
            acc[i] += c * stages[m][i];
        }
    }
    for i in 0..L {
        out[i] = (y[i] + h * acc[i]) + h_last * stages[M - 1][i];
    }
    true
}

/// Evaluates stage `s` of DOP853 from the earlier stages listed in `terms`.
macro_rules! stage8 {
    ($sys:expr, $w:expr, $t:expr, $y:expr, $h:expr, $s:literal; $($j:literal),+) => {{
        combine(&mut $w.y_stage, $y, $h, [$((d8::A[$s][$j], &$w.k[$j])),+]);
        $sys.rhs($t + d8::C[$s] * $h, &$w.y_stage, &mut $w.k[$s]);
    }};
}

/// One DOP853 trial step from (t, y) with k[0] = f(t, y): writes y_new and
/// returns Hairer's error norm (0 when `with_error` is false). 11 evaluations.
pub(crate) fn dop853_step<Sys: OdeSystem>(
    sys: &mut Sys,
    w: &mut Work<Sys::State>,
    t: f64,
    y: &Sys::State,
    h: f64,
    with_error: bool,
) -> f64 {
    stage8!(sys, w, t, y, h, 1; 0);
    stage8!(sys, w, t, y, h, 2; 0, 1);
    stage8!(sys, w, t, y, h, 3; 0, 2);
    stage8!(sys, w, t, y, h, 4; 0, 2, 3);
    stage8!(sys, w, t, y, h, 5; 0, 3, 4);
    stage8!(sys, w, t, y, h, 6; 0, 3, 4, 5);
    stage8!(sys, w, t, y, h, 7; 0, 3, 4, 5, 6);
    stage8!(sys, w, t, y, h, 8; 0, 3, 4, 5, 6, 7);
    stage8!(sys, w, t, y, h, 9; 0, 3, 4, 5, 6, 7, 8);
    stage8!(sys, w, t, y, h, 10; 0, 3, 4, 5, 6, 7, 8, 9);
    stage8!(sys, w, t, y, h, 11; 0, 3, 4, 5, 6, 7, 8, 9, 10);
    let k = &w.k;
    combine(
        &mut w.y_new,
        y,
        h,
        [
            (d8::B[0], &k[0]),
            (d8::B[5], &k[5]),
            (d8::B[6], &k[6]),
            (d8::B[7], &k[7]),
            (d8::B[8], &k[8]),
            (d8::B[9], &k[9]),
            (d8::B[10], &k[10]),
            (d8::B[11], &k[11]),
        ],
    );
    if !with_error || y.dim() == 0 {
        // (An empty state has nothing to err in.)
        return 0.0;
    }
    // Hairer's combined 5th/3rd-order estimate:
    // err = |h| Σ(e5/sk)² / sqrt(n (Σ(e5/sk)² + 0.01 Σ(e3/sk)²)).
    let n = y.dim();
    let (err5, err3) = match dop853_error_lanes::<_, 4>(w, y)
        .or_else(|| dop853_error_lanes::<_, 8>(w, y))
        .or_else(|| dop853_error_lanes::<_, 16>(w, y))
    {
        Some(sums) => sums,
        None => dop853_error_sums(w, y),
    };
    let mut deno = err5 + 0.01 * err3;
    if deno <= 0.0 {
        deno = 1.0;
    }
    let err = h.abs() * err5 * (1.0 / (n as f64 * deno)).sqrt();
    if err.is_finite() {
        err
    } else {
        dop853_error_off_scale(w, y, h, err5, deno)
    }
}

/// DOP853's error norm where Hairer's formula is not finite though the
/// stages may be: `err5` and `deno` = Σ(e5/sk)² + 0.01 Σ(e3/sk)² as the
/// formula had them.
/// - A sum overflowed (a derivative so large against the tolerance that
///   (e5 / sk)² does, though h e5 / sk may be small): the same norm with h
///   inside the squares.
/// - 1 / (n deno) overflowed (errors far below the tolerance, as for
///   x' = 1 near t = 1e147): Hairer's form would reject an exact step as
///   infinitely wrong; the same quotient, divided instead (finite, since
///   err5 <= deno).
///
/// Off the hot path: one test of the formula's result costs the step.
#[cold]
#[inline(never)]
fn dop853_error_off_scale<S: State>(w: &Work<S>, y: &S, h: f64, err5: f64, deno: f64) -> f64 {
    if !deno.is_finite() {
        return dop853_error_with_step(w, y, h);
    }
    h.abs() * (err5 / (y.dim() as f64 * deno).sqrt())
}

/// DOP853's err = |h| E5 / sqrt(n (E5 + 0.01 E3)) as E5' / sqrt(n (E5' +
/// 0.01 E3')) with the sums E' = h² E of the squares of h e / sk (the same
/// value; the norm is homogeneous in h): finite where a derivative is so
/// large against the tolerance that E overflows but the step's error h e
/// is small.
fn dop853_error_with_step<S: State>(w: &Work<S>, y: &S, h: f64) -> f64 {
    let y0 = y.as_slice();
    let n = y0.len();
    let y1 = &w.y_new.as_slice()[..n];
    let (rtol, atol) = (&w.rtol.as_slice()[..n], &w.atol.as_slice()[..n]);
    let mut err5 = 0.0;
    let mut err3 = 0.0;
    for i in 0..n {
        let sk = atol[i] + rtol[i] * y0[i].abs().max(y1[i].abs());
        let mut e5 = 0.0;
        let mut e3 = 0.0;
        for &j in &ERROR_STAGES {
            let kj = w.k[j].as_slice()[i];
            e5 += d8::E5[j] * kj;
            e3 += d8::E3[j] * kj;
        }
        err5 += (h * e5 / sk) * (h * e5 / sk);
        err3 += (h * e3 / sk) * (h * e3 / sk);
    }
    let mut deno = err5 + 0.01 * err3;
    if deno <= 0.0 {
        deno = 1.0;
    }
    err5 / (n as f64 * deno).sqrt()
}

/// The stages DOP853's error estimate combines.
const ERROR_STAGES: [usize; 8] = [0, 5, 6, 7, 8, 9, 10, 11];

/// Σ(e5/sk)² and Σ(e3/sk)² of DOP853's error estimate, over the components
/// of `y`.
#[inline(always)]
fn dop853_error_sums<S: State>(w: &Work<S>, y: &S) -> (f64, f64) {
    let y0 = y.as_slice();
    let n = y0.len();
    let y1 = &w.y_new.as_slice()[..n];
    let (rtol, atol) = (&w.rtol.as_slice()[..n], &w.atol.as_slice()[..n]);
    let mut err5 = 0.0;
    let mut err3 = 0.0;
    let stages: [&[f64]; 8] = ERROR_STAGES.map(|j| &w.k[j].as_slice()[..n]);
    for i in 0..n {
        let sk = atol[i] + rtol[i] * y0[i].abs().max(y1[i].abs());
        let mut e5 = 0.0;
        let mut e3 = 0.0;
        for (m, &j) in ERROR_STAGES.iter().enumerate() {
            let kj = stages[m][i];
            e5 += d8::E5[j] * kj;
            e3 += d8::E3[j] * kj;
        }
        err5 += (e5 / sk) * (e5 / sk);
        err3 += (e3 / sk) * (e3 / sk);
    }
    (err5, err3)
}

/// [`dop853_error_sums`] with the stage combinations e5, e3 over the first
/// `L` storage values when the states fit in them (see `combine_lanes`),
/// the same operations in the same order; the sums run over the used
/// components only (the padding's scale sk is 0). `None` when they do not
/// fit.
#[inline(always)]
fn dop853_error_lanes<S: State, const L: usize>(w: &Work<S>, y: &S) -> Option<(f64, f64)> {
    let k = &w.k;
    let states = ERROR_STAGES.map(|j| &k[j]);
    let (y0, stages) = lanes_of::<S, 8, L>(y, states)?;
    let (_, [y1, rtol, atol]) = lanes_of::<S, 3, L>(y, [&w.y_new, &w.rtol, &w.atol])?;
    let mut e5 = [0.0; L];
    let mut e3 = [0.0; L];
    for (m, &j) in ERROR_STAGES.iter().enumerate() {
        let (c5, c3) = (d8::E5[j], d8::E3[j]);
        for i in 0..L {
            e5[i] += c5 * stages[m][i];
            e3[i] += c3 * stages[m][i];
        }
    }
    let mut err5 = 0.0;
    let mut err3 = 0.0;
    for i in 0..y.dim() {
        let sk = atol[i] + rtol[i] * y0[i].abs().max(y1[i].abs());
        err5 += (e5[i] / sk) * (e5[i] / sk);
        err3 += (e3[i] / sk) * (e3[i] / sk);
    }
    Some((err5, err3))
}

/// The continuous extension of one accepted step:
/// y(t_old + s h) = y_old + s (c0 + (1-s) (c1 + s (c2 + (1-s) (c3 + ...)))),
/// the nested form of Hairer's CONTD8 / CONTD5 (a cubic Hermite with 3
/// coefficients, DOPRI5's quartic with 4, DOP853's 7th degree with 7).
#[derive(Debug, Clone)]
pub(crate) struct Dense<S> {
    pub t_old: f64,
    pub h: f64,
    pub y_old: S,
    pub coefficients: [S; 7],
    pub count: usize,
}

impl<S: State> Dense<S> {
    pub fn new(template: S) -> Self {
        Self {
            t_old: 0.0,
            h: 0.0,
            y_old: template,
            coefficients: [template; 7],
            count: 0,
        }
    }

    /// Writes the interpolated state at time `t` into `out`.
    #[inline]
    pub fn eval(&self, t: f64, out: &mut S) {
        let s = (t - self.t_old) / self.h;
        let s1 = 1.0 - s;
        // Fixed lengths for a short `DynState`: see `combine_lanes`.
        let done = match self.count {
            3 => {
                self.eval_lanes::<3, 4>(s, s1, out)
                    || self.eval_lanes::<3, 8>(s, s1, out)
                    || self.eval_lanes::<3, 16>(s, s1, out)
            }
            4 => {
                self.eval_lanes::<4, 4>(s, s1, out)
                    || self.eval_lanes::<4, 8>(s, s1, out)
                    || self.eval_lanes::<4, 16>(s, s1, out)
            }
            7 => {
                self.eval_lanes::<7, 4>(s, s1, out)
                    || self.eval_lanes::<7, 8>(s, s1, out)
                    || self.eval_lanes::<7, 16>(s, s1, out)
            }
            _ => false,
        };
        if done {
            return;
        }
        // The number of coefficients as a constant, so that the nested
        // product unrolls (for an array, whole).
        match self.count {
            0 => self.eval_counted::<0>(s, s1, out),
            3 => self.eval_counted::<3>(s, s1, out),
            4 => self.eval_counted::<4>(s, s1, out),
            _ => self.eval_counted::<7>(s, s1, out),
        }
    }

    /// [`eval`](Self::eval) with `C` coefficients, over the components.
    #[inline(always)]
    fn eval_counted<const C: usize>(&self, s: f64, s1: f64, out: &mut S) {
        let y_old = self.y_old.as_slice();
        let n = y_old.len();
        let out = &mut out.as_mut_slice()[..n];
        let coefficients: [&[f64]; C] =
            std::array::from_fn(|j| &self.coefficients[j].as_slice()[..n]);
        for (i, o) in out.iter_mut().enumerate() {
            let mut acc = 0.0;
            for j in (0..C).rev() {
                acc += coefficients[j][i];
                acc *= if j % 2 == 0 { s } else { s1 };
            }
            *o = y_old[i] + acc;
        }
    }

    /// [`eval`](Self::eval) with `C` coefficients over the first `L` storage
    /// values, when the states fit in them; the same operations in the same
    /// order for the used components, zeros for the padding. Returns false,
    /// having done nothing, when they do not fit.
    #[inline(always)]
    fn eval_lanes<const C: usize, const L: usize>(&self, s: f64, s1: f64, out: &mut S) -> bool {
        let mut states = [&self.y_old; C];
        for (state, c) in states.iter_mut().zip(&self.coefficients) {
            *state = c;
        }
        if out.dim() != self.y_old.dim() {
            return false;
        }
        let Some((y_old, coefficients)) = lanes_of::<S, C, L>(&self.y_old, states) else {
            return false;
        };
        let Some(out) = out.padded_mut::<L>() else {
            return false;
        };
        let mut acc = [0.0; L];
        for j in (0..C).rev() {
            let factor = if j % 2 == 0 { s } else { s1 };
            for i in 0..L {
                acc[i] += coefficients[j][i];
                acc[i] *= factor;
            }
        }
        for i in 0..L {
            out[i] = y_old[i] + acc[i];
        }
        true
    }

    /// Sets the first three (cubic Hermite) coefficients of the step from
    /// `y_old` (already in place, as are `t_old` and `h`) to `y_new` from the
    /// end values and slopes.
    fn set_hermite(&mut self, y_new: &S, f_old: &S, f_new: &S) {
        let h = self.h;
        let n = self.y_old.dim();
        let (y0, y1) = (self.y_old.as_slice(), &y_new.as_slice()[..n]);
        let (f0, f1) = (&f_old.as_slice()[..n], &f_new.as_slice()[..n]);
        let [c0, c1, c2, ..] = &mut self.coefficients;
        let (c0, c1, c2) = (
            &mut c0.as_mut_slice()[..n],
            &mut c1.as_mut_slice()[..n],
            &mut c2.as_mut_slice()[..n],
        );
        for i in 0..n {
            let dy = y1[i] - y0[i];
            let bspl = h * f0[i] - dy;
            c0[i] = dy;
            c1[i] = bspl;
            c2[i] = dy - h * f1[i] - bspl;
        }
        self.count = 3;
    }
}

/// Builds DOP853's 7th-order dense output of the accepted step (t_old,
/// y_old) -> (t_old + h, y_new) of `dense`, with k[12] = f(t_old + h,
/// y_new). 3 evaluations.
pub(crate) fn dop853_dense<Sys: OdeSystem>(
    sys: &mut Sys,
    w: &mut Work<Sys::State>,
    dense: &mut Dense<Sys::State>,
) {
    let (t, h, y) = (dense.t_old, dense.h, &dense.y_old);
    stage8!(sys, w, t, y, h, 13; 0, 6, 7, 8, 9, 10, 11, 12);
    stage8!(sys, w, t, y, h, 14; 0, 5, 6, 7, 10, 11, 12, 13);
    stage8!(sys, w, t, y, h, 15; 0, 5, 6, 7, 8, 12, 13, 14);
    dense.set_hermite(&w.y_new, &w.k[0], &w.k[12]);
    const IDX: [usize; 12] = [0, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15];
    let n = dense.y_old.dim();
    for r in 0..4 {
        let out = &mut dense.coefficients[3 + r];
        if dop853_dense_row::<_, 4>(&w.k, r, h, out)
            || dop853_dense_row::<_, 8>(&w.k, r, h, out)
            || dop853_dense_row::<_, 16>(&w.k, r, h, out)
        {
            continue;
        }
        for i in 0..n {
            let mut acc = 0.0;
            for &j in IDX.iter() {
                acc += d8::D[r][j] * w.k[j].as_slice()[i];
            }
            out.as_mut_slice()[i] = h * acc;
        }
    }
    dense.count = 7;
}

/// Row `r` of DOP853's dense coefficients 3..7, h Σ D[r][j] k_j, over the
/// first `L` storage values when the states fit in them (see
/// `combine_lanes`); false, having done nothing, otherwise.
#[inline(always)]
fn dop853_dense_row<S: State, const L: usize>(k: &[S; 16], r: usize, h: f64, out: &mut S) -> bool {
    const IDX: [usize; 12] = [0, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15];
    let states = IDX.map(|j| &k[j]);
    if out.dim() != k[0].dim() {
        return false;
    }
    let Some((_, stages)) = lanes_of::<S, 12, L>(&k[0], states) else {
        return false;
    };
    let Some(out) = out.padded_mut::<L>() else {
        return false;
    };
    let mut acc = [0.0; L];
    for (m, &j) in IDX.iter().enumerate() {
        let c = d8::D[r][j];
        for i in 0..L {
            acc[i] += c * stages[m][i];
        }
    }
    for i in 0..L {
        out[i] = h * acc[i];
    }
    true
}

/// Builds the cubic Hermite dense output of an RK4 step (k[4] = f(t + h, y_new)).
pub(crate) fn hermite_dense<S: State>(w: &Work<S>, dense: &mut Dense<S>) {
    dense.set_hermite(&w.y_new, &w.k[0], &w.k[4]);
}

#[cfg(test)]
mod tests;
