//! Issue 4 (and 5): a solve of a `rigid_body` scenario whose rate law, jet
//! velocity, moment, force and watch are formulas, and of a `drum`
//! scenario, allocates the same whatever its number of steps (nothing in
//! the step loop). Counted with a global allocator that counts.

use crate::counting;

fn rigid(t_end: f64) -> String {
    format!(
        r#"[scenario]
kind = "rigid_body"

[rigid_body]
support = {{ type = "free", position = [0, 0, 0], velocity = [1, 0, 0] }}
t_end = {t_end}
angular_velocity = [0.3, -0.2, 2.0]

[rigid_body.dry]
mass = 10.0
centre_of_mass = [0, 0, 0.1]
principal_moments = [2.0, 3.0, 4.0]

[[rigid_body.elements]]
name = "tank"
centre = [0, 0.2, 0]
mass = 5.0
inertia = {{ law = "solid_cylinder", radius = 0.2, length = 0.5, axis = [0, 0, 1] }}

[[rigid_body.streams]]
name = "jet"
kind = "expel"
element = "tank"
rate = "0.001 * m_tank * (1 + 0.1 * sin(t))"
velocity = {{ relative = ["0", "0", "-100 - 0.1 * omega_z"] }}
point = [0, 0.2, -0.5]

[[rigid_body.moments]]
formula = ["-0.01 * omega_x", "-0.01 * omega_y", "0.02 * cos(t)"]

[[rigid_body.forces]]
type = "formula"
force = ["0", "0", "-9.81 * m"]

[[rigid_body.watches]]
name = "never"
when = "omega_z - 1000"

[[events]]
name = "also_never"
when = "m_tank + 1"

[integrator]
rtol = 1e-10
atol = 1e-10
"#
    )
}

fn drum(t_end: f64) -> String {
    format!(
        r#"[scenario]
kind = "drum"

[drum]
rope_mass = 2.0
rope_length = 10.0
drum_radius = 0.1
drum_inertia = 0.06
initial_angle = 1.0
t_end = {t_end}

[integrator]
rtol = 1e-12
atol = 1e-12
"#
    )
}

fn allocations_of_a_solve(text: &str) -> (u64, u64) {
    let (count, warm, end) = counting::allocations_of_a_run(text);
    assert_eq!(end.stats, warm.stats);
    assert_eq!(end.stop, "end_time");
    (count, end.stats.steps_accepted)
}

// The checks share the counter: one after another in one test.
#[test]
fn rigid_and_drum_solves_do_not_allocate_per_step() {
    for (label, short, long, factor) in [
        ("rigid_body", rigid(1.0), rigid(200.0), 50),
        ("drum", drum(2.0), drum(9.0), 2),
    ] {
        let (few, few_steps) = allocations_of_a_solve(&short);
        let (many, many_steps) = allocations_of_a_solve(&long);
        eprintln!(
            "{label}: allocations per solve: {few} ({few_steps} steps), {many} ({many_steps} steps)"
        );
        assert!(
            many_steps > factor * few_steps,
            "{label}: {few_steps} vs {many_steps}"
        );
        assert_eq!(
            few, many,
            "{label}: allocations grow with the number of steps"
        );
    }
}
