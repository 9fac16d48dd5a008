//! Issue 10 part 3 on the command line: a drag's `density = { model =
//! "isa" | "us1976" | "profile", ... }` flies a particle through the
//! standard atmospheres and the weather profiles of `data/weather/`, the
//! weather-profile CSV is read with its errors at the CSV's line and column
//! (exit code 2), and bad atmosphere tables are refused at their key.

use crate::common::{
    number, place, refused_at, relative, repository, run_json_with_weather, scratch, varmass_in,
    BELLA_LUI_WEATHER as BELLA_LUI,
};
use serde_json::Value;
use varmass::environment::Atmosphere;
use varmass_cli::kinds::laws::weather::read_weather_profile;

const NDRT: &str = "data/weather/ndrt_2020_weather_profile_2020-02-23T16Z.csv";

/// A 3-D particle thrown up and sideways with gravity and a drag of `density`.
fn thrown(density: &str) -> String {
    format!(
        "[scenario]\nkind = \"particle\"\n[particle]\ndimension = 3\nvelocity = [200.0, 0.0, 600.0]\n\
         mass = 2.0\nt_end = 200.0\nwatch = [\"apogee\"]\nstop_on = [\"impact\"]\n\
         [[particle.forces]]\ntype = \"gravity\"\ng = 9.81\n\
         [[particle.forces]]\ntype = \"drag\"\ndrag_coefficient = 0.5\narea = 0.01\ndensity = {density}\n\
         [integrator]\nrtol = 1e-11\natol = 1e-11\n"
    )
}

/// The apogee's height z and the density 2 q / vx² the drag saw there
/// (vz = 0 at the apogee, so |v_air|² = vx²).
fn apogee(summary: &Value) -> (f64, f64) {
    let events = summary["events"].as_array().unwrap();
    let top = events.iter().find(|e| e["name"] == "apogee").unwrap();
    let vx = number(top, "/state/vx");
    let q = number(top, "/diagnostics/dynamic_pressure");
    (number(top, "/state/z"), 2.0 * q / (vx * vx))
}

#[test]
fn a_particle_flies_through_the_standard_atmospheres() {
    let constant = run_json_with_weather("constant", &thrown("1.225"));
    let (z_constant, rho_constant) = apogee(&constant);
    assert!(relative(rho_constant, 1.225) < 1e-9);
    for (model, atmosphere, elevation) in [
        (
            "{ model = \"isa\", elevation = 407.0 }",
            Atmosphere::Isa,
            407.0,
        ),
        ("{ model = \"isa\" }", Atmosphere::Isa, 0.0),
        (
            "{ model = \"us1976\", elevation = \"2 * 500\" }",
            Atmosphere::Us1976,
            1000.0,
        ),
    ] {
        let summary = run_json_with_weather("standard", &thrown(model));
        let (z, rho) = apogee(&summary);
        let expected = atmosphere.air_state(z + elevation).density_kg_m3;
        assert!(
            relative(rho, expected) < 1e-9,
            "{model}: {rho} vs {expected}"
        );
        // Thinner air than 1.225 kg/m³ all the way up: a higher apogee.
        assert!(z > z_constant + 10.0, "{model}: {z} vs {z_constant}");
    }
    // Higher ground, thinner air, a higher apogee.
    let (low, _) = apogee(&run_json_with_weather(
        "low",
        &thrown("{ model = \"isa\" }"),
    ));
    let (high, _) = apogee(&run_json_with_weather(
        "high",
        &thrown("{ model = \"isa\", elevation = 2000.0 }"),
    ));
    assert!(high > low + 10.0, "{high} vs {low}");
}

#[test]
fn a_particle_flies_through_a_weather_profile() {
    let summary = run_json_with_weather(
        "profile",
        &thrown("{ model = \"profile\", file = \"weather.csv\", elevation = 407.0 }"),
    );
    let (z, rho) = apogee(&summary);
    let profile = read_weather_profile(&repository().join(BELLA_LUI)).unwrap();
    let expected = profile.air_state(z + 407.0).density_kg_m3;
    assert!(relative(rho, expected) < 1e-9, "{rho} vs {expected}");
}

