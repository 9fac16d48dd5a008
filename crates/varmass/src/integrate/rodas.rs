//! RODAS, Hairer & Wanner's Rosenbrock method of order 4(3) (HNW II, VI.4
//! and the code `rodas.f`, METH = 1): six stages, stiffly accurate and
//! L-stable, an embedded 3rd-order solution for the error estimate and a
//! 3rd-order dense output (theory §10, (V.77)–(V.80), (V.82)).
//!
//! The stages are those of `rodas.f`, in the transformed variables
//! u_i = Σ_j γ_ij k_j that need no product with J:
//!
//! (1/(hγ) I − J) u_i = f(t + c_i h, y + Σ_{j<i} a_ij u_j) + Σ_{j<i} (c_ij/h) u_j + γ_i h ∂f/∂t,
//!
//! y_new = y + Σ_{j<6} a_6j u_j + u_6 (the sixth stage's argument plus u_6,
//! since the method is stiffly accurate), and u_6 itself is the difference
//! of the two solutions, the error estimate (V.78). J = ∂f/∂y and ∂f/∂t are
//! forward differences at the step's start (V.79), kept when a step is
//! rejected (only W is factored again for the new h).
//!
//! Components the system declares constant
//! ([`OdeSystem::constant_component`]) have f_i ≡ 0, a zero row of J and so
//! zero increments u_i; their columns of J multiply only those zeros. The
//! Jacobian and W are therefore formed over the other components only, and
//! cost one evaluation per such component ((V.79); the flight under a
//! canopy has 6 of 14).
//!
//! Slots of [`Work::k`]: 0 = f(t, y), 1..=6 = u_1..u_6, 7 = ∂f/∂t, 8 = the
//! stage's f, 9 = f(t + h, y_new) after an accepted step.

use super::linear::{lu_factor, lu_solve};
use super::stages::{Dense, Work};
use super::state::State;
use super::system::OdeSystem;

/// The slot of [`Work::k`] holding f(t + h, y_new) after an accepted step.
pub(crate) const DERIVATIVE_SLOT: usize = 9;
/// The slot of ∂f/∂t.
const TIME_DERIVATIVE: usize = 7;
/// The slot of the stage's f.
const STAGE_F: usize = 8;

/// γ, the diagonal of the method.
pub(crate) const GAMMA: f64 = 0.25;
/// The nodes c_i: stage i is evaluated at t + c_i h.
const NODES: [f64; 6] = [0.0, 0.386, 0.21, 0.63, 1.0, 1.0];
/// γ_i = Σ_j γ_ij, the weights of h ∂f/∂t (`rodas.f`'s D1..D4; 0 for the
/// last two stages).
const TIME_WEIGHTS: [f64; 6] = [0.25, -0.1043, 0.1035, -0.03620000000000023, 0.0, 0.0];
/// a_ij of the stage arguments (`rodas.f`'s A21..A54; a_6j = a_5j for j < 5
/// and a_65 = 1).
const A: [[f64; 5]; 6] = [
    [0.0; 5],
    [1.544, 0.0, 0.0, 0.0, 0.0],
    [0.9466785280815826, 0.2557011698983284, 0.0, 0.0, 0.0],
    [
        3.314825187068521,
        2.896124015972201,
        0.9986419139977817,
        0.0,
        0.0,
    ],
    [
        1.221224509226641,
        6.019134481288629,
        12.53708332932087,
        -0.687886036105895,
        0.0,
    ],
    [
        1.221224509226641,
        6.019134481288629,
        12.53708332932087,
        -0.687886036105895,
        1.0,
    ],
];
/// c_ij of the stage equations, divided by h in use (`rodas.f`'s C21..C65).
const C: [[f64; 5]; 6] = [
    [0.0; 5],
    [-5.6688, 0.0, 0.0, 0.0, 0.0],
    [-2.430093356833875, -0.2063599157091915, 0.0, 0.0, 0.0],
    [
        -0.1073529058151375,
        -9.594562251023355,
        -20.47028614809616,
        0.0,
        0.0,
    ],
    [
        7.496443313967647,
        -10.24680431464352,
        -33.99990352819905,
        11.7089089320616,
        0.0,
    ],
    [
        8.083246795921522,
        -7.981132988064893,
        -31.52159432874371,
        16.31930543123136,
        -6.058818238834054,
    ],
];
/// The dense output's two rows over u_1..u_5 (`rodas.f`'s D21..D35), (V.80).
const DENSE: [[f64; 5]; 2] = [
    [
        10.12623508344586,
        -7.487995877610167,
        -34.80091861555747,
        -7.992771707568823,
        1.025137723295662,
    ],
    [
        -0.6762803392801253,
        6.087714651680015,
        16.43084320892478,
        24.76722511418386,
        -6.594389125716872,
    ],
];

