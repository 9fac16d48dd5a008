//! Tests of the plots: the histogram bins, and the files a flight's table
//! gets.

use super::*;
use crate::monte_carlo::columns::Cell;

#[test]
fn bins_cover_the_values_and_count_each_once() {
    let values: Vec<f32> = (0..400).map(|i| (i % 100) as f32 * 0.5).collect();
    let bins = bins(&values);
    assert_eq!(bins.len(), 20, "√400 bins");
    assert_eq!(bins.iter().map(|b| b.2).sum::<u64>(), 400);
    assert_eq!(bins[0].0, 0.0);
    assert!((bins[bins.len() - 1].1 - 49.5).abs() <= 1e-12 * 49.5);
    // 0, 0.5, ... 49.5 four times each, 2.475 wide bins: 5 values a bin
    // (the last holds its top edge too).
    assert!(bins.iter().all(|b| b.2 == 20), "{bins:?}");
    assert!(bins.windows(2).all(|w| w[0].1 == w[1].0));
    let one = super::bins(&[3.0; 7]);
    assert_eq!(one.iter().map(|b| b.2).sum::<u64>(), 7);
}

#[test]
fn a_flight_table_gets_histograms_landing_and_running_mean_files() {
    let names = [APOGEE, LANDING_EAST, LANDING_NORTH, LANDING_TIME];
    let nominal: Vec<_> = names
        .iter()
        .map(|n| (n.to_string(), String::new(), Cell::Number(0.0)))
        .collect();
    let columns = Columns::from_nominal(&nominal);
    let mut plots = McPlots::new(&columns, "test flight");
    assert_eq!(plots.histograms.len(), 5, "4 columns and the distance");
    for index in 0..200u64 {
        let t = index as f64;
        let outputs = vec![
            Cell::Number(3300.0 + 10.0 * (t * 0.7).sin()),
            Cell::Number(5.0 * (t * 1.3).cos()),
            Cell::Number(650.0 + 20.0 * (t * 0.9).sin()),
            if index == 7 {
                Cell::Empty
            } else {
                Cell::Number(298.0 + (t * 0.1).sin())
            },
        ];
        plots.add(&SampleRow {
            index,
            inputs: Vec::new(),
            failure: None,
            outputs,
            unlisted: Vec::new(),
        });
    }
    assert_eq!(
        plots.histograms[4].values.len(),
        199,
        "an empty cell is left out"
    );
    let folder = std::env::temp_dir().join(format!("varmass-plots-{}", std::process::id()));
    std::fs::create_dir_all(&folder).unwrap();
    let written = plots.draw(&folder).unwrap();
    let expected: Vec<String> = PLOT_STEMS
        .iter()
        .flat_map(|s| [format!("{s}.svg"), format!("{s}.png")])
        .collect();
    assert_eq!(written, expected);
    for name in &written {
        assert!(
            std::fs::metadata(folder.join(name)).unwrap().len() > 1000,
            "{name}"
        );
    }
    std::fs::remove_dir_all(&folder).unwrap();
}
