//! Evaluating only the quantities a reader wants
//! (`Model::evaluate_wanted_quantities`, `ModelObserver::sample_quantities`)
//! gives the numbers of the full evaluation: each of Calisto's quantities
//! alone, in every phase of its flight, bit for bit; its accelerations read
//! from the integrator's derivative instead of an evaluation of the balance
//! to round-off; and the flight's summary, fed at every step with the
//! summarizer's quantities alone, equal to the summary fed with them all.

use varmass::flight::{Flight, FlightSummarizer, FlightSummary};
use varmass::integrate::{DynState, NoObserver, OdeSystem, Options, Solver, State};
use varmass::model::{simulate, simulate_observed, Model, ModelObserver};

use crate::calisto::{calisto_with_parachutes, T_END_S};

fn solver() -> Solver<DynState> {
    Solver::new(Options::dop853().rtol(1e-9).atol(1e-9)).unwrap()
}

/// The flight flown to `t_s`: the model as that phase has it, and the state.
fn flown_to(t_s: f64) -> (Flight, f64, DynState) {
    let mut flight = calisto_with_parachutes().build().unwrap();
    let run = simulate(&mut flight.model, &mut solver(), t_s, &mut NoObserver).unwrap();
    (flight, run.t, run.y)
}

/// Rail, burn, coast, drogue and main.
const CUTS_S: [f64; 5] = [0.2, 2.0, 12.0, 80.0, 200.0];

#[test]
fn each_quantity_alone_equals_its_value_in_the_full_evaluation() {
    for cut in CUTS_S {
        let (mut flight, t, y) = flown_to(cut);
        let specs = flight.model.quantities();
        let mut full = vec![0.0; specs.len()];
        flight.model.evaluate_quantities(t, &y, &mut full);
        for name in [
            "stability_margin",
            "angle_of_attack",
            "ax",
            "inertia_zz",
            "thrust",
        ] {
            assert!(specs.iter().any(|s| s.name == name), "`{name}`");
        }
        for (i, spec) in specs.iter().enumerate() {
            let mut wanted = vec![false; specs.len()];
            wanted[i] = true;
            let mut alone = vec![f64::NAN; specs.len()];
            flight
                .model
                .evaluate_wanted_quantities(t, &y, None, &wanted, &mut alone);
            let same = alone[i] == full[i] || (alone[i].is_nan() && full[i].is_nan());
            assert!(
                same,
                "t = {t} s: `{}` alone {} but {} in full",
                spec.name, alone[i], full[i]
            );
        }
        // All of them wanted: the full evaluation.
        let mut all = vec![f64::NAN; specs.len()];
        let every = vec![true; specs.len()];
        flight
            .model
            .evaluate_wanted_quantities(t, &y, None, &every, &mut all);
        for ((a, b), spec) in all.iter().zip(&full).zip(&specs) {
            assert!(a == b || (a.is_nan() && b.is_nan()), "`{}`", spec.name);
        }
    }
}

#[test]
fn accelerations_from_the_integrators_derivative_equal_the_balances() {
    for cut in CUTS_S {
        let (mut flight, t, y) = flown_to(cut);
        let specs = flight.model.quantities();
        let mut full = vec![0.0; specs.len()];
        flight.model.evaluate_quantities(t, &y, &mut full);
        let mut derivative = y;
        flight.model.rhs(t, &y, &mut derivative);
        let every = vec![true; specs.len()];
        let mut from_derivative = vec![f64::NAN; specs.len()];
        flight.model.evaluate_wanted_quantities(
            t,
            &y,
            Some(&derivative),
            &every,
            &mut from_derivative,
        );
        let mut compared = 0;
        for ((a, b), spec) in from_derivative.iter().zip(&full).zip(&specs) {
            // The held attitude under a canopy takes the particle's
            // right-hand side (V.29): the balance's numbers to round-off,
            // of the size of the whole acceleration (≈ g) in a component
            // that is nearly 0 (ax ≈ 1e-5 m/s² under the drogue).
            let scale = a.abs().max(b.abs()).max(10.0);
            assert!(
                (a - b).abs() <= 1e-13 * scale || (a.is_nan() && b.is_nan()),
                "t = {t} s: `{}` {a} from the derivative, {b} from the balance",
                spec.name
            );
            if spec.name.starts_with("angular_acceleration")
                || ["ax", "ay", "az"].contains(&spec.name.as_str())
            {
                compared += 1;
            }
        }
        assert_eq!(compared, 6);
    }
}

/// Feeds a summarizer every step's quantities, all of them or only those
/// it reads.
struct Feed {
    summarizer: FlightSummarizer,
    read: Option<Vec<usize>>,
}

impl ModelObserver for Feed {
    fn wants_quantities(&self) -> bool {
        true
    }
    fn sample_quantities(&self) -> Option<&[usize]> {
        self.read.as_deref()
    }
    fn sample(&mut self, t: f64, _y: &DynState, quantities: &[f64]) {
        self.summarizer.sample(t, quantities);
    }
}

fn summary(only_read: bool) -> FlightSummary {
    let mut flight = calisto_with_parachutes().build().unwrap();
    let summarizer = flight.summarizer();
    let read = only_read.then(|| summarizer.sample_quantities());
    let mut feed = Feed { summarizer, read };
    let run = simulate_observed(&mut flight.model, &mut solver(), T_END_S, &mut feed).unwrap();
    let mut summarizer = feed.summarizer;
    for event in &run.events {
        summarizer.event(&event.name, event.t, event.y.as_slice(), &event.quantities);
    }
    summarizer.finish()
}

#[test]
fn a_flight_summary_from_the_read_quantities_equals_the_one_from_all() {
    let all = summary(false);
    let read = summary(true);
    assert_eq!(read, all);
    assert!(all.max_acceleration.is_some() && all.max_angle_of_attack.is_some());
    // `Flight::fly` reads only the summarizer's quantities at every step.
    let mut flight = calisto_with_parachutes().build().unwrap();
    let (_, flown) = flight.fly(&mut solver(), T_END_S).unwrap();
    assert_eq!(flown, all);
}
