//! The held attitude's right-hand side (theory (V.29)): under a canopy the
//! rigid body's integrator right-hand side takes a particle's shortcut
//! (ω = 0, nothing flowing: v̇ = F / m, everything else still), which must
//! give the general balance's (V.14)/(V.15) numbers to round-off, on the
//! Calisto flight's states under the drogue and under the main, and on
//! states moved from them (position, velocity, attitude).

use varmass::integrate::{DynState, OdeSystem, Options, Solver, State};
use varmass::model::simulate;

use crate::calisto::{calisto_with_parachutes, BENCH_TOLERANCE};

/// The shortcut's and the general path's derivatives at (t, y) agree to
/// round-off (1e-14 of each component's scale).
fn assert_same(system: &mut varmass::model::RigidBodySystem, t: f64, y: &DynState) {
    let mut fast = *y;
    system.rhs(t, y, &mut fast);
    let mut general = vec![f64::NAN; system.state_len()];
    system.general_rhs(t, y.as_slice(), &mut general);
    let scale = general.iter().fold(1.0_f64, |s, v| s.max(v.abs()));
    for (j, (a, b)) in fast.as_slice().iter().zip(&general).enumerate() {
        assert!(
            (a - b).abs() <= 1e-14 * scale,
            "component {j} at t = {t}: held shortcut {a} against general {b}"
        );
    }
}

#[test]
fn held_attitude_shortcut_matches_the_general_balance() {
    let mut built = calisto_with_parachutes().build().expect("Calisto builds");
    let mut solver = Solver::new(Options::new(
        Default::default(),
        BENCH_TOLERANCE,
        BENCH_TOLERANCE,
    ))
    .unwrap();
    // Under the drogue (apogee 25.9 s + 1.5 s) and under the main (800 m).
    for t_end in [60.0, 200.0] {
        let run = simulate(&mut built.model, &mut solver, t_end, &mut ()).expect("flies");
        let system = built.model.model_mut();
        let y = run.y;
        assert_same(system, run.t, &y);
        // Moved states: higher, faster sideways, another (unnormalised)
        // attitude quaternion.
        let mut moved = y;
        let s = moved.as_mut_slice();
        s[2] += 731.0;
        s[3] += 4.5;
        s[4] -= 2.25;
        s[5] *= 1.7;
        s[6] *= 1.01;
        s[7] += 0.1;
        s[9] -= 0.2;
        assert_same(system, run.t + 1.0, &moved);
    }
}
