//! Issue 2: orders of convergence of the methods with fixed steps, and of
//! their continuous extensions (dense output), on a smooth non-autonomous
//! problem with a known solution.
//!
//! The problem: y' = y cos t, y(0) = 1, whose solution exp(sin t) is entire,
//! so that the leading error term dominates already at large steps; global
//! errors are taken at t = 2. Orders are least-squares slopes of log(error)
//! against log(h) over step ranges where the error lies well above round-off
//! (1e-8 .. 1e-13 for DOP853).

use varmass::integrate::{Method, OdeSystem, Options, Recorder, Solver};

/// y' = y cos t, y(0) = 1: y = exp(sin t) (also RODAS's order test).
pub(crate) struct Smooth;

impl OdeSystem for Smooth {
    type State = [f64; 1];
    fn rhs(&mut self, t: f64, y: &[f64; 1], dydt: &mut [f64; 1]) {
        dydt[0] = y[0] * t.cos();
    }
}

const T_END: f64 = 2.0;

fn exact(t: f64) -> [f64; 1] {
    [t.sin().exp()]
}

fn error(y: &[f64; 1], t: f64) -> f64 {
    (y[0] - exact(t)[0]).abs()
}

/// Least-squares slope of log(e) against log(h).
pub(crate) fn slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0);
    for &(h, e) in points {
        let (x, y) = (h.ln(), e.ln());
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    (n * sxy - sx * sy) / (n * sxx - sx * sx)
}

fn print_table(label: &str, points: &[(f64, f64)]) {
    eprintln!("{label}");
    for (k, &(h, e)) in points.iter().enumerate() {
        let local = if k == 0 {
            String::new()
        } else {
            let (h0, e0) = points[k - 1];
            format!("  order {:.3}", (e0 / e).ln() / (h0 / h).ln())
        };
        eprintln!("  h = {h:.5e}  error = {e:.3e}{local}");
    }
    eprintln!("  least-squares order {:.3}", slope(points));
}

/// Global error at T_END with fixed steps T_END / n.
fn global_errors(method: Method, steps: &[u32]) -> Vec<(f64, f64)> {
    steps
        .iter()
        .map(|&n| {
            let h = T_END / n as f64;
            let mut solver = Solver::new(Options::fixed(method, h)).unwrap();
            let out = solver
                .solve(&mut Smooth, 0.0, exact(0.0), T_END, &mut ())
                .unwrap();
            assert_eq!(out.t, T_END);
            assert_eq!(out.stats.steps_accepted, n as u64);
            (h, error(&out.y, T_END))
        })
        .collect()
}

fn assert_order(label: &str, points: &[(f64, f64)], expected: f64) {
    print_table(label, points);
    let p = slope(points);
    assert!(
        (p - expected).abs() <= 0.3,
        "{label}: order {p:.3}, expected {expected} +- 0.3"
    );
}

#[test]
fn fixed_step_orders_are_8_5_4() {
    assert_order(
        "DOP853, fixed steps, global error at t = 2",
        &global_errors(Method::Dop853, &[4, 6, 8, 12, 16]),
        8.0,
    );
    assert_order(
        "DOPRI5, fixed steps, global error at t = 2",
        &global_errors(Method::Dopri5, &[16, 32, 64, 128]),
        5.0,
    );
    assert_order(
        "RK4, fixed steps, global error at t = 2",
        &global_errors(Method::Rk4, &[8, 16, 32, 64, 128]),
        4.0,
    );
}

/// Local error of the dense output: one fixed step of length h from the
/// exact state at t0, sampled on a grid at fractions `thetas` of the step.
fn local_dense_errors(method: Method, steps: &[f64], thetas: &[f64]) -> Vec<(f64, f64)> {
    let t0 = 0.3;
    steps
        .iter()
        .map(|&h| {
            let mut solver = Solver::new(Options::fixed(method, h)).unwrap();
            let grid: Vec<f64> = thetas.iter().map(|th| t0 + th * h).collect();
            let mut rec = Recorder::on_grid(grid.clone());
            let out = solver
                .solve(&mut Smooth, t0, exact(t0), t0 + h, &mut rec)
                .unwrap();
            assert_eq!(out.stats.steps_accepted, 1);
            assert_eq!(rec.samples.len(), grid.len());
            let e = rec
                .samples
                .iter()
                .map(|(t, y)| error(y, *t))
                .fold(0.0, f64::max);
            (h, e)
        })
        .collect()
}

/// Global error of the dense output over many steps, sampled on a grid at the
/// middle of every step.
fn global_dense_errors(method: Method, steps: &[u32]) -> Vec<(f64, f64)> {
    steps
        .iter()
        .map(|&n| {
            let h = T_END / n as f64;
            let grid: Vec<f64> = (0..n).map(|k| (k as f64 + 0.5) * h).collect();
            let mut rec = Recorder::on_grid(grid);
            let mut solver = Solver::new(Options::fixed(method, h)).unwrap();
            solver
                .solve(&mut Smooth, 0.0, exact(0.0), T_END, &mut rec)
                .unwrap();
            assert_eq!(rec.samples.len(), n as usize);
            let e = rec
                .samples
                .iter()
                .map(|(t, y)| error(y, *t))
                .fold(0.0, f64::max);
            (h, e)
        })
        .collect()
}

#[test]
fn dense_output_orders_are_7_and_4() {
    // A continuous extension of order q has local error O(h^(q+1)) inside the
    // step (the step's end is more accurate still).
    let thetas = [0.25, 0.5, 0.75];
    let dop853 = local_dense_errors(Method::Dop853, &[0.4, 0.3, 0.2, 0.15, 0.1], &thetas);
    assert_order(
        "DOP853 dense output, local error (order q + 1 = 8)",
        &dop853,
        8.0,
    );
    let dopri5 = local_dense_errors(Method::Dopri5, &[0.1, 0.05, 0.025, 0.0125], &thetas);
    assert_order(
        "DOPRI5 dense output, local error (order q + 1 = 5)",
        &dopri5,
        5.0,
    );
    let rk4 = local_dense_errors(Method::Rk4, &[0.1, 0.05, 0.025, 0.0125], &thetas);
    assert_order(
        "RK4 Hermite output, local error (order q + 1 = 4)",
        &rk4,
        4.0,
    );
    // Globally the mid-step error is that of the steps plus the local
    // interpolation error: O(h^min(p, q + 1)), so the dense output keeps the
    // order of the method.
    assert_order(
        "DOP853 dense output at mid-steps, global error (min(8, 7 + 1) = 8)",
        &global_dense_errors(Method::Dop853, &[6, 8, 12, 16, 24]),
        8.0,
    );
    assert_order(
        "DOPRI5 dense output at mid-steps, global error (min(5, 4 + 1) = 5)",
        &global_dense_errors(Method::Dopri5, &[16, 32, 64, 128]),
        5.0,
    );
}
