//! DOPRI5 (Dormand & Prince's 5(4) pair with its 4th-order dense output,
//! HNW I §II.5) and the classical RK4 step, on the [`Work`] block of
//! `stages.rs`.

use super::{combine, Dense, Work};
use crate::integrate::state::State;
use crate::integrate::system::OdeSystem;

// Dormand–Prince 5(4) tableau (HNW I, Table II.5.2).
const P5_C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const P5_A21: f64 = 0.2;
const P5_A31: f64 = 3.0 / 40.0;
const P5_A32: f64 = 9.0 / 40.0;
const P5_A41: f64 = 44.0 / 45.0;
const P5_A42: f64 = -56.0 / 15.0;
const P5_A43: f64 = 32.0 / 9.0;
const P5_A51: f64 = 19372.0 / 6561.0;
const P5_A52: f64 = -25360.0 / 2187.0;
const P5_A53: f64 = 64448.0 / 6561.0;
const P5_A54: f64 = -212.0 / 729.0;
const P5_A61: f64 = 9017.0 / 3168.0;
const P5_A62: f64 = -355.0 / 33.0;
const P5_A63: f64 = 46732.0 / 5247.0;
const P5_A64: f64 = 49.0 / 176.0;
const P5_A65: f64 = -5103.0 / 18656.0;
const P5_B: [f64; 6] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
];
/// b - b̂ for the 4th-order error estimate (index 6 is the FSAL stage).
const P5_E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];
/// Shampine's dense-output coefficients as in Hairer's `dopri5.f` (D1..D7).
const P5_D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// One DOPRI5 trial step with k[0] = f(t, y): writes y_new and k[6] =
/// f(t + h, y_new) (FSAL) and returns Hairer's error norm. 6 evaluations.
pub(crate) fn dopri5_step<Sys: OdeSystem>(
    sys: &mut Sys,
    w: &mut Work<Sys::State>,
    t: f64,
    y: &Sys::State,
    h: f64,
    with_error: bool,
) -> f64 {
    combine(&mut w.y_stage, y, h, [(P5_A21, &w.k[0])]);
    sys.rhs(t + P5_C[1] * h, &w.y_stage, &mut w.k[1]);
    combine(&mut w.y_stage, y, h, [(P5_A31, &w.k[0]), (P5_A32, &w.k[1])]);
    sys.rhs(t + P5_C[2] * h, &w.y_stage, &mut w.k[2]);
    combine(
        &mut w.y_stage,
        y,
        h,
        [(P5_A41, &w.k[0]), (P5_A42, &w.k[1]), (P5_A43, &w.k[2])],
    );
    sys.rhs(t + P5_C[3] * h, &w.y_stage, &mut w.k[3]);
    combine(
        &mut w.y_stage,
        y,
        h,
        [
            (P5_A51, &w.k[0]),
            (P5_A52, &w.k[1]),
            (P5_A53, &w.k[2]),
            (P5_A54, &w.k[3]),
        ],
    );
    sys.rhs(t + P5_C[4] * h, &w.y_stage, &mut w.k[4]);
    combine(
        &mut w.y_stage,
        y,
        h,
        [
            (P5_A61, &w.k[0]),
            (P5_A62, &w.k[1]),
            (P5_A63, &w.k[2]),
            (P5_A64, &w.k[3]),
            (P5_A65, &w.k[4]),
        ],
    );
    sys.rhs(t + P5_C[5] * h, &w.y_stage, &mut w.k[5]);
    combine(
        &mut w.y_new,
        y,
        h,
        [
            (P5_B[0], &w.k[0]),
            (P5_B[2], &w.k[2]),
            (P5_B[3], &w.k[3]),
            (P5_B[4], &w.k[4]),
            (P5_B[5], &w.k[5]),
        ],
    );
    sys.rhs(t + h, &w.y_new, &mut w.k[6]);
    if !with_error || y.dim() == 0 {
        return 0.0;
    }
    let (y0, y1) = (y.as_slice(), w.y_new.as_slice());
    let (rtol, atol) = (w.rtol.as_slice(), w.atol.as_slice());
    let n = y0.len();
    let k = &w.k;
    let mut err = 0.0;
    for i in 0..n {
        let sk = atol[i] + rtol[i] * y0[i].abs().max(y1[i].abs());
        let e = h
            * (P5_E[0] * k[0].as_slice()[i]
                + P5_E[2] * k[2].as_slice()[i]
                + P5_E[3] * k[3].as_slice()[i]
                + P5_E[4] * k[4].as_slice()[i]
                + P5_E[5] * k[5].as_slice()[i]
                + P5_E[6] * k[6].as_slice()[i]);
        err += (e / sk) * (e / sk);
    }
    (err / n as f64).sqrt()
}

/// One classical RK4 step with k[0] = f(t, y): writes y_new. 3 evaluations
/// (the 4th, f at the new point, is the caller's FSAL evaluation into k[4]).
pub(crate) fn rk4_step<Sys: OdeSystem>(
    sys: &mut Sys,
    w: &mut Work<Sys::State>,
    t: f64,
    y: &Sys::State,
    h: f64,
) {
    combine(&mut w.y_stage, y, h, [(0.5, &w.k[0])]);
    sys.rhs(t + 0.5 * h, &w.y_stage, &mut w.k[1]);
    combine(&mut w.y_stage, y, h, [(0.5, &w.k[1])]);
    sys.rhs(t + 0.5 * h, &w.y_stage, &mut w.k[2]);
    combine(&mut w.y_stage, y, h, [(1.0, &w.k[2])]);
    sys.rhs(t + h, &w.y_stage, &mut w.k[3]);
    let sixth = 1.0 / 6.0;
    combine(
        &mut w.y_new,
        y,
        h,
        [
            (sixth, &w.k[0]),
            (2.0 * sixth, &w.k[1]),
            (2.0 * sixth, &w.k[2]),
            (sixth, &w.k[3]),
        ],
    );
}

/// Builds DOPRI5's 4th-order dense output (k[6] = f(t + h, y_new)). No evaluation.
pub(crate) fn dopri5_dense<S: State>(w: &Work<S>, dense: &mut Dense<S>) {
    dense.set_hermite(&w.y_new, &w.k[0], &w.k[6]);
    let h = dense.h;
    let k = &w.k;
    for i in 0..dense.y_old.dim() {
        dense.coefficients[3].as_mut_slice()[i] = h
            * (P5_D[0] * k[0].as_slice()[i]
                + P5_D[2] * k[2].as_slice()[i]
                + P5_D[3] * k[3].as_slice()[i]
                + P5_D[4] * k[4].as_slice()[i]
                + P5_D[5] * k[5].as_slice()[i]
                + P5_D[6] * k[6].as_slice()[i]);
    }
    dense.count = 4;
}
