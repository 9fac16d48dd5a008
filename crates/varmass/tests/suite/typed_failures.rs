//! Issue 2: failures are typed values, never panics. One test per kind,
//! each checking the message it prints (run with `--nocapture` to see them).

use varmass::integrate::{
    Controller, DynState, Method, OdeSystem, Options, OptionsError, SolveError, Solver, StepControl,
};

/// y' = y², y(0) = 1: y = 1 / (1 - t) blows up at t = 1.
struct BlowUp;

impl OdeSystem for BlowUp {
    type State = [f64; 1];
    fn rhs(&mut self, _t: f64, y: &[f64; 1], dydt: &mut [f64; 1]) {
        dydt[0] = y[0] * y[0];
    }
}

/// x'' = -x.
struct Oscillator;

impl OdeSystem for Oscillator {
    type State = [f64; 2];
    fn rhs(&mut self, _t: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        *dydt = [y[1], -y[0]];
    }
}

/// A right-hand side that is NaN everywhere.
struct Undefined;

impl OdeSystem for Undefined {
    type State = [f64; 1];
    fn rhs(&mut self, _t: f64, _y: &[f64; 1], dydt: &mut [f64; 1]) {
        dydt[0] = f64::NAN;
    }
}

/// Same problem on a run-time-sized state.
struct DynOscillator;

impl OdeSystem for DynOscillator {
    type State = DynState;
    fn rhs(&mut self, _t: f64, y: &DynState, dydt: &mut DynState) {
        dydt[0] = y[1];
        dydt[1] = -y[0];
        dydt[2] = 0.0;
    }
}

fn show<E: std::fmt::Display>(error: &E) -> String {
    let message = error.to_string();
    eprintln!("{message}");
    message
}

#[test]
fn step_size_too_small_at_a_blow_up() {
    let mut solver = Solver::new(Options::new(Method::Dop853, 1e-8, 1e-8)).unwrap();
    let err = solver
        .solve(&mut BlowUp, 0.0, [1.0], 2.0, &mut ())
        .unwrap_err();
    let message = show(&err);
    let SolveError::StepSizeTooSmall {
        t,
        y,
        step_s,
        looks_stiff,
    } = err
    else {
        panic!("{err:?}");
    };
    assert!(!looks_stiff, "a blow-up is not stiff");
    assert!((t - 1.0).abs() < 1e-6, "stopped at t = {t}");
    assert!(y[0] > 1e8, "y = {y:?}");
    assert!(step_s > 0.0 && step_s <= 10.0 * f64::EPSILON * t);
    assert_eq!(
        message,
        format!(
            "step size {step_s:e} s too small at t = {t} s (state {y:?}): \
             the problem may be singular or stiff there"
        )
    );
}

#[test]
fn step_size_below_the_minimum() {
    let options = Options {
        min_step_s: 1e-3,
        ..Options::new(Method::Dopri5, 1e-8, 1e-8)
    };
    let mut solver = Solver::new(options).unwrap();
    let err = solver
        .solve(&mut BlowUp, 0.0, [1.0], 2.0, &mut ())
        .unwrap_err();
    let message = show(&err);
    let SolveError::StepSizeTooSmall { t, y, step_s, .. } = err else {
        panic!("{err:?}");
    };
    assert!(step_s < 1e-3 && step_s > 0.0, "step {step_s}");
    assert!(t > 0.9 && t < 1.0, "stopped at t = {t}");
    assert!((y[0] - 1.0 / (1.0 - t)).abs() < 1e-5 * y[0]);
    assert!(message.starts_with(&format!("step size {step_s:e} s too small at t = {t} s")));
}

#[test]
fn too_many_steps() {
    let options = Options {
        max_steps: 10,
        ..Options::new(Method::Dop853, 1e-10, 1e-10)
    };
    let mut solver = Solver::new(options).unwrap();
    let err = solver
        .solve(&mut Oscillator, 0.0, [1.0, 0.0], 1000.0, &mut ())
        .unwrap_err();
    let message = show(&err);
    let SolveError::TooManySteps {
        t,
        y,
        max_steps,
        looks_stiff,
    } = err
    else {
        panic!("{err:?}");
    };
    assert!(!looks_stiff, "an oscillator is not stiff");
    assert_eq!(max_steps, 10);
    assert!(t > 0.0 && t < 1000.0);
    assert!((y[0] - t.cos()).abs() < 1e-8, "the state where it stopped");
    assert_eq!(
        message,
        format!("more than 10 steps, stopped at t = {t} s (state {y:?})")
    );
}

