//! Issue 4 (and 5): formulas evaluate without allocating, and a solve of an
//! `ode` scenario allocates the same whatever its number of steps (nothing
//! in the step loop). Counted with a global allocator that counts.

use varmass_cli::formula::{Formula, Namespace, Role};

use crate::counting;

use crate::counting::allocations;

// The tests share the counter: run them one after another in one test.
#[test]
fn formulas_and_solves_do_not_allocate_per_step() {
    formulas_evaluate_without_allocating();
    a_solve_allocates_the_same_for_any_number_of_steps();
}

fn formulas_evaluate_without_allocating() {
    let mut namespace = Namespace::new();
    for name in ["x", "y", "z", "vx", "vy", "vz", "m"] {
        namespace.push(name, Role::State).unwrap();
    }
    namespace.push_constant("c", 0.3).unwrap();
    namespace.push_constant("g", 9.81).unwrap();
    let texts = [
        "-c * vz * abs(vz) / m - g",
        "k0 * (1 - t / t_burn)",
        "min(x, y) + max(sqrt(abs(z)), 2e-3) * exp(-t) - ln(m) + sin(vx)^2 + cos(vy)",
        "atan2(y, x) + (x^2 + y^2 + z^2)^0.5",
        // Issue 9: conditionals, nested, and their unused branches.
        "if(x > 0, 1/x, 0) + if(vz < 0 and t < 3, if(m > 1, m, 2), sqrt(-vz))",
        "if(not (y >= 2 or z != 3), k0, -k0)",
    ];
    namespace.push_constant("k0", 2.0).unwrap();
    namespace.push_constant("t_burn", 10.0).unwrap();
    let formulas: Vec<Formula> = texts
        .iter()
        .map(|t| Formula::compile(t, &namespace).unwrap())
        .collect();
    let values = [0.5, 1.0, 2.0, 3.0, -1.0, 0.5, -2.0, 4.0];
    let mut sum = 0.0;
    let before = allocations();
    for _ in 0..1000 {
        for f in &formulas {
            sum += f.eval(std::hint::black_box(&values));
        }
    }
    let during = allocations() - before;
    assert!(sum.is_finite());
    assert_eq!(during, 0, "{during} allocations in 6000 evaluations");

    // A formula longer than exmex's 32 operands on the stack allocates:
    // measured here, documented in docs/scenarios.md.
    let long = (0..40)
        .map(|i| format!("{i}*x"))
        .collect::<Vec<_>>()
        .join(" + ");
    let long = Formula::compile(&long, &namespace).unwrap();
    let before = allocations();
    std::hint::black_box(long.eval(&values));
    eprintln!(
        "a formula of 80 operands: {} allocations per evaluation",
        allocations() - before
    );
}

fn scenario_text(t_end: f64) -> String {
    format!(
        r#"[scenario]
kind = "ode"
[parameters]
k = 4.0
[ode]
variables = ["x", "v"]
initial = [1.0, 0.0]
rhs = ["v", "-k * x"]
span = [0.0, {t_end}]
[[events]]
name = "zero"
when = "x"
[[events]]
name = "check"
at = 0.5
[integrator]
rtol = 1e-10
atol = 1e-10
"#
    )
}

fn allocations_of_a_solve(t_end: f64) -> (u64, u64) {
    let (count, warm, end) = counting::allocations_of_a_run(&scenario_text(t_end));
    assert_eq!(end.stats, warm.stats);
    (count, end.stats.steps_accepted)
}

fn a_solve_allocates_the_same_for_any_number_of_steps() {
    let (short, short_steps) = allocations_of_a_solve(1.0);
    let (long, long_steps) = allocations_of_a_solve(200.0);
    eprintln!("allocations per solve: {short} ({short_steps} steps), {long} ({long_steps} steps)");
    assert!(long_steps > 50 * short_steps);
    assert_eq!(short, long, "allocations grow with the number of steps");
}
