//! The plots of `varmass mc --out DIR`: a scenario that is not a flight
//! gets the histograms of its first outputs and the running mean of the
//! first, as SVG and PNG, and no landing plot; a second run replaces the
//! folder, plots included. (A flight's three plots are checked with the
//! RocketPy comparison, `mc_against_rocketpy`.)

use std::fs;

use crate::common::{example, scratch, varmass_in};

#[test]
fn mc_out_draws_histograms_and_running_mean_of_a_scenario_without_landing() {
    let dir = scratch("mc_plots");
    let file = example("mc-tsiolkovsky");
    let args = [
        "mc",
        file.to_str().unwrap(),
        "--samples",
        "300",
        "--threads",
        "2",
        "--out",
        "out",
    ];
    for attempt in 0..2 {
        let ran = varmass_in(&dir, &args);
        assert_eq!(ran.code, 0, "run {attempt}: {}", ran.stderr);
        let out = dir.join("out");
        for stem in ["mc_histograms", "mc_running_mean"] {
            let png = fs::read(out.join(format!("{stem}.png"))).unwrap();
            assert!(
                png.starts_with(b"\x89PNG\r\n\x1a\n"),
                "{stem}.png is not a PNG"
            );
            let svg = fs::read_to_string(out.join(format!("{stem}.svg"))).unwrap();
            assert!(svg.contains("<svg") && svg.trim_end().ends_with("</svg>"));
            // The first output's name labels the plots.
            assert!(
                svg.contains("burnout.t"),
                "{stem}.svg has no label burnout.t"
            );
        }
        assert!(!out.join("mc_landing.svg").exists());
        assert!(!out.join("mc_landing.png").exists());
    }
}
