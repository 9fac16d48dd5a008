//! The integrator at the ends of f64's range: the tolerance floor of
//! Hairer's codes (rtol >= 10 ε), a first step that stays positive where
//! the sums of squares of Hairer's norms overflow, steps relative to |t|
//! (a start at t = 1e12), and an error norm that stays finite where the
//! errors are far below the tolerance (a span to 1e148).

use varmass::integrate::{Method, OdeSystem, Options, OptionsError, Solver, StepControl, MIN_RTOL};

/// y' = `slope`: every method integrates it exactly.
struct Constant {
    slope: f64,
}

impl OdeSystem for Constant {
    type State = [f64; 1];
    fn rhs(&mut self, _t: f64, _y: &[f64; 1], dydt: &mut [f64; 1]) {
        dydt[0] = self.slope;
    }
}

/// |a - b| / |b|.
fn relative(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[test]
fn a_relative_tolerance_below_ten_epsilon_is_refused() {
    for rtol in [1e-300, 1e-16, 2e-15, 0.0, -1e-9, f64::NAN] {
        let result = Solver::<[f64; 1]>::new(Options::dop853().rtol(rtol));
        assert!(
            matches!(
                result,
                Err(OptionsError::OutOfRange { name: "rtol", .. })
                    | Err(OptionsError::NotPositive { name: "rtol", .. })
            ),
            "rtol = {rtol}: {result:?}"
        );
    }
    assert!((MIN_RTOL - 10.0 * f64::EPSILON).abs() == 0.0);
    assert!(Solver::<[f64; 1]>::new(Options::dop853().rtol(MIN_RTOL)).is_ok());
    assert!(Solver::<[f64; 1]>::new(Options::rodas().rtol(MIN_RTOL)).is_ok());
    // Per-component tolerances obey the same floor.
    let mut solver = Solver::<[f64; 2]>::new(Options::dop853()).unwrap();
    let refused = solver.set_component_tolerances([1e-9, 1e-17], [1e-9, 1e-9]);
    assert!(
        matches!(refused, Err(OptionsError::OutOfRange { name: "rtol", .. })),
        "{refused:?}"
    );
    // A fixed step has no error control: its tolerances are not used.
    let fixed = Options::dop853().rtol(1e-300).fixed_step(0.1);
    assert_eq!(fixed.step_control, StepControl::Fixed { step_s: 0.1 });
    assert!(Solver::<[f64; 1]>::new(fixed).is_ok());
}

#[test]
fn the_first_step_stays_positive_where_the_norms_squares_overflow() {
    // f / sk = 1e300 / 2e-12 overflows, and HINIT's step was
    // sqrt(dny / inf) = 0 ("the step size fell to 0"); DOP853's norm
    // squared e5 / sk without h, and overflowed too. y = 1 + 1e300 t.
    for method in [Method::Dop853, Method::Dopri5] {
        let options = Options::new(method, 1e-12, 1e-12).stiff_method(None);
        let mut solver = Solver::new(options).unwrap();
        let out = solver
            .solve(&mut Constant { slope: 1e300 }, 0.0, [1.0], 1e-6, &mut ())
            .unwrap_or_else(|e| panic!("{method:?}: {e}"));
        assert_eq!(out.t, 1e-6);
        assert!(
            relative(out.y[0], 1e294) < 1e-12,
            "{method:?}: {}",
            out.y[0]
        );
    }
}

#[test]
fn a_start_at_t_1e12_is_stepped_relative_to_t_and_gains_exactly_t_minus_t0() {
    // The first step (1e-4 s) was below the round-off test's 10 ε |t| at
    // t = 1e12: "the step size fell to 1e-4 s". And y gained the sum of the
    // unrounded steps, 1.2e-4 more than t - t0.
    for method in [Method::Dop853, Method::Dopri5] {
        let mut solver = Solver::new(Options::new(method, 1e-9, 1e-9)).unwrap();
        let (t0, t_end) = (1e12, 1.000000001e12);
        let out = solver
            .solve(&mut Constant { slope: 1.0 }, t0, [0.0], t_end, &mut ())
            .unwrap_or_else(|e| panic!("{method:?}: {e}"));
        assert_eq!(out.t, t_end);
        assert!(
            relative(out.y[0], t_end - t0) < 1e-9,
            "{method:?}: {}",
            out.y[0]
        );
    }
}

#[test]
fn a_span_to_1e148_keeps_the_error_norm_finite() {
    // DOP853's err = |h| err5 sqrt(1 / (n deno)): 1 / deno overflowed for
    // errors ~1e-156 of the tolerance, and the exact steps were rejected as
    // infinitely wrong, down to "not finite" at t = 2.1e147.
    let mut solver = Solver::new(Options::new(Method::Dop853, 1e-9, 1e-9)).unwrap();
    let out = solver
        .solve(&mut Constant { slope: 1.0 }, 0.0, [0.0], 1e148, &mut ())
        .unwrap();
    assert_eq!(out.t, 1e148);
    assert!(relative(out.y[0], 1e148) < 1e-9, "{}", out.y[0]);
    assert_eq!(out.stats.steps_rejected, 0);
}