/// The Jacobian, W's factors and the scratch of one solver's RODAS steps,
/// allocated once for a state dimension and reused by later solves.
#[derive(Debug, Clone)]
pub(crate) struct RodasWork {
    /// The state's dimension these buffers are for.
    dim: usize,
    /// The components J covers (those not declared constant), in order.
    active: Vec<usize>,
    /// J over `active` × `active`, row-major.
    jacobian: Vec<f64>,
    /// W = 1/(hγ) − J over the same, factored.
    factors: Vec<f64>,
    pivots: Vec<usize>,
    /// A right-hand side over `active`.
    right: Vec<f64>,
    /// The step W is factored for (0: none).
    factored_step: f64,
}

impl RodasWork {
    /// Buffers for states of `dim` components.
    pub fn new(dim: usize) -> Self {
        Self {
            dim,
            active: Vec::with_capacity(dim),
            jacobian: vec![0.0; dim * dim],
            factors: vec![0.0; dim * dim],
            pivots: vec![0; dim],
            right: vec![0.0; dim],
            factored_step: 0.0,
        }
    }

    /// The dimension the buffers are for.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Readies the buffers for a solve starting at `y`: the components the
    /// Jacobian covers. No allocation (the capacity is `dim`).
    pub fn prepare<Sys: OdeSystem>(&mut self, sys: &Sys, y: &Sys::State) {
        self.active.clear();
        self.active
            .extend((0..y.dim()).filter(|&i| !sys.constant_component(y, i)));
        self.factored_step = 0.0;
    }

    /// The evaluations one Jacobian costs: one per covered component and
    /// one for ∂f/∂t (V.79).
    pub fn jacobian_cost(&self) -> u64 {
        self.active.len() as u64 + 1
    }

    /// J and ∂f/∂t at (t, y) by forward differences, with k[0] = f(t, y)
    /// (V.79): component j moved by δ_j = √ε max(|y_j|, atol_j / rtol_j),
    /// relative to the component's own size down to the scale its
    /// tolerance resolves (`rodas.f`'s √(ε max(10⁻⁵, |y_j|)) moves a
    /// component of 1e-13, Robertson's y₂, by 5e-11 and spoils J), t by
    /// √(ε max(10⁻⁵, |t|)) in the direction `direction`; each divided by
    /// the step the rounding actually made.
    /// [`jacobian_cost`](Self::jacobian_cost) evaluations.
    pub fn jacobian<Sys: OdeSystem>(
        &mut self,
        sys: &mut Sys,
        w: &mut Work<Sys::State>,
        t: f64,
        y: &Sys::State,
        direction: f64,
    ) {
        let m = self.active.len();
        w.y_stage.assign_from(y);
        for (column, &j) in self.active.iter().enumerate() {
            let yj = y.as_slice()[j];
            let scale = yj.abs().max(w.atol.as_slice()[j] / w.rtol.as_slice()[j]);
            let moved = yj + f64::EPSILON.sqrt() * scale;
            w.y_stage.as_mut_slice()[j] = moved;
            let delta = moved - yj;
            sys.rhs(t, &w.y_stage, &mut w.k[STAGE_F]);
            w.y_stage.as_mut_slice()[j] = yj;
            let (f0, f1) = (w.k[0].as_slice(), w.k[STAGE_F].as_slice());
            for (row, &i) in self.active.iter().enumerate() {
                self.jacobian[row * m + column] = (f1[i] - f0[i]) / delta;
            }
        }
        let t1 = t + direction * (f64::EPSILON * t.abs().max(1e-5)).sqrt();
        let dt = t1 - t;
        sys.rhs(t1, y, &mut w.k[STAGE_F]);
        for i in 0..y.dim() {
            let rate = (w.k[STAGE_F].as_slice()[i] - w.k[0].as_slice()[i]) / dt;
            w.k[TIME_DERIVATIVE].as_mut_slice()[i] = rate;
        }
        self.factored_step = 0.0;
    }

    /// Factors W = 1/(hγ) I − J for the step h (V.77), unless it already
    /// is. False when W is singular to working precision.
    fn factor(&mut self, h: f64) -> bool {
        if self.factored_step == h {
            return true;
        }
        let m = self.active.len();
        let diagonal = 1.0 / (h * GAMMA);
        for (w, j) in self.factors[..m * m].iter_mut().zip(&self.jacobian) {
            *w = -j;
        }
        for i in 0..m {
            self.factors[i * m + i] += diagonal;
        }
        if lu_factor(&mut self.factors, m, &mut self.pivots) {
            self.factored_step = h;
            true
        } else {
            self.factored_step = 0.0;
            false
        }
    }

