//! Evaluating only the quantities a reader wants
//! (`Model::evaluate_wanted_quantities`, `ModelObserver::sample_quantities`)
//! gives the numbers of the full evaluation: each of Calisto's quantities
//! alone, in every phase of its flight, bit for bit; its accelerations read
//! from the integrator's derivative instead of an evaluation of the balance
//! to round-off; and the flight's summary, fed at every step with the
//! summarizer's quantities alone, equal to the summary fed with them all;
//! and on a fixed point and a fixed axis (whose quantities the rigid body
//! lays out otherwise) each quantity alone equals the full evaluation too.

use varmass::flight::{Flight, FlightSummarizer, FlightSummary};
use varmass::integrate::{DynState, NoObserver, OdeSystem, Options, Solver, State};
use varmass::math::Vec3;
use varmass::model::rigid::{
    BodyRate, BodyStream, DryPart, InertiaLaw, JetVelocity, MassElement, Moment, RigidBody, Support,
};
use varmass::model::{simulate, simulate_observed, Model, ModelObserver, RateLaw};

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

/// Each of `model`'s quantities alone at (t, y), and all of them wanted,
/// equal the full evaluation bit for bit.
fn each_alone_is_the_full_value<M: Model>(model: &mut M, t: f64, y: &DynState) {
    let specs = model.quantities();
    let mut full = vec![0.0; specs.len()];
    model.evaluate_quantities(t, y, &mut full);
    let same = |a: f64, b: f64| a == b || (a.is_nan() && b.is_nan());
    for (i, spec) in specs.iter().enumerate() {
        let mut wanted = vec![false; specs.len()];
        wanted[i] = true;
        let mut alone = vec![f64::NAN; specs.len()];
        model.evaluate_wanted_quantities(t, y, None, &wanted, &mut alone);
        assert!(
            same(alone[i], full[i]),
            "t = {t} s: `{}` alone {} but {} in full",
            spec.name,
            alone[i],
            full[i]
        );
    }
    let mut all = vec![f64::NAN; specs.len()];
    model.evaluate_wanted_quantities(t, y, None, &vec![true; specs.len()], &mut all);
    for ((a, b), spec) in all.iter().zip(&full).zip(&specs) {
        assert!(same(*a, *b), "`{}`", spec.name);
    }
}

#[test]
fn each_quantity_alone_equals_its_value_in_the_full_evaluation() {
    for cut in CUTS_S {
        let (mut flight, t, y) = flown_to(cut);
        let specs = flight.model.quantities();
        for name in [
            "stability_margin",
            "angle_of_attack",
            "ax",
            "inertia_zz",
            "thrust",
        ] {
            assert!(specs.iter().any(|s| s.name == name), "`{name}`");
        }
        each_alone_is_the_full_value(&mut flight.model, t, &y);
    }
}

#[test]
fn on_a_fixed_point_and_a_fixed_axis_each_quantity_alone_is_its_full_value() {
    for support in [Support::FixedPoint, Support::FixedAxis { axis: Vec3::z() }] {
        let mut body = RigidBody::new(support, DryPart::principal(5.0, Vec3::new(1.0, 1.5, 2.0)))
            .element(MassElement::new(
                "tank",
                Vec3::new(0.2, 0.1, -0.1),
                2.0,
                InertiaLaw::SolidCylinder {
                    radius_m: 0.1,
                    length_m: 0.4,
                    axis: Vec3::z(),
                },
            ))
            .stream(BodyStream::expel(
                "jet",
                "tank",
                BodyRate::Law(RateLaw::Constant {
                    rate_kg_s: 0.3,
                    duration_s: 5.0,
                }),
                JetVelocity::Relative(Vec3::new(-100.0, 20.0, 5.0)),
                Vec3::new(0.2, 1.0, -0.1),
            ))
            .named_moment("motor", Moment::Body(Vec3::new(0.0, 0.0, 0.7)))
            .angular_velocity(Vec3::new(0.0, 0.0, 1.5))
            .build()
            .unwrap();
        let mut solver = Solver::new(Options::dop853().rtol(1e-9).atol(1e-9)).unwrap();
        let run = simulate(&mut body, &mut solver, 1.0, &mut NoObserver).unwrap();
        let specs = body.quantities();
        for name in ["rate_jet", "thrust", "moment_motor"] {
            assert!(specs.iter().any(|s| s.name == name), "`{name}`");
        }
        assert!(specs
            .iter()
            .any(|s| s.name.starts_with("angular_acceleration")));
        each_alone_is_the_full_value(&mut body, run.t, &run.y);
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
