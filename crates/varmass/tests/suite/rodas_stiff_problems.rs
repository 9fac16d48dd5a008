//! Issue 13: the Rosenbrock method RODAS (theory §10, (V.76)–(V.80)) — its
//! order on a smooth problem, the stiff test problems of Hairer's test set
//! (Robertson's kinetics, van der Pol with ε = 1e-6), its agreement with
//! DOP853 on a non-stiff problem, events located on its dense output, and
//! the per-solve choice of the method by the system's hint.

use crate::convergence_orders::{slope, Smooth};
use varmass::integrate::{
    Crossing, EventSpec, Method, OdeSystem, Options, Recorder, Solver, StopReason,
};

/// y' = −2 t y², y(0) = 1: y = 1 / (1 + t²); nonlinear and
/// non-autonomous, so that the ∂f/∂t terms of (V.77) count.
struct Rational;

impl OdeSystem for Rational {
    type State = [f64; 1];
    fn rhs(&mut self, t: f64, y: &[f64; 1], dydt: &mut [f64; 1]) {
        dydt[0] = -2.0 * t * y[0] * y[0];
    }
}

/// The global errors at t = 2 with fixed RODAS steps 2 / n.
fn fixed_step_errors<Sys: OdeSystem<State = [f64; 1]>>(
    mut system: Sys,
    exact: f64,
    counts: &[u64],
) -> Vec<(f64, f64)> {
    counts
        .iter()
        .map(|&steps| {
            let h = 2.0 / steps as f64;
            let mut solver = Solver::new(Options::fixed(Method::Rodas, h)).unwrap();
            let out = solver.solve(&mut system, 0.0, [1.0], 2.0, &mut ()).unwrap();
            assert_eq!(out.stats.steps_accepted, steps);
            (h, (out.y[0] - exact).abs())
        })
        .collect()
}

#[test]
fn rodas_converges_with_order_four_with_fixed_steps() {
    // Steps where the error lies far above the finite-difference
    // Jacobian's O(√ε h²) and round-off; the local orders still wander
    // (3.7, 3.9, 4.2 and 4.3, 4.2, 4.2).
    for (name, points) in [
        (
            "y' = y cos t",
            fixed_step_errors(Smooth, 2f64.sin().exp(), &[32, 64, 128, 256]),
        ),
        (
            "y' = -2 t y^2",
            fixed_step_errors(Rational, 1.0 / 5.0, &[20, 40, 80, 160]),
        ),
    ] {
        let order = slope(&points);
        eprintln!("RODAS, {name}, fixed steps {points:?}: order {order:.3}");
        assert!((order - 4.0).abs() < 0.3, "{name}: order {order}");
    }
}

#[test]
fn rodas_error_falls_with_the_tolerance_as_its_order_predicts() {
    // With an error-per-step controller of order 4, the global error goes
    // about as tol^(4/5)... tol^1; it must at least fall steadily.
    let t_end = 2.0;
    let exact = 1.0 / (1.0 + t_end * t_end);
    let mut points = Vec::new();
    for tol in [1e-5, 1e-6, 1e-7, 1e-8, 1e-9] {
        let mut solver = Solver::new(Options::rodas().rtol(tol).atol(tol)).unwrap();
        let out = solver
            .solve(&mut Rational, 0.0, [1.0], t_end, &mut ())
            .unwrap();
        let error = (out.y[0] - exact).abs();
        eprintln!("tol {tol:e}: error {error:.3e}, {:?}", out.stats);
        assert!(error < 10.0 * tol, "tol {tol:e}: error {error:e}");
        points.push((tol, error));
    }
    let rate = slope(&points);
    assert!(rate > 0.7 && rate < 1.3, "error ∝ tol^{rate}");
}

/// Robertson's kinetics (HNW II, IV.1; ROBER of the Bari test set).
struct Robertson;

impl OdeSystem for Robertson {
    type State = [f64; 3];
    fn rhs(&mut self, _t: f64, y: &[f64; 3], dydt: &mut [f64; 3]) {
        let r1 = 0.04 * y[0];
        let r2 = 1e4 * y[1] * y[2];
        let r3 = 3e7 * y[1] * y[1];
        dydt[0] = -r1 + r2;
        dydt[1] = r1 - r2 - r3;
        dydt[2] = r3;
    }
}

