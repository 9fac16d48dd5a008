//! Issue 2: the Arenstorf orbit of the restricted three-body problem (Hairer,
//! Nørsett & Wanner, *Solving ODEs I*, eq. (0.1) and Fig. II.0.1), a closed
//! orbit of period T; after one period the state must return to its start.
//! Also prints the work-precision table of DOP853 and DOPRI5 (error at T
//! against right-hand-side evaluations) for tolerances 1e-4 .. 1e-13.
//!
//! Run with `cargo test --release -p varmass --test suite arenstorf -- --nocapture`
//! to see the figures.

use varmass::integrate::{Method, OdeSystem, Options, Solver, Stats};

const MU: f64 = 0.012277471;
// The book's digits, kept as printed.
#[allow(clippy::excessive_precision)]
const PERIOD: f64 = 17.065_216_560_157_962_558_891_720_624_9;
#[allow(clippy::excessive_precision)]
const Y0: [f64; 4] = [0.994, 0.0, 0.0, -2.001_585_106_379_082_522_405_378_622_24];

/// (y1, y2, y1', y2') of the satellite in the rotating frame.
struct Arenstorf;

impl OdeSystem for Arenstorf {
    type State = [f64; 4];
    fn rhs(&mut self, _t: f64, y: &[f64; 4], dydt: &mut [f64; 4]) {
        let mu1 = 1.0 - MU;
        let r1 = ((y[0] + MU).powi(2) + y[1] * y[1]).sqrt();
        let r2 = ((y[0] - mu1).powi(2) + y[1] * y[1]).sqrt();
        let d1 = r1 * r1 * r1;
        let d2 = r2 * r2 * r2;
        dydt[0] = y[2];
        dydt[1] = y[3];
        dydt[2] = y[0] + 2.0 * y[3] - mu1 * (y[0] + MU) / d1 - MU * (y[0] - mu1) / d2;
        dydt[3] = y[1] - 2.0 * y[2] - mu1 * y[1] / d1 - MU * y[1] / d2;
    }
}

/// Largest component of y(T) - y(0), and the solve's statistics.
fn one_period(method: Method, tol: f64) -> (f64, Stats) {
    let mut solver = Solver::new(Options::new(method, tol, tol)).unwrap();
    let out = solver
        .solve(&mut Arenstorf, 0.0, Y0, PERIOD, &mut ())
        .unwrap();
    assert_eq!(out.t, PERIOD);
    let err = out
        .y
        .iter()
        .zip(Y0.iter())
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    (err, out.stats)
}

#[test]
fn arenstorf_orbit_closes_with_dop853_at_1e_12() {
    let (err, stats) = one_period(Method::Dop853, 1e-12);
    eprintln!(
        "Arenstorf, DOP853, rtol = atol = 1e-12: |y(T) - y(0)|_max = {err:.3e}; \
         {} accepted + {} rejected steps, {} RHS evaluations",
        stats.steps_accepted, stats.steps_rejected, stats.rhs_evals
    );
    assert!(err < 1e-6, "the orbit misses its start by {err:e}");
    // One evaluation at the start, one for the initial step, 12 per accepted
    // step and 11 per rejected one: the count the statistics report.
    assert_eq!(
        stats.rhs_evals,
        2 + 12 * stats.steps_accepted + 11 * stats.steps_rejected
    );
}

#[test]
fn arenstorf_work_precision_table() {
    eprintln!("Arenstorf orbit, one period, error = max |y(T) - y(0)|");
    eprintln!("| tol | DOP853 error | DOP853 evals | DOP853 steps (rej.) | DOPRI5 error | DOPRI5 evals | DOPRI5 steps (rej.) |");
    eprintln!("| --- | --- | --- | --- | --- | --- | --- |");
    let mut rows = Vec::new();
    for k in 4..=13 {
        let tol = 10f64.powi(-k);
        let (e8, s8) = one_period(Method::Dop853, tol);
        let (e5, s5) = one_period(Method::Dopri5, tol);
        eprintln!(
            "| 1e-{k} | {e8:.2e} | {} | {} ({}) | {e5:.2e} | {} | {} ({}) |",
            s8.rhs_evals,
            s8.steps_accepted,
            s8.steps_rejected,
            s5.rhs_evals,
            s5.steps_accepted,
            s5.steps_rejected
        );
        rows.push((tol, e8, s8, e5, s5));
    }
    // The error falls as the tolerance tightens: by at least a decade for
    // every two decades of tolerance, down to 1e-12 (at 1e-13 round-off,
    // amplified along the orbit, takes over), from 1e-6 on (looser
    // tolerances are not yet in the asymptotic regime); and the work grows.
    for w in rows.windows(3) {
        let (a, b) = (&w[0], &w[2]);
        assert!(b.2.rhs_evals > a.2.rhs_evals && b.4.rhs_evals > a.4.rhs_evals);
        if a.0 <= 1.001e-6 && b.0 >= 0.999e-12 {
            assert!(b.1 < 0.1 * a.1, "DOP853: {:e} -> {:e}", a.1, b.1);
            assert!(b.3 < 0.1 * a.3, "DOPRI5: {:e} -> {:e}", a.3, b.3);
        }
    }
    // DOP853 is the cheaper of the two from 1e-8 on.
    for row in rows.iter().filter(|r| r.0 <= 1.001e-8) {
        assert!(row.2.rhs_evals < row.4.rhs_evals, "tol {:e}", row.0);
    }
    // No more work than Hairer's own codes (dop853.f and dopri5.f of 1996 /
    // 2005, compiled with gfortran, default settings) spent on this problem:
    // DOP853 4249 evaluations at 1e-12, DOPRI5 12692 at 1e-12.
    let at_1e12 = &rows[8];
    assert!(at_1e12.2.rhs_evals <= 4249, "{}", at_1e12.2.rhs_evals);
    assert!(at_1e12.4.rhs_evals <= 12692, "{}", at_1e12.4.rhs_evals);
}
