//! Issue 13: an explicit solve that runs out of steps on a stiff problem
//! says so (Hairer's test, theory (V.81)), and one on a problem that is
//! merely long does not.

use varmass::integrate::{Method, OdeSystem, Options, SolveError, Solver};

use crate::rodas_stiff_problems::VanDerPol;

#[test]
fn dop853_out_of_steps_on_van_der_pol_with_mu_1e6_says_the_problem_looks_stiff() {
    for method in [Method::Dop853, Method::Dopri5] {
        let options = Options::new(method, 1e-6, 1e-6).stiff_method(None);
        let mut solver = Solver::new(options).unwrap();
        let err = solver
            .solve(&mut VanDerPol, 0.0, [2.0, 0.0], 2.0, &mut ())
            .unwrap_err();
        let SolveError::TooManySteps {
            looks_stiff,
            max_steps,
            ..
        } = err
        else {
            panic!("{method:?}: {err}");
        };
        assert_eq!(max_steps, 100_000);
        assert!(looks_stiff, "{method:?}");
        let message = err.to_string();
        assert!(message.contains("the problem looks stiff"), "{message}");
        assert!(message.contains("Method::Rodas"), "{message}");
    }
}

/// x' = cos(t) over a long span: never stiff.
struct Slow;

impl OdeSystem for Slow {
    type State = [f64; 1];
    fn rhs(&mut self, t: f64, _y: &[f64; 1], dydt: &mut [f64; 1]) {
        dydt[0] = t.cos();
    }
}

#[test]
fn an_explicit_solve_out_of_steps_on_a_non_stiff_problem_does_not_say_stiff() {
    let options = Options::dop853().rtol(1e-12).atol(1e-12).max_steps(3000);
    let mut solver = Solver::new(options).unwrap();
    let err = solver
        .solve(&mut Slow, 0.0, [0.0], 1e5, &mut ())
        .unwrap_err();
    let SolveError::TooManySteps { looks_stiff, .. } = err else {
        panic!("{err}");
    };
    assert!(!looks_stiff);
    assert!(!err.to_string().contains("stiff"), "{err}");
}
