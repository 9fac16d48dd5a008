//! The plots of `varmass mc --out DIR`: a scenario that is not a flight
//! gets the histograms of its first outputs and the running mean of the
//! first, as SVG and PNG, and no landing plot; a second run replaces the
//! folder, plots included; `mc-merge` of two shards draws the single run's
//! plots, byte for byte. (A flight's three plots are checked with the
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

#[test]
fn mc_merge_of_shards_draws_the_single_runs_plots() {
    let dir = scratch("mc_plots_merge");
    let file = example("mc-tsiolkovsky");
    let file = file.to_str().unwrap();
    let run = |extra: &[&str]| {
        let mut args = vec!["mc", file, "--samples", "120", "--seed", "5"];
        args.extend_from_slice(extra);
        let ran = varmass_in(&dir, &args);
        assert_eq!(ran.code, 0, "{extra:?}: {}", ran.stderr);
    };
    run(&["--out", "single"]);
    run(&["--shard", "1/2", "--out", "p1"]);
    run(&["--shard", "2/2", "--out", "p2"]);
    let merged = varmass_in(&dir, &["mc-merge", "p1", "p2", "--out", "merged"]);
    assert_eq!(merged.code, 0, "{}", merged.stderr);
    for name in [
        "mc_histograms.svg",
        "mc_histograms.png",
        "mc_running_mean.svg",
        "mc_running_mean.png",
    ] {
        let single = fs::read(dir.join("single").join(name)).unwrap();
        let joined = fs::read(dir.join("merged").join(name)).unwrap();
        assert!(
            single == joined,
            "{name} of the merge differs from the single run's"
        );
    }
}
