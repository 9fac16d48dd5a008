//! Issue 4 (review): `[output] plot` lists at most 8 quantities, each once;
//! a 9th entry or a repeated one is refused with exit code 2 at its place,
//! instead of being dropped silently.

use std::fs;

use crate::common::{scratch, varmass_in};

/// An ODE of ten variables whose `[output] plot` is `plot`.
fn scenario(plot: &[&str]) -> String {
    let names: Vec<String> = (0..10).map(|i| format!("\"q{i}\"")).collect();
    let list: Vec<String> = plot.iter().map(|n| format!("\"{n}\"")).collect();
    format!(
        "[scenario]\nkind = \"ode\"\n[ode]\nvariables = [{}]\ninitial = [{}]\nrhs = [{}]\nspan = [0.0, 1.0]\n[output]\nplot = [{}]\n",
        names.join(", "),
        ["1.0"; 10].join(", "),
        ["\"0\""; 10].join(", "),
        list.join(", ")
    )
}

/// The line and column of the `n`th (from 1) string of the plot list.
fn entry_place(text: &str, n: usize) -> (usize, usize) {
    let line_index = text.lines().position(|l| l.starts_with("plot =")).unwrap();
    let line = text.lines().nth(line_index).unwrap();
    let offset = line.match_indices('"').nth(2 * (n - 1)).unwrap().0;
    (line_index + 1, line[..offset].chars().count() + 1)
}

#[test]
fn a_ninth_plot_entry_is_refused() {
    let dir = scratch("plot-nine");
    let nine = ["q0", "q1", "q2", "q3", "q4", "q5", "q6", "q7", "q8"];
    let text = scenario(&nine);
    fs::write(dir.join("s.toml"), &text).unwrap();
    let (line, column) = entry_place(&text, 9);
    for command in [&["check", "s.toml"][..], &["run", "s.toml", "--out", "out"]] {
        let ran = varmass_in(&dir, command);
        assert_eq!(ran.code, 2, "{}", ran.stderr);
        assert!(
            ran.stderr
                .starts_with(&format!("error: s.toml:{line}:{column}: ")),
            "{}",
            ran.stderr
        );
        assert!(ran.stderr.contains("at most 8"), "{}", ran.stderr);
    }
    assert!(!dir.join("out").exists());
    // Eight are drawn, each in its panel.
    fs::write(dir.join("s.toml"), scenario(&nine[..8])).unwrap();
    let ran = varmass_in(&dir, &["run", "s.toml", "--out", "out"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let svg = fs::read_to_string(dir.join("out/plot.svg")).unwrap();
    for name in &nine[..8] {
        assert!(svg.contains(name), "{name} is not drawn");
    }
    assert!(!svg.contains("q8") && !svg.contains("q9"));
}

#[test]
fn a_repeated_plot_entry_is_refused_naming_both() {
    let dir = scratch("plot-twice");
    let text = scenario(&["q0", "q1", "q0"]);
    fs::write(dir.join("s.toml"), &text).unwrap();
    let (line, column) = entry_place(&text, 3);
    let ran = varmass_in(&dir, &["check", "s.toml"]);
    assert_eq!(ran.code, 2, "{}", ran.stderr);
    assert!(
        ran.stderr
            .starts_with(&format!("error: s.toml:{line}:{column}: ")),
        "{}",
        ran.stderr
    );
    assert!(
        ran.stderr
            .contains("`q0` is plotted twice (entries 1 and 3"),
        "{}",
        ran.stderr
    );
}
