//! Issue 13: a stiff problem (van der Pol with ε = 1e-6, μ = 1e6) that
//! DOP853 cannot finish in 100 000 steps fails saying the problem looks
//! stiff and what to try, and `method = "rodas"` solves it to the test
//! set's reference; `stiff_method` takes a method name and refuses RK4.

use std::fs;

use crate::common::{number, refused_at, relative, run_json_text, scratch, varmass_in};

const VAN_DER_POL: &str = r#"[scenario]
name = "van-der-pol"
kind = "ode"

[ode]
variables = ["x", "v"]
initial = [2.0, 0.0]
rhs = ["v", "((1 - x * x) * v - x) / 1e-6"]
span = [0.0, 2.0]

[integrator]
method = "dop853"
rtol = 1e-6
atol = 1e-6
"#;

#[test]
fn van_der_pol_under_dop853_says_the_problem_looks_stiff_and_rodas_solves_it() {
    let dir = scratch("stiff-vdp");
    fs::write(dir.join("s.toml"), VAN_DER_POL).unwrap();
    let ran = varmass_in(&dir, &["run", "s.toml"]);
    assert_eq!(ran.code, 1, "{}", ran.stderr);
    assert!(
        ran.stderr
            .contains("more than 100000 steps: the problem looks stiff; try method = \"rodas\""),
        "{}",
        ran.stderr
    );
    let rodas = VAN_DER_POL.replace("method = \"dop853\"", "method = \"rodas\"");
    let s = run_json_text("stiff-vdp-rodas", &rodas);
    // The test set's reference at t = 2 (RADAU in extended precision).
    let end = &s["final"];
    assert!(relative(number(end, "/state/x"), 1.706167732170483) < 1e-5);
    assert!(relative(number(end, "/state/v"), -0.8928097010247975) < 1e-5);
    assert!(number(&s, "/stats/steps_accepted") < 1500.0);
}

#[test]
fn stiff_method_takes_a_method_and_refuses_rk4() {
    let with = |value: &str| {
        VAN_DER_POL.replace(
            "rtol = 1e-6\n",
            &format!("rtol = 1e-6\nstiff_method = {value}\n"),
        )
    };
    let text = with("\"rk4\"");
    let (line, column) = crate::common::place(&text, "\"rk4\"");
    refused_at("stiff-rk4", &text, line, column, &["no error estimate"]);
    let text = with("\"radau\"");
    let (line, column) = crate::common::place(&text, "\"radau\"");
    refused_at("stiff-radau", &text, line, column, &["rodas"]);
}
