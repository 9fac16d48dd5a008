//! The scenario mechanisms of `model::Augmented` against closed forms:
//! published quantities, integrals (V.5), extremum events (V.6) and the
//! actions of events (V.7): a velocity set at an event, a stream started,
//! a force switched on after a delay, a mass dropped, a stop.

use std::sync::Arc;

use varmass::integrate::{Crossing, DynState, Options, Solver, State};
use varmass::math::Vec3;
use varmass::model::{
    simulate, simulate_observed, Action, Augmented, Density, EventTrigger, Extremum, Force,
    Function, Integral, MassStream, Model, ModelAction, ModelObserver, Particle, RateLaw, RunStop,
    ScenarioEvent, StreamVelocity, Watch,
};

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

fn tight() -> Solver<DynState> {
    Solver::new(Options::new(Default::default(), 1e-12, 1e-12)).unwrap()
}

const C: f64 = 2000.0;
const G: f64 = 9.81;

/// A vertical rocket: 1000 kg, 750 kg of propellant at a constant 25 kg/s
/// (30 s), exhaust 2000 m/s, uniform gravity.
fn vertical_rocket() -> Particle {
    Particle::one_dimensional(0.0, 0.0, 1000.0)
        .dry_mass(250.0)
        .stream(MassStream::expel(
            "engine",
            RateLaw::Constant {
                rate_kg_s: 25.0,
                duration_s: 30.0,
            },
            StreamVelocity::Relative(Vec3::new(0.0, 0.0, -C)),
            750.0,
        ))
        .force(Force::UniformGravity { gravity_m_s2: G })
}

/// Index of a value called `name` in the values layout.
fn slot(model: &Augmented<varmass::model::ParticleSystem>, name: &str) -> usize {
    model.value_names().iter().position(|n| n == name).unwrap()
}

fn function(index: usize) -> Function {
    Arc::new(move |v: &[f64]| v[index])
}

#[test]
fn quantities_of_a_burning_rocket_are_its_thrust_rate_and_acceleration() {
    let mut system = vertical_rocket().build().unwrap();
    let names: Vec<String> = system.quantities().into_iter().map(|q| q.name).collect();
    let at = |n: &str| names.iter().position(|x| x == n).unwrap();
    let (t0, y0) = system.initial();
    let mut out = vec![0.0; names.len()];
    system.evaluate_quantities(t0, &y0, &mut out);
    // T = q c = 50 kN, a = T/m − g.
    assert!(rel(out[at("thrust")], 25.0 * C) < 1e-15);
    assert!(rel(out[at("thrust_engine")], 25.0 * C) < 1e-15);
    assert!(rel(out[at("rate_engine")], 25.0) < 1e-15);
    assert!(rel(out[at("a")], 25.0 * C / 1000.0 - G) < 1e-15);
    assert!(rel(out[at("force_gravity")], -1000.0 * G) < 1e-15);
    assert!(out[at("kinetic_energy")] == 0.0);
}

#[test]
fn an_integral_of_thrust_over_mass_is_the_ideal_delta_v() {
    let particle = vertical_rocket().stop_on("burnout");
    let base = particle.clone().build().unwrap();
    let probe = Augmented::new(base.clone(), vec![], vec![]).unwrap();
    let names = probe.value_names();
    let thrust = names.iter().position(|n| n == "thrust").unwrap();
    let m = names.iter().position(|n| n == "m").unwrap();
    // The integral sits after the state, so the quantities move by one.
    let integrand: Function = Arc::new(move |v: &[f64]| v[thrust + 1] / v[m]);
    let mut model = Augmented::new(
        base,
        vec![Integral {
            name: "ideal_dv".into(),
            unit: "m/s".into(),
            integrand,
            initial_value: 0.0,
        }],
        vec![],
    )
    .unwrap();
    assert_eq!(slot(&model, "thrust"), thrust + 1);
    let run = simulate(&mut model, &mut tight(), 100.0, &mut ()).unwrap();
    let i = slot(&model, "ideal_dv") - 1;
    // ∫ T/m dt = c ln(m0/mf) (8.25); with gravity, v = that − g t_b.
    let ideal = C * (1000.0f64 / 250.0).ln();
    assert!(rel(run.y[i], ideal) < 1e-10, "{} vs {ideal}", run.y[i]);
    assert!(rel(run.y[1], ideal - G * 30.0) < 1e-10);
}