#[test]
fn non_finite_derivative() {
    for options in [Options::default(), Options::fixed(Method::Rk4, 0.1)] {
        let mut solver = Solver::new(options).unwrap();
        let err = solver
            .solve(&mut Undefined, 0.5, [2.0], 1.0, &mut ())
            .unwrap_err();
        let message = show(&err);
        assert_eq!(err, SolveError::NonFiniteDerivative { t: 0.5, y: [2.0] });
        assert_eq!(
            message,
            "the right-hand side returned a NaN or an infinity at or just after \
             t = 0.5 s (state [2.0])"
        );
    }
}

#[test]
fn non_finite_input() {
    let mut solver = Solver::new(Options::default()).unwrap();
    let cases = [
        (0.0, [f64::NAN, 0.0], 1.0),
        (0.0, [1.0, f64::INFINITY], 1.0),
        (0.0, [1.0, 0.0], f64::INFINITY),
        (f64::NAN, [1.0, 0.0], 1.0),
    ];
    for (t0, y0, t_end) in cases {
        let err = solver
            .solve(&mut Oscillator, t0, y0, t_end, &mut ())
            .unwrap_err();
        let message = show(&err);
        let SolveError::NonFiniteInput { t, y } = err else {
            panic!("{err:?}");
        };
        assert!(t.to_bits() == t0.to_bits() && format!("{y:?}") == format!("{y0:?}"));
        assert_eq!(
            message,
            format!("non-finite initial state or time span at t = {t0} s (state {y0:?})")
        );
    }
}

#[test]
fn bad_options_name_the_setting() {
    let base = Options::default();
    let with_controller = |c: Controller| Options {
        controller: c,
        ..base
    };
    let cases: Vec<(Options, OptionsError, &str)> = vec![
        (
            Options { rtol: 0.0, ..base },
            OptionsError::NotPositive {
                name: "rtol",
                value: 0.0,
            },
            "rtol must be positive and finite, got 0",
        ),
        (
            Options {
                atol: f64::NAN,
                ..base
            },
            OptionsError::NotPositive {
                name: "atol",
                value: f64::NAN,
            },
            "atol must be positive and finite, got NaN",
        ),
        (
            Options::fixed(Method::Dop853, -0.1),
            OptionsError::NotPositive {
                name: "step_s",
                value: -0.1,
            },
            "step_s must be positive and finite, got -0.1",
        ),
        (
            Options {
                max_steps: 0,
                ..base
            },
            OptionsError::NotPositive {
                name: "max_steps",
                value: 0.0,
            },
            "max_steps must be positive and finite, got 0",
        ),
        (
            Options {
                min_step_s: 2.0,
                max_step_s: 1.0,
                ..base
            },
            OptionsError::OutOfRange {
                name: "min_step_s",
                value: 2.0,
                expected: "0 <= min_step_s <= max_step_s",
            },
            "min_step_s = 2 is out of range: expected 0 <= min_step_s <= max_step_s",
        ),
        (
            Options {
                initial_step_s: Some(1e-4),
                min_step_s: 1e-3,
                ..base
            },
            OptionsError::OutOfRange {
                name: "initial_step_s",
                value: 1e-4,
                expected: "initial_step_s >= min_step_s",
            },
            "initial_step_s = 0.0001 is out of range: expected initial_step_s >= min_step_s",
        ),
        (
            with_controller(Controller {
                beta: Some(0.5),
                ..Default::default()
            }),
            OptionsError::OutOfRange {
                name: "controller.beta",
                value: 0.5,
                expected: "0 <= beta <= 0.2",
            },
            "controller.beta = 0.5 is out of range: expected 0 <= beta <= 0.2",
        ),
        (
            with_controller(Controller {
                safety: Some(1.5),
                ..Default::default()
            }),
            OptionsError::OutOfRange {
                name: "controller.safety",
                value: 1.5,
                expected: "1e-4 < safety < 1",
            },
            "controller.safety = 1.5 is out of range: expected 1e-4 < safety < 1",
        ),
        (
            with_controller(Controller {
                min_factor: Some(2.0),
                ..Default::default()
            }),
            OptionsError::OutOfRange {
                name: "controller.min_factor",
                value: 2.0,
                expected: "0 < min_factor <= 1",
            },
            "controller.min_factor = 2 is out of range: expected 0 < min_factor <= 1",
        ),
        (
            with_controller(Controller {
                max_factor: Some(0.5),
                ..Default::default()
            }),
            OptionsError::OutOfRange {
                name: "controller.max_factor",
                value: 0.5,
                expected: "1 <= max_factor < infinity",
            },
            "controller.max_factor = 0.5 is out of range: expected 1 <= max_factor < infinity",
        ),
        (
            Options {
                step_control: StepControl::Adaptive,
                ..Options::fixed(Method::Rk4, 0.1)
            },
            OptionsError::NoErrorEstimate,
            "RK4 has no error estimate: give it a fixed step",
        ),
    ];
    for (options, expected, text) in cases {
        let err = Solver::<[f64; 2]>::new(options).unwrap_err();
        let message = show(&err);
        // NaN != NaN: compare the printed forms.
        assert_eq!(format!("{err:?}"), format!("{expected:?}"));
        assert_eq!(message, text);
    }
}

