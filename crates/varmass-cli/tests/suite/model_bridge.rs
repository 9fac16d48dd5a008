//! Issue 4: a library model (here the first Tsiolkovsky problem, a particle
//! with an expelled stream) runs through the command line's plumbing: the
//! scenario's events appended to the model's, the phase driver, named
//! events in time order, the end as the summary needs it.

use varmass::integrate::{Crossing, Options};
use varmass::math::Vec3;
use varmass::model::{MassStream, Particle, RateLaw, StreamVelocity};
use varmass_cli::formula::{Formula, Namespace, Role};
use varmass_cli::kinds::model::{run_model, WithUserEvents};
use varmass_cli::simulation::{
    Quantity, RunObserver, RunSettings, Scope, Trigger, UserEvent, UserEvents,
};

#[derive(Default)]
struct Collect {
    samples: usize,
    events: Vec<(String, f64, Vec<f64>)>,
}

impl RunObserver for Collect {
    fn wants_samples(&self) -> bool {
        true
    }
    fn sample(&mut self, _t: f64, _state: &[f64], _quantities: &[f64]) {
        self.samples += 1;
    }
    fn event(&mut self, name: &str, t: f64, state: &[f64], _quantities: &[f64]) {
        self.events.push((name.to_string(), t, state.to_vec()));
    }
}

const W: f64 = 2000.0;
const ALPHA: f64 = 0.05;

fn relative(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

fn user_events(terminal_at: Option<f64>) -> UserEvents {
    let mut namespace = Namespace::new();
    for name in ["x", "v", "m"] {
        namespace.push(name, Role::State).unwrap();
    }
    namespace.push_constant("m_half", 500.0).unwrap();
    let mut events = vec![UserEvent {
        name: "half_mass".into(),
        trigger: Trigger::Zero {
            formula: Box::new(Formula::compile("m - m_half", &namespace).unwrap()),
            crossing: Crossing::Falling,
        },
        terminal: false,
        actions: Vec::new(),
        limit: None,
    }];
    if let Some(t) = terminal_at {
        events.push(UserEvent {
            name: "enough".into(),
            trigger: Trigger::At(t),
            terminal: true,
            actions: Vec::new(),
            limit: None,
        });
    }
    UserEvents {
        events,
        scope: Scope::new(3, 0),
    }
}

fn rocket() -> varmass::model::ParticleSystem {
    Particle::one_dimensional(0.0, 0.0, 1000.0)
        .dry_mass(250.0)
        .stream(MassStream::expel(
            "engine",
            RateLaw::Exponential { alpha_per_s: ALPHA },
            StreamVelocity::Relative(Vec3::new(0.0, 0.0, -W)),
            750.0,
        ))
        .stop_on("burnout")
        .build()
        .unwrap()
}

fn settings() -> RunSettings {
    RunSettings {
        options: Options::new(Default::default(), 1e-12, 1e-12),
        grid_step_s: None,
    }
}

fn variables() -> Vec<Quantity> {
    vec![
        Quantity::new("x", "m"),
        Quantity::new("v", "m/s"),
        Quantity::new("m", "kg"),
    ]
}

#[test]
fn model_events_and_user_events_come_named_in_time_order() {
    let events = user_events(None);
    let mut model = WithUserEvents::new(rocket(), &events);
    let mut observer = Collect::default();
    let end = run_model(&mut model, 1000.0, &variables(), &settings(), &mut observer).unwrap();
    let names: Vec<&str> = observer.events.iter().map(|e| e.0.as_str()).collect();
    assert_eq!(names, ["half_mass", "burnout"]);
    assert!(relative(observer.events[0].1, 2f64.ln() / ALPHA) < 1e-9);
    assert!(relative(observer.events[0].2[2], 500.0) < 1e-9);
    let t_burnout = 4f64.ln() / ALPHA;
    assert_eq!(end.stop, "burnout");
    assert!(relative(end.t, t_burnout) < 1e-9);
    assert!(relative(end.state[1], W * 4f64.ln()) < 1e-9);
    assert!(observer.samples > 5);
    assert!(end.stats.rhs_evals > 0);
}

#[test]
fn a_terminal_user_event_ends_a_model_run() {
    let events = user_events(Some(20.0));
    let mut model = WithUserEvents::new(rocket(), &events);
    let mut observer = Collect::default();
    let end = run_model(&mut model, 1000.0, &variables(), &settings(), &mut observer).unwrap();
    assert_eq!(end.stop, "enough");
    assert_eq!(end.t, 20.0);
    let names: Vec<&str> = observer.events.iter().map(|e| e.0.as_str()).collect();
    assert_eq!(names, ["half_mass", "enough"]);
    assert!(relative(end.state[2], 1000.0 * (-ALPHA * 20.0).exp()) < 1e-9);
    // It runs again from the start.
    let again = run_model(
        &mut model,
        1000.0,
        &variables(),
        &settings(),
        &mut Collect::default(),
    )
    .unwrap();
    assert_eq!(again, end);
}