#[test]
fn rodas_solves_robertson_to_1e11_within_the_test_set_reference() {
    // The test set's reference at t = 1e11 (RADAU in extended precision).
    let reference = [
        0.2083340149701255e-07,
        0.8333360770334713e-13,
        0.999999979166505,
    ];
    let mut solver = Solver::new(Options::rodas()).unwrap();
    solver
        .set_component_tolerances([1e-6; 3], [1e-12, 1e-18, 1e-12])
        .unwrap();
    let out = solver
        .solve(&mut Robertson, 0.0, [1.0, 0.0, 0.0], 1e11, &mut ())
        .unwrap();
    eprintln!("Robertson at 1e11: {:?} {:?}", out.y, out.stats);
    for (i, (got, want)) in out.y.iter().zip(reference).enumerate() {
        let relative = (got - want).abs() / want;
        eprintln!("  y{} relative error {relative:.2e}", i + 1);
        assert!(relative < 1e-4, "y{}: {got} vs {want}", i + 1);
    }
    let mass = out.y.iter().sum::<f64>();
    assert!((mass - 1.0).abs() < 1e-14, "y1 + y2 + y3 = {mass}");
    // About 25 decades of t at order 4.
    assert!(out.stats.steps_accepted < 600, "{:?}", out.stats);
}

/// Van der Pol in the test set's scaled form: y1' = y2,
/// y2' = ((1 − y1²) y2 − y1) / ε, ε = 1e-6 (μ = 1/ε = 1e6), y(0) = (2, 0).
pub struct VanDerPol;

