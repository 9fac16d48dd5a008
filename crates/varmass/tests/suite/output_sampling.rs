//! Issue 2: output at every step, on a grid of times (points exactly at step
//! ends and inside steps), and at events only; the dense output is built
//! only for the steps that need it.

use varmass::integrate::{
    Crossing, EventSpec, Method, OdeSystem, Options, OutputMode, Recorder, Solver, StopReason,
};

/// x'' = -x, x(0) = 1, with an optional terminal event x = -0.5 (falling,
/// at t = 2 pi / 3).
struct Oscillator {
    terminal: bool,
}

impl OdeSystem for Oscillator {
    type State = [f64; 2];
    fn rhs(&mut self, _t: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        *dydt = [y[1], -y[0]];
    }
    fn event_count(&self) -> usize {
        usize::from(self.terminal)
    }
    fn event_spec(&self, _index: usize) -> EventSpec {
        EventSpec::state(Crossing::Falling, true)
    }
    fn event_value(&mut self, _index: usize, _t: f64, y: &[f64; 2]) -> f64 {
        y[0] + 0.5
    }
}

fn x_error(t: f64, y: &[f64; 2]) -> f64 {
    (y[0] - t.cos()).abs().max((y[1] + t.sin()).abs())
}

#[test]
fn every_step_output_has_the_start_and_every_step_end() {
    let mut solver = Solver::new(Options::new(Method::Dop853, 1e-10, 1e-10)).unwrap();
    let mut rec = Recorder::every_step();
    let out = solver
        .solve(
            &mut Oscillator { terminal: false },
            0.0,
            [1.0, 0.0],
            10.0,
            &mut rec,
        )
        .unwrap();
    assert_eq!(rec.samples.len() as u64, out.stats.steps_accepted + 1);
    assert_eq!(rec.samples[0], (0.0, [1.0, 0.0]));
    assert_eq!(*rec.samples.last().unwrap(), (out.t, out.y));
    assert!(rec.samples.windows(2).all(|w| w[1].0 > w[0].0));
    for (t, y) in &rec.samples {
        assert!(x_error(*t, y) < 1e-9, "t = {t}");
    }
    assert!(rec.events.is_empty());
    // Ending on a terminal event: the last sample is the event.
    let mut rec = Recorder::every_step();
    let out = solver
        .solve(
            &mut Oscillator { terminal: true },
            0.0,
            [1.0, 0.0],
            10.0,
            &mut rec,
        )
        .unwrap();
    assert_eq!(out.stop, StopReason::Event { index: 0 });
    assert_eq!(rec.events.len(), 1);
    assert_eq!(
        *rec.samples.last().unwrap(),
        (rec.events[0].t, rec.events[0].y)
    );
    // The start, every step end before the event's step, and the event.
    assert_eq!(rec.samples.len() as u64, out.stats.steps_accepted + 1);
}

#[test]
fn grid_output_hits_step_ends_exactly_and_interpolates_inside_steps() {
    // Fixed steps of 0.25 s: the step ends are exact binary fractions.
    let h = 0.25;
    for method in [Method::Dop853, Method::Dopri5, Method::Rk4] {
        let mut solver = Solver::new(Options::fixed(method, h)).unwrap();
        let mut steps = Recorder::every_step();
        solver
            .solve(
                &mut Oscillator { terminal: false },
                0.0,
                [1.0, 0.0],
                2.0,
                &mut steps,
            )
            .unwrap();
        // Before the start and after the end: ignored.
        let grid = vec![-1.0, 0.0, 0.1, 0.25, 0.5, 0.6, 1.0, 1.3, 2.0, 2.5];
        let mut rec = Recorder::on_grid(grid.clone());
        let out = solver
            .solve(
                &mut Oscillator { terminal: false },
                0.0,
                [1.0, 0.0],
                2.0,
                &mut rec,
            )
            .unwrap();
        let times: Vec<f64> = rec.samples.iter().map(|s| s.0).collect();
        assert_eq!(times, grid[1..9].to_vec(), "{method:?}");
        let bound = match method {
            Method::Dop853 => 1e-9,
            Method::Dopri5 => 1e-6,
            Method::Rk4 => 1e-4,
            Method::Rodas => unreachable!("not in this test"),
        };
        for (t, y) in &rec.samples {
            if let Some((_, y_step)) = steps.samples.iter().find(|s| s.0 == *t) {
                // At a step end the sample is the step's own value, not an
                // interpolation.
                assert_eq!(y, y_step, "{method:?} at t = {t}");
            } else {
                assert!(x_error(*t, y) < bound, "{method:?} at t = {t}");
            }
        }
        assert_eq!(*rec.samples.last().unwrap(), (out.t, out.y));
    }
}