    /// Solves W u = `right` over the covered components and writes u into
    /// `out`, zero in the constant ones.
    fn solve_into<S: State>(&mut self, out: &mut S) {
        let m = self.active.len();
        lu_solve(&self.factors, m, &self.pivots, &mut self.right);
        let out = out.as_mut_slice();
        out.fill(0.0);
        for (p, &i) in self.active.iter().enumerate() {
            out[i] = self.right[p];
        }
    }
}

/// One RODAS trial step from (t, y) with k[0] = f(t, y) and the Jacobian
/// of (t, y) in `r`: writes y_new and returns Hairer's error norm
/// √(Σ (u_6,i / sk_i)² / n), sk_i = atol_i + rtol_i max(|y_i|, |y_new,i|)
/// (V.78) (0 when `with_error` is false), or `None` when W is singular.
/// 5 evaluations.
pub(crate) fn rodas_step<Sys: OdeSystem>(
    sys: &mut Sys,
    w: &mut Work<Sys::State>,
    r: &mut RodasWork,
    t: f64,
    y: &Sys::State,
    h: f64,
    with_error: bool,
) -> Option<f64> {
    if !r.factor(h) {
        return None;
    }
    let inverse_h = 1.0 / h;
    for stage in 0..6 {
        if stage > 0 {
            // The stage's argument y + Σ a_ij u_j, and f there.
            let ys = w.y_stage.as_mut_slice();
            ys.copy_from_slice(y.as_slice());
            for (j, &a) in A[stage][..stage].iter().enumerate() {
                for (s, u) in ys.iter_mut().zip(w.k[1 + j].as_slice()) {
                    *s += a * u;
                }
            }
            sys.rhs(t + NODES[stage] * h, &w.y_stage, &mut w.k[STAGE_F]);
        }
        // f + γ_i h f_t + Σ (c_ij / h) u_j, over the covered components.
        let f = if stage == 0 { &w.k[0] } else { &w.k[STAGE_F] };
        let (f, f_t) = (f.as_slice(), w.k[TIME_DERIVATIVE].as_slice());
        let time_weight = TIME_WEIGHTS[stage] * h;
        for (p, &i) in r.active.iter().enumerate() {
            let mut value = f[i] + time_weight * f_t[i];
            for (j, &c) in C[stage][..stage].iter().enumerate() {
                value += c * inverse_h * w.k[1 + j].as_slice()[i];
            }
            r.right[p] = value;
        }
        r.solve_into(&mut w.k[1 + stage]);
    }
    // Stiffly accurate: y_new is the last stage's argument plus u_6.
    for ((out, s), u) in w
        .y_new
        .as_mut_slice()
        .iter_mut()
        .zip(w.y_stage.as_slice())
        .zip(w.k[6].as_slice())
    {
        *out = s + u;
    }
    if !with_error || y.dim() == 0 {
        return Some(0.0);
    }
    let (y0, y1, e) = (y.as_slice(), w.y_new.as_slice(), w.k[6].as_slice());
    let (rtol, atol) = (w.rtol.as_slice(), w.atol.as_slice());
    let mut sum = 0.0;
    for i in 0..y0.len() {
        let sk = atol[i] + rtol[i] * y0[i].abs().max(y1[i].abs());
        sum += (e[i] / sk) * (e[i] / sk);
    }
    Some((sum / y0.len() as f64).sqrt())
}

/// RODAS's 3rd-order dense output of the accepted step (V.80):
/// y(t_old + s h) = y_old + s (y_new − y_old) + s (1 − s) (d_1 + s d_2),
/// d_r = Σ_j DENSE[r][j] u_j, in [`Dense`]'s nested form with 3
/// coefficients. No evaluation.
pub(crate) fn rodas_dense<S: State>(w: &Work<S>, dense: &mut Dense<S>) {
    let n = dense.y_old.dim();
    let [c0, c1, c2, ..] = &mut dense.coefficients;
    let (y0, y1) = (dense.y_old.as_slice(), &w.y_new.as_slice()[..n]);
    let (c0, c1, c2) = (
        &mut c0.as_mut_slice()[..n],
        &mut c1.as_mut_slice()[..n],
        &mut c2.as_mut_slice()[..n],
    );
    for i in 0..n {
        c0[i] = y1[i] - y0[i];
        let (mut d1, mut d2) = (0.0, 0.0);
        for (j, (&first, &second)) in DENSE[0].iter().zip(&DENSE[1]).enumerate() {
            let u = w.k[1 + j].as_slice()[i];
            d1 += first * u;
            d2 += second * u;
        }
        c1[i] = d1;
        c2[i] = d2;
    }
    dense.count = 3;
}
