//! `[output] grid_step` is bounded by the values its samples give, not
//! only by their count: samples times the trajectory's columns (`t`, the
//! state, the model's quantities, the diagnostics) at most 2e7, so that a
//! fine grid over a 6-DOF flight's many columns is refused at its place
//! with the step that would do, instead of sampling for seconds and
//! writing gigabytes (a hang of the fuzzers).

use std::fs;

use crate::common::{example, repository, scratch, varmass_in};

#[test]
fn a_grid_of_too_many_values_is_refused_at_its_place() {
    let dir = scratch("grid-values");
    // The example's files named by absolute paths, so it runs from here.
    let data = format!("\"{}/data/", repository().join("examples/..").display());
    let text = fs::read_to_string(example("calisto"))
        .unwrap()
        .replace("\"../data/", &data)
        + "\n[output]\ngrid_step = 6e-5\n";
    let line = text.lines().count();
    fs::write(dir.join("fine.toml"), &text).unwrap();
    let ran = varmass_in(&dir, &["check", "fine.toml"]);
    assert_eq!(ran.code, 2, "{}", ran.stderr);
    assert!(
        ran.stderr.contains(&format!("fine.toml:{line}:13: a grid step of 6e-5 s gives 1.000e7 samples of 75 columns, 7.500e8 values")),
        "{}",
        ran.stderr
    );
    assert!(
        ran.stderr
            .contains("a grid step of at least 0.00225 s here"),
        "{}",
        ran.stderr
    );
    // The step it names is accepted.
    let text = text.replace("grid_step = 6e-5", "grid_step = 0.00225");
    fs::write(dir.join("coarser.toml"), &text).unwrap();
    let ran = varmass_in(&dir, &["check", "coarser.toml"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
}

#[test]
fn a_small_model_keeps_its_fine_grid() {
    // Two variables and no diagnostics: 3 columns, 6e6 samples, 1.8e7 values.
    let dir = scratch("grid-small");
    let text = "[scenario]\nkind = \"ode\"\n[ode]\nvariables = [\"x\", \"v\"]\ninitial = [1.0, 0.0]\nrhs = [\"v\", \"-x\"]\nspan = [0.0, 6.0]\n[output]\ngrid_step = 1e-6\n";
    fs::write(dir.join("small.toml"), text).unwrap();
    let ran = varmass_in(&dir, &["check", "small.toml"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
}