#[test]
fn per_component_tolerances_of_the_wrong_length() {
    let two = DynState::from_slice(&[1e-8, 1e-8]).unwrap();
    let three = DynState::from_slice(&[1e-8, 1e-8, 1e-8]).unwrap();
    let mut solver = Solver::<DynState>::new(Options::default()).unwrap();
    // Mismatched rtol and atol.
    let err = solver.set_component_tolerances(two, three).unwrap_err();
    assert_eq!(
        show(&err),
        "per-component tolerances have 3 components, the state has 2"
    );
    // A non-positive entry.
    let bad = DynState::from_slice(&[1e-8, 0.0, 1e-8]).unwrap();
    let err = solver.set_component_tolerances(three, bad).unwrap_err();
    assert_eq!(show(&err), "atol must be positive and finite, got 0");
    // Tolerances for two components, a state of three: refused by the solve.
    solver.set_component_tolerances(two, two).unwrap();
    let y0 = DynState::from_slice(&[1.0, 0.0, 0.0]).unwrap();
    let err = solver
        .solve(&mut DynOscillator, 0.0, y0, 1.0, &mut ())
        .unwrap_err();
    assert_eq!(
        err,
        SolveError::Options(OptionsError::ToleranceLength {
            given: 2,
            expected: 3
        })
    );
    assert_eq!(
        show(&err),
        "bad integrator settings: per-component tolerances have 2 components, the state has 3"
    );
    // With matching tolerances the same solve succeeds.
    solver.set_component_tolerances(three, three).unwrap();
    let out = solver
        .solve(&mut DynOscillator, 0.0, y0, 1.0, &mut ())
        .unwrap();
    assert!((out.y[0] - 1f64.cos()).abs() < 1e-7);
}

#[test]
fn no_setting_makes_the_solver_panic() {
    // Every floating-point setting set to each bad value: either the options
    // are refused, or the solve returns (a value or an error).
    let bad = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        -1.0,
        0.0,
        1e-300,
        1e300,
    ];
    let setters: [fn(&mut Options, f64); 11] = [
        |o, v| o.rtol = v,
        |o, v| o.atol = v,
        |o, v| o.max_step_s = v,
        |o, v| o.min_step_s = v,
        |o, v| o.event_tolerance = v,
        |o, v| o.initial_step_s = Some(v),
        |o, v| o.step_control = StepControl::Fixed { step_s: v },
        |o, v| o.controller.safety = Some(v),
        |o, v| o.controller.min_factor = Some(v),
        |o, v| o.controller.max_factor = Some(v),
        |o, v| o.controller.beta = Some(v),
    ];
    let mut refused = 0;
    let mut solved = 0;
    for set in setters {
        for value in bad {
            for method in [Method::Dop853, Method::Dopri5, Method::Rk4] {
                let mut options = Options {
                    max_steps: 2000,
                    ..Options::new(method, 1e-6, 1e-6)
                };
                if method == Method::Rk4 {
                    options.step_control = StepControl::Fixed { step_s: 0.01 };
                }
                set(&mut options, value);
                match Solver::new(options) {
                    Err(_) => refused += 1,
                    Ok(mut solver) => {
                        let _ = solver.solve(&mut Oscillator, 0.0, [1.0, 0.0], 1.0, &mut ());
                        solved += 1;
                    }
                }
            }
        }
    }
    eprintln!("{refused} option sets refused, {solved} solved or failed without panicking");
    assert!(refused > 0 && solved > 0);
}