#[test]
fn the_bundled_weather_profiles_read_and_are_sane() {
    let bella = read_weather_profile(&repository().join(BELLA_LUI)).unwrap();
    assert_eq!(bella.nodes().len(), 14);
    assert_eq!(bella.nodes()[0].height_m, 240.507);
    assert_eq!(bella.nodes()[13].pressure_pa, 60_000.0);
    // The notebook's surface values at 407 m: 980.43 hPa, 286.63 K,
    // 1.192 kg/m³, 339.39 m/s.
    let air = bella.air_state(407.0);
    assert!((air.pressure_pa - 98_043.0).abs() < 0.5, "{air:?}");
    assert!((air.temperature_k - 286.63).abs() < 0.005);
    assert!((air.density_kg_m3 - 1.192).abs() < 5e-4);
    assert!((air.speed_of_sound_m_s - 339.39).abs() < 0.005);
    let ndrt = read_weather_profile(&repository().join(NDRT)).unwrap();
    for profile in [&bella, &ndrt] {
        let lowest = profile.nodes()[0];
        // Near the ground: near the ISA's pressure and density there.
        let isa = Atmosphere::Isa.air_state(lowest.height_m);
        assert!(relative(lowest.pressure_pa, isa.pressure_pa) < 0.03);
        assert!((250.0..300.0).contains(&lowest.temperature_k));
        assert!(
            relative(
                profile.air_state(lowest.height_m).density_kg_m3,
                isa.density_kg_m3
            ) < 0.06
        );
        for n in profile.nodes() {
            assert!(n.wind_east_m_s.abs() < 60.0 && n.wind_north_m_s.abs() < 60.0);
        }
    }
}

/// Writes a scenario reading `csv` and expects exit code 2 at
/// `weather.csv:line:column` with `needle`.
fn csv_refused_at(csv: &str, line: usize, column: usize, needle: &str) {
    let dir = scratch("csv");
    std::fs::write(
        dir.join("s.toml"),
        thrown("{ model = \"profile\", file = \"weather.csv\" }"),
    )
    .unwrap();
    std::fs::write(dir.join("weather.csv"), csv).unwrap();
    for command in ["check", "run"] {
        let ran = varmass_in(&dir, &[command, "s.toml"]);
        assert_eq!(ran.code, 2, "{}", ran.stderr);
        let place = format!("weather.csv:{line}:{column}: ");
        assert!(
            ran.stderr.contains(&place),
            "expected {place} in:\n{}",
            ran.stderr
        );
        assert!(
            ran.stderr.contains(needle),
            "expected {needle} in:\n{}",
            ran.stderr
        );
        assert!(!ran.stderr.contains("panicked"), "{}", ran.stderr);
    }
}

const HEADER: &str =
    "# a comment\nheight_asl_m,pressure_pa,temperature_k,wind_u_east_mps,wind_v_north_mps\n";

#[test]
fn bad_weather_csvs_are_refused_at_their_line_and_column() {
    let good = "0.0,101325,288.15,0,0\n";
    csv_refused_at(
        &format!("{HEADER}{good}500.0,95000,x,0,0\n"),
        4,
        13,
        "not a number",
    );
    csv_refused_at(
        &format!("{HEADER}{good}500.0,-5,280,0,0\n"),
        4,
        7,
        "must be positive",
    );
    csv_refused_at(
        &format!("{HEADER}{good}0.0,95000,280,0,0\n"),
        4,
        1,
        "not above",
    );
    csv_refused_at(
        &format!("{HEADER}{good}500.0,95000,280,0\n"),
        4,
        1,
        "4 fields",
    );
    csv_refused_at(&format!("{HEADER}{good}"), 3, 1, "at least 2");
    csv_refused_at(
        "height_asl_m,pressure_pa,temperature_k,wind_u_east_mps\n0,1,1,1\n",
        1,
        1,
        "no column `wind_v_north_mps`",
    );
}

#[test]
fn bad_atmosphere_tables_are_refused_at_their_key() {
    for (tag, density, at, needle) in [
        (
            "missing",
            "{ model = \"profile\", file = \"missing.csv\" }",
            "\"missing.csv\"",
            "cannot read the weather profile",
        ),
        (
            "elevation",
            "{ model = \"isa\", elevation = \"nope\" }",
            "nope",
            "nope",
        ),
        ("model", "{ model = \"mars\" }", "\"mars\"", "isa"),
        (
            "key",
            "{ model = \"isa\", file = \"w.csv\" }",
            "file",
            "file",
        ),
    ] {
        let text = thrown(density);
        let (line, column) = place(&text, at);
        refused_at(tag, &text, line, column, &[needle]);
    }
}