#[test]
fn a_minimum_of_velocity_is_where_thrust_equals_weight() {
    // dv/dt = q c / m − g (8.18): a rocket too heavy to lift off
    // (m0 = 6000 kg, thrust q c = 50 kN) sinks faster until its mass falls
    // to m* = q c / g = 5096.84 kg at t* = (m0 − m*)/q, where v is least.
    let particle = Particle::one_dimensional(0.0, 0.0, 6000.0)
        .dry_mass(4000.0)
        .stream(MassStream::expel(
            "engine",
            RateLaw::Constant {
                rate_kg_s: 25.0,
                duration_s: 80.0,
            },
            StreamVelocity::Relative(Vec3::new(0.0, 0.0, -C)),
            2000.0,
        ))
        .force(Force::UniformGravity { gravity_m_s2: G });
    let base = particle.build().unwrap();
    let probe = Augmented::new(base.clone(), vec![], vec![]).unwrap();
    let p = slot(&probe, "v");
    let mut model = Augmented::new(
        base,
        vec![],
        vec![ScenarioEvent {
            name: "slowest".into(),
            trigger: EventTrigger::Extremum {
                function: function(p),
                extremum: Extremum::Minimum,
            },
            actions: vec![Action::Stop],
            limit: None,
        }],
    )
    .unwrap();
    let run = simulate(&mut model, &mut tight(), 200.0, &mut ()).unwrap();
    assert_eq!(
        run.stop,
        RunStop::Event {
            name: "slowest".into()
        }
    );
    let m_star = 25.0 * C / G;
    let t_star = (6000.0 - m_star) / 25.0;
    assert!(rel(run.t, t_star) < 1e-9, "t {} vs {t_star}", run.t);
    assert!(rel(run.y[2], m_star) < 1e-9);
}

#[test]
fn a_velocity_set_at_an_event_equals_a_second_run_from_that_state() {
    // A coasting body in 3-D: at t = 2 s its velocity is turned by
    // (vx, vz) := (vz, -vx). The run must equal a run from the turned state.
    let start = Particle::three_dimensional(Vec3::zeros(), Vec3::new(30.0, 0.0, 40.0), 2.0)
        .force(Force::UniformGravity { gravity_m_s2: G });
    let base = start.clone().build().unwrap();
    let probe = Augmented::new(base.clone(), vec![], vec![]).unwrap();
    let (vx, vz) = (slot(&probe, "vx"), slot(&probe, "vz"));
    let turn = ScenarioEvent {
        name: "turn".into(),
        trigger: EventTrigger::Time { time_s: 2.0 },
        actions: vec![
            Action::Set {
                variable: "vx".into(),
                value: function(vz),
            },
            Action::Set {
                variable: "vz".into(),
                value: Arc::new(move |v: &[f64]| -v[vx]),
            },
        ],
        limit: None,
    };
    let mut model = Augmented::new(base, vec![], vec![turn]).unwrap();
    let run = simulate(&mut model, &mut tight(), 5.0, &mut ()).unwrap();
    assert_eq!(model.actions_run().len(), 2);
    assert!(model.actions_run()[0].action.starts_with("set vx = "));
    // Closed form: ballistic to t = 2, then from the turned state.
    let (x2, z2) = (60.0, 80.0 - 0.5 * G * 4.0);
    let (vx2, vz2) = (40.0 - G * 2.0, -30.0);
    let dt = 3.0;
    let x = x2 + vx2 * dt;
    let z = z2 + vz2 * dt - 0.5 * G * dt * dt;
    assert!(rel(run.y[0], x) < 1e-12, "x {} vs {x}", run.y[0]);
    assert!(rel(run.y[2], z) < 1e-11, "z {} vs {z}", run.y[2]);
}

#[test]
fn a_parachute_opened_a_delay_after_apogee_reaches_its_terminal_speed() {
    // A 2 kg body thrown up at 50 m/s with a parachute (cd·S = 1 m², air
    // 1.2 kg/m³) switched off, opened 1.5 s after apogee: the descent
    // settles to v_t = sqrt(2 m g / (ρ cd S)).
    let chute = Force::Drag {
        drag_coefficient: 1.0,
        reference_area_m2: 1.0,
        density: Density::Constant { density_kg_m3: 1.2 },
        wind_m_s: Vec3::zeros(),
    };
    let base = Particle::one_dimensional(0.0, 50.0, 2.0)
        .force(Force::UniformGravity { gravity_m_s2: G })
        .named_force("chute", chute)
        .force_off("chute")
        .watch(Watch::apogee(false))
        .build()
        .unwrap();
    let open = ScenarioEvent {
        name: "deploy".into(),
        trigger: EventTrigger::After {
            event: "apogee".into(),
            delay_s: 1.5,
        },
        actions: vec![Action::Model(ModelAction::SetForceFactor {
            name: "chute".into(),
            factor: 1.0,
        })],
        limit: None,
    };
    let mut model = Augmented::new(base, vec![], vec![open]).unwrap();
    let run = simulate(&mut model, &mut tight(), 60.0, &mut ()).unwrap();
    let apogee = run.events.iter().find(|e| e.name == "apogee").unwrap();
    let deploy = run.events.iter().find(|e| e.name == "deploy").unwrap();
    assert!(rel(apogee.t, 50.0 / G) < 1e-10);
    assert!(rel(deploy.t, 50.0 / G + 1.5) < 1e-12, "{}", deploy.t);
    // Until the deployment, free fall: v = −g · 1.5.
    assert!(rel(deploy.y[1], -G * 1.5) < 1e-9);
    let terminal = (2.0 * 2.0 * G / 1.2f64).sqrt();
    assert!(
        rel(-run.y[1], terminal) < 1e-9,
        "{} vs {terminal}",
        run.y[1]
    );
    assert_eq!(model.actions_run().len(), 1);
}