#[test]
fn dense_output_is_built_only_for_steps_that_need_it() {
    // DOP853 pays 3 evaluations for the dense output of a step, and only in
    // steps with a grid time (or an event) inside; DOPRI5's costs none.
    let h = 0.25;
    let run = |method: Method, grid: Vec<f64>| {
        let mut solver = Solver::new(Options::fixed(method, h)).unwrap();
        let mut rec = Recorder::on_grid(grid);
        let out = solver
            .solve(
                &mut Oscillator { terminal: false },
                0.0,
                [1.0, 0.0],
                2.0,
                &mut rec,
            )
            .unwrap();
        out.stats.rhs_evals
    };
    let bare = run(Method::Dop853, vec![]);
    assert_eq!(bare, 1 + 8 * 12);
    assert_eq!(run(Method::Dop853, vec![0.0, 0.5, 1.0, 2.0]), bare);
    // Three steps with points inside, two of them in the second step.
    assert_eq!(run(Method::Dop853, vec![0.1, 0.3, 0.4, 1.9]), bare + 3 * 3);
    let bare5 = run(Method::Dopri5, vec![]);
    assert_eq!(run(Method::Dopri5, vec![0.1, 0.3, 0.4, 1.9]), bare5);
}

#[test]
fn grid_output_runs_backwards_too() {
    let mut solver = Solver::new(Options::new(Method::Dop853, 1e-10, 1e-10)).unwrap();
    let grid: Vec<f64> = (0..=20).rev().map(|k| 0.5 * k as f64).collect();
    let mut rec = Recorder::on_grid(grid.clone());
    let y10 = [10f64.cos(), -10f64.sin()];
    solver
        .solve(
            &mut Oscillator { terminal: false },
            10.0,
            y10,
            0.0,
            &mut rec,
        )
        .unwrap();
    let times: Vec<f64> = rec.samples.iter().map(|s| s.0).collect();
    assert_eq!(times, grid);
    for (t, y) in &rec.samples {
        assert!(x_error(*t, y) < 1e-9, "t = {t}");
    }
}

#[test]
fn events_only_output_records_no_samples() {
    let mut solver = Solver::new(Options::new(Method::Dop853, 1e-10, 1e-10)).unwrap();
    let mut rec = Recorder::events_only();
    assert_eq!(rec.mode, OutputMode::EventsOnly);
    let out = solver
        .solve(
            &mut Oscillator { terminal: true },
            0.0,
            [1.0, 0.0],
            10.0,
            &mut rec,
        )
        .unwrap();
    assert!(rec.samples.is_empty());
    assert_eq!(rec.events.len(), 1);
    let event = rec.events[0];
    assert!(event.terminal);
    assert_eq!((event.t, event.y), (out.t, out.y));
    let exact = 2.0 * std::f64::consts::PI / 3.0;
    // Located on a solution accurate to about the tolerance.
    assert!((event.t - exact).abs() < 1e-9 * exact);
    // A grid recorder reports the event too, and the grid stops there.
    let mut rec = Recorder::on_grid(vec![1.0, 2.0, 3.0]);
    solver
        .solve(
            &mut Oscillator { terminal: true },
            0.0,
            [1.0, 0.0],
            10.0,
            &mut rec,
        )
        .unwrap();
    let times: Vec<f64> = rec.samples.iter().map(|s| s.0).collect();
    assert_eq!(times, vec![1.0, 2.0]);
    assert_eq!(rec.events.len(), 1);
}