impl OdeSystem for VanDerPol {
    type State = [f64; 2];
    fn rhs(&mut self, _t: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        dydt[0] = y[1];
        dydt[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / 1e-6;
    }
}

#[test]
fn rodas_solves_van_der_pol_with_mu_1e6_on_0_2_in_few_steps() {
    // The test set's reference at t = 2 (RADAU in extended precision).
    let reference = [1.706167732170483, -0.8928097010247975];
    let tol = 1e-6;
    let mut solver = Solver::new(Options::rodas().rtol(tol).atol(tol)).unwrap();
    let out = solver
        .solve(&mut VanDerPol, 0.0, [2.0, 0.0], 2.0, &mut ())
        .unwrap();
    eprintln!("van der Pol at 2: {:?} {:?}", out.y, out.stats);
    for (got, want) in out.y.iter().zip(reference) {
        let relative = (got - want).abs() / want.abs();
        assert!(relative < 10.0 * tol, "{got} vs {want}: {relative:e}");
    }
    // DOP853 runs out of 100 000 steps here (stiffness_detection.rs).
    assert!(out.stats.steps_accepted < 1500, "{:?}", out.stats);
}

/// A non-stiff problem: the Kepler orbit of eccentricity 0.5.
struct Kepler;

impl OdeSystem for Kepler {
    type State = [f64; 4];
    fn rhs(&mut self, _t: f64, y: &[f64; 4], dydt: &mut [f64; 4]) {
        let r3 = (y[0] * y[0] + y[1] * y[1]).powf(1.5);
        dydt[0] = y[2];
        dydt[1] = y[3];
        dydt[2] = -y[0] / r3;
        dydt[3] = -y[1] / r3;
    }
}

#[test]
fn rodas_agrees_with_dop853_on_a_non_stiff_orbit() {
    let e: f64 = 0.5;
    let y0 = [1.0 - e, 0.0, 0.0, ((1.0 + e) / (1.0 - e)).sqrt()];
    let t_end = 2.0 * std::f64::consts::PI; // one period: back at y0
    let mut reference = Solver::new(Options::dop853().rtol(1e-13).atol(1e-13)).unwrap();
    let exact = reference
        .solve(&mut Kepler, 0.0, y0, t_end, &mut ())
        .unwrap();
    let mut solver = Solver::new(Options::rodas().rtol(1e-9).atol(1e-9)).unwrap();
    let out = solver.solve(&mut Kepler, 0.0, y0, t_end, &mut ()).unwrap();
    eprintln!("Kepler: RODAS {:?}, DOP853 {:?}", out.stats, exact.stats);
    for (got, want) in out.y.iter().zip(exact.y) {
        assert!(
            (got - want).abs() < 1e-6 * want.abs().max(1.0),
            "{got} vs {want}"
        );
    }
    for (got, want) in exact.y.iter().zip(y0) {
        assert!((got - want).abs() < 1e-10 * want.abs().max(1.0));
    }
}

/// x'' = −x from (1, 0) with the events x = 0 (falling) and t = 1 (time).
struct Oscillator;

impl OdeSystem for Oscillator {
    type State = [f64; 2];
    fn rhs(&mut self, _t: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        dydt[0] = y[1];
        dydt[1] = -y[0];
    }
    fn event_count(&self) -> usize {
        2
    }
    fn event_spec(&self, index: usize) -> EventSpec {
        match index {
            0 => EventSpec::state(Crossing::Falling, false),
            _ => EventSpec::time(1.0, false),
        }
    }
    fn event_value(&mut self, _index: usize, _t: f64, y: &[f64; 2]) -> f64 {
        y[0]
    }
}

#[test]
fn rodas_locates_events_on_its_dense_output_to_the_tolerance() {
    let tol = 1e-9;
    let mut solver = Solver::new(Options::rodas().rtol(tol).atol(tol)).unwrap();
    let grid: Vec<f64> = (0..=40).map(|k| 0.25 * k as f64).collect();
    let mut recorder = Recorder::on_grid(grid);
    let out = solver
        .solve(&mut Oscillator, 0.0, [1.0, 0.0], 10.0, &mut recorder)
        .unwrap();
    assert_eq!(out.stop, StopReason::EndTime);
    let zeros: Vec<f64> = recorder
        .events
        .iter()
        .filter(|e| e.index == 0)
        .map(|e| e.t)
        .collect();
    // x = cos t falls through zero at π/2 and 5π/2 (and rises at 3π/2).
    let pi = std::f64::consts::PI;
    assert_eq!(zeros.len(), 2, "{zeros:?}");
    for (got, want) in zeros.iter().zip([pi / 2.0, 2.5 * pi]) {
        eprintln!("event at {got} (exact {want}): {:.2e}", (got - want).abs());
        assert!((got - want).abs() < 1e3 * tol, "{got} vs {want}");
    }
    let timed: Vec<_> = recorder.events.iter().filter(|e| e.index == 1).collect();
    assert_eq!(timed.len(), 1);
    assert_eq!(timed[0].t, 1.0);
    assert!((timed[0].y[0] - 1f64.cos()).abs() < 1e3 * tol);
    // The dense output between steps (3rd order) to the tolerance's order.
    assert_eq!(recorder.samples.len(), 41);
    let worst = recorder
        .samples
        .iter()
        .map(|(t, y)| (y[0] - t.cos()).abs().max((y[1] + t.sin()).abs()))
        .fold(0.0, f64::max);
    eprintln!("dense output: worst error {worst:.2e} over {:?}", out.stats);
    assert!(worst < 1e3 * tol, "{worst:e}");
}

/// x' = −x + c, c' = 0, with c declared constant.
struct WithConstant;

impl OdeSystem for WithConstant {
    type State = [f64; 2];
    fn rhs(&mut self, _t: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        dydt[0] = -y[0] + y[1];
        dydt[1] = 0.0;
    }
    fn constant_component(&self, _y: &[f64; 2], index: usize) -> bool {
        index == 1
    }
}

#[test]
fn rodas_leaves_constant_components_out_of_its_jacobian() {
    // From (1, 2): x = 2 − e^(−t).
    let exact = 2.0 - (-3f64).exp();
    let mut solver = Solver::new(Options::rodas().rtol(1e-9).atol(1e-9)).unwrap();
    let out = solver
        .solve(&mut WithConstant, 0.0, [1.0, 2.0], 3.0, &mut ())
        .unwrap();
    let steps = out.stats.steps_accepted + out.stats.steps_rejected;
    // Per trial step 5 stage evaluations; per accepted step f at its end
    // and the next step's Jacobian, of the one non-constant component
    // plus ∂f/∂t (2); the start and HINIT 2.
    let expected = 5 * steps + 3 * out.stats.steps_accepted + 2;
    eprintln!("constant component: {:?}, expected {expected}", out.stats);
    assert_eq!(out.stats.rhs_evals, expected);
    assert!((out.y[0] - exact).abs() < 1e-8, "{}", out.y[0]);
    assert_eq!(out.y[1], 2.0);
}

/// Prothero & Robinson's y' = λ (y − sin t) + cos t, λ = −1e4, y(0) = 0:
/// y = sin t, stiff throughout; the system says it may be.
struct ProtheroRobinson;

impl OdeSystem for ProtheroRobinson {
    type State = [f64; 1];
    fn rhs(&mut self, t: f64, y: &[f64; 1], dydt: &mut [f64; 1]) {
        dydt[0] = -1e4 * (y[0] - t.sin()) + t.cos();
    }
    fn stiff(&self, _t: f64, _y: &[f64; 1]) -> bool {
        true
    }
}

#[test]
fn a_solve_that_may_turn_stiff_switches_to_rodas_when_dop853_finds_it_stiff() {
    let t_end = 10.0;
    let options = Options::dop853().rtol(1e-6).atol(1e-6);
    let mut switching = Solver::new(options).unwrap();
    let out = switching
        .solve(&mut ProtheroRobinson, 0.0, [0.0], t_end, &mut ())
        .unwrap();
    let mut explicit = Solver::new(options.stiff_method(None)).unwrap();
    let dop = explicit
        .solve(&mut ProtheroRobinson, 0.0, [0.0], t_end, &mut ())
        .unwrap();
    eprintln!("switching {:?}; DOP853 alone {:?}", out.stats, dop.stats);
    for y in [out.y[0], dop.y[0]] {
        assert!((y - t_end.sin()).abs() < 1e-5, "{y} vs {}", t_end.sin());
    }
    // DOP853 alone is held to |hλ| ≈ 6 (h ≈ 6e-4: some 16 000 steps).
    assert!(dop.stats.steps_accepted > 10_000, "{:?}", dop.stats);
    assert!(
        out.stats.steps_accepted < dop.stats.steps_accepted / 10,
        "{:?}",
        out.stats
    );
}