#[test]
fn a_stream_started_by_an_event_and_a_mass_dropped_keep_tsiolkovsky() {
    // In free space: at t = 1 s drop 100 kg (velocity unchanged), then at
    // t = 2 s start the engine: Δv = c ln(m_after_drop / m_dry).
    let base = Particle::one_dimensional(0.0, 10.0, 1000.0)
        .dry_mass(150.0)
        .stream(MassStream {
            starts_active: false,
            ..MassStream::expel(
                "engine",
                RateLaw::Constant {
                    rate_kg_s: 50.0,
                    duration_s: 15.0,
                },
                StreamVelocity::Relative(Vec3::new(0.0, 0.0, -C)),
                750.0,
            )
        })
        .stop_on("burnout")
        .build()
        .unwrap();
    let events = vec![
        ScenarioEvent {
            name: "drop".into(),
            trigger: EventTrigger::Time { time_s: 1.0 },
            actions: vec![Action::Model(ModelAction::DropMass { mass_kg: 100.0 })],
            limit: None,
        },
        ScenarioEvent {
            name: "ignite".into(),
            trigger: EventTrigger::Time { time_s: 2.0 },
            actions: vec![Action::Model(ModelAction::StartStream("engine".into()))],
            limit: None,
        },
    ];
    let mut model = Augmented::new(base, vec![], events).unwrap();
    let run = simulate(&mut model, &mut tight(), 100.0, &mut ()).unwrap();
    assert!(rel(run.t, 17.0) < 1e-12);
    assert!(rel(run.y[2], 150.0) < 1e-12);
    let dv = C * (900.0f64 / 150.0).ln();
    assert!(
        rel(run.y[1], 10.0 + dv) < 1e-10,
        "{} vs {}",
        run.y[1],
        10.0 + dv
    );
}

#[test]
fn a_zero_event_that_stops_ends_the_run_there() {
    let base = Particle::one_dimensional(0.0, 20.0, 1.0)
        .force(Force::UniformGravity { gravity_m_s2: G })
        .build()
        .unwrap();
    let probe = Augmented::new(base.clone(), vec![], vec![]).unwrap();
    let x = slot(&probe, "x");
    let below = ScenarioEvent {
        name: "ten_metres".into(),
        trigger: EventTrigger::Zero {
            function: Arc::new(move |v: &[f64]| v[x] - 10.0),
            crossing: Crossing::Rising,
        },
        actions: vec![Action::Stop],
        limit: None,
    };
    let mut model = Augmented::new(base, vec![], vec![below]).unwrap();
    let run = simulate(&mut model, &mut tight(), 10.0, &mut ()).unwrap();
    // x = 20 t − g t²/2 = 10 on the way up.
    let t = (20.0 - (400.0f64 - 2.0 * G * 10.0).sqrt()) / G;
    assert!(rel(run.t, t) < 1e-12);
    assert!(rel(run.y[0], 10.0) < 1e-12);
}

#[test]
fn unknown_names_and_impossible_actions_are_refused() {
    let base = vertical_rocket().build().unwrap();
    let event = |actions: Vec<Action>| ScenarioEvent {
        name: "e".into(),
        trigger: EventTrigger::Time { time_s: 1.0 },
        actions,
        limit: None,
    };
    let bad = [
        event(vec![Action::Model(ModelAction::StartStream(
            "nozzle".into(),
        ))]),
        event(vec![Action::Model(ModelAction::SetForceFactor {
            name: "drag".into(),
            factor: 1.0,
        })]),
        event(vec![Action::Model(ModelAction::SetForceFactor {
            name: "gravity".into(),
            factor: -1.0,
        })]),
        event(vec![Action::Set {
            variable: "w".into(),
            value: Arc::new(|_: &[f64]| 0.0),
        }]),
    ];
    for e in bad {
        assert!(Augmented::new(base.clone(), vec![], vec![e]).is_err());
    }
    let follows_nothing = ScenarioEvent {
        name: "late".into(),
        trigger: EventTrigger::After {
            event: "nothing".into(),
            delay_s: 1.0,
        },
        actions: vec![],
        limit: None,
    };
    assert!(Augmented::new(base.clone(), vec![], vec![follows_nothing]).is_err());
    let taken = ScenarioEvent {
        name: "burnout".into(),
        trigger: EventTrigger::Time { time_s: 1.0 },
        actions: vec![],
        limit: None,
    };
    assert!(Augmented::new(base, vec![], vec![taken]).is_err());
}

