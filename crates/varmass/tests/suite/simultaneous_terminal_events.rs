//! Issue 2: events at the instant of a terminal event are reported with it,
//! whatever their order in the system (they would not be seen again after a
//! restart there).

use varmass::integrate::{Crossing, EventSpec, OdeSystem, Options, Recorder, Solver, StopReason};

/// x' = -1 from x = 1: events on x (terminal or not) and on 2x, both zero at t = 1.
struct Two {
    terminal_first: bool,
}

impl OdeSystem for Two {
    type State = [f64; 1];
    fn rhs(&mut self, _t: f64, _y: &[f64; 1], dydt: &mut [f64; 1]) {
        dydt[0] = -1.0;
    }
    fn event_count(&self) -> usize {
        2
    }
    fn event_spec(&self, index: usize) -> EventSpec {
        EventSpec::state(Crossing::Falling, (index == 0) == self.terminal_first)
    }
    fn event_value(&mut self, index: usize, _t: f64, y: &[f64; 1]) -> f64 {
        if index == 0 {
            y[0]
        } else {
            2.0 * y[0]
        }
    }
}

#[test]
fn events_simultaneous_with_a_terminal_one_are_all_reported() {
    for terminal_first in [true, false] {
        let mut solver = Solver::new(Options::new(Default::default(), 1e-10, 1e-10)).unwrap();
        let mut rec = Recorder::events_only();
        let out = solver
            .solve(&mut Two { terminal_first }, 0.0, [1.0], 5.0, &mut rec)
            .unwrap();
        let terminal = if terminal_first { 0 } else { 1 };
        assert_eq!(out.stop, StopReason::Event { index: terminal });
        assert_eq!(
            rec.events.len(),
            2,
            "terminal first: {terminal_first}: {:?} {out:?}",
            rec.events
        );
        for e in &rec.events {
            assert!((e.t - 1.0).abs() < 1e-12, "{e:?}");
        }
    }
}