/// Keeps the quantities delivered with each sample.
struct Keep(Vec<(f64, Vec<f64>)>);

impl ModelObserver for Keep {
    fn wants_quantities(&self) -> bool {
        true
    }
    fn sample(&mut self, t: f64, _y: &DynState, quantities: &[f64]) {
        self.0.push((t, quantities.to_vec()));
    }
}

#[test]
fn samples_carry_the_quantities_of_the_phase_they_belong_to() {
    // Thrust is q c while burning and 0 after burnout: the observer's copy
    // of the model follows the phases.
    let mut system = vertical_rocket().build().unwrap();
    let names: Vec<String> = system.quantities().into_iter().map(|q| q.name).collect();
    let thrust = names.iter().position(|n| n == "thrust").unwrap();
    let mut keep = Keep(Vec::new());
    let run = simulate_observed(&mut system, &mut tight(), 40.0, &mut keep).unwrap();
    let burnout = run.events.iter().find(|e| e.name == "burnout").unwrap();
    assert!(rel(burnout.quantities[thrust], 25.0 * C) < 1e-12);
    for (t, q) in &keep.0 {
        let expected = if *t < 30.0 { 25.0 * C } else { 0.0 };
        if (*t - 30.0).abs() > 1e-9 {
            assert_eq!(q[thrust], expected, "thrust at {t}");
        }
    }
    assert!(keep.0.iter().any(|(t, _)| *t > 30.0));
    let _ = run.y.as_slice();
}

#[test]
fn a_maximum_at_a_kink_between_phases_fires_at_the_transition() {
    // The climbing speed of the vertical rocket peaks at burnout (t = 30 s),
    // where dv/dt jumps from T/m − g > 0 to −g: no zero of dv/dt inside a
    // phase, a sign change across the transition.
    let base = vertical_rocket().build().unwrap();
    let probe = Augmented::new(base.clone(), vec![], vec![]).unwrap();
    let v = slot(&probe, "v");
    let fastest = ScenarioEvent::new(
        "fastest",
        EventTrigger::Extremum {
            function: function(v),
            extremum: Extremum::Maximum,
        },
    );
    let mut model = Augmented::new(base, vec![], vec![fastest]).unwrap();
    let run = simulate(&mut model, &mut tight(), 60.0, &mut ()).unwrap();
    let hits: Vec<_> = run.events.iter().filter(|e| e.name == "fastest").collect();
    assert_eq!(hits.len(), 1, "{:?}", run.events);
    assert_eq!(hits[0].t, 30.0);
    let v_burnout = C * 4f64.ln() - G * 30.0;
    assert!(rel(hits[0].y[1], v_burnout) < 1e-10);
}

#[test]
fn a_limited_event_fires_no_more_than_its_limit() {
    // x'' = −x from x = 1: x crosses 0 at π/2, 3π/2, 5π/2, ... The event
    // limited to 2 fires at the first two only.
    let spring: varmass::model::ForceFunction =
        Arc::new(|k: &varmass::model::Kinematics| Vec3::new(0.0, 0.0, -k.position_m.z));
    let base = Particle::one_dimensional(1.0, 0.0, 1.0)
        .force(Force::Custom(spring))
        .build()
        .unwrap();
    let probe = Augmented::new(base.clone(), vec![], vec![]).unwrap();
    let x = slot(&probe, "x");
    let crossing = |name: &str| {
        ScenarioEvent::new(
            name,
            EventTrigger::Zero {
                function: function(x),
                crossing: Crossing::Either,
            },
        )
    };
    let events = vec![crossing("limited").limit(2), crossing("every")];
    let mut model = Augmented::new(base, vec![], events).unwrap();
    let run = simulate(&mut model, &mut tight(), 10.0, &mut ()).unwrap();
    let times = |name: &str| -> Vec<f64> {
        run.events
            .iter()
            .filter(|e| e.name == name)
            .map(|e| e.t)
            .collect()
    };
    let limited = times("limited");
    let every = times("every");
    assert_eq!(limited.len(), 2);
    assert_eq!(every.len(), 3, "{every:?}");
    let half_pi = std::f64::consts::FRAC_PI_2;
    for (k, t) in every.iter().enumerate() {
        assert!(rel(*t, half_pi * (2 * k + 1) as f64) < 1e-10, "{t}");
    }
    for (a, b) in limited.iter().zip(&every) {
        assert!(rel(*a, *b) < 1e-10);
    }
}
