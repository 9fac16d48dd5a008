//! Issue 10 part 3 on the command line: a drag's `wind = { profile =
//! "weather.csv" }` or `wind = { heights, east, north }` (heights above sea
//! level, `elevation` defaulting to the density's) and the gravity `type =
//! "somigliana"`: a particle falling through the Bella Lui weather
//! profile drifts the way the profile's wind blows, exactly as with the
//! same wind given as a table; the old constant `wind` vector still works;
//! bad input is refused at its place with exit code 2.

use crate::common::{
    number, place, refused_at, relative, repository, run_json_with_weather,
    BELLA_LUI_WEATHER as BELLA_LUI,
};
use serde_json::Value;
use varmass::environment::{Atmosphere, SiteAtmosphere, Somigliana};
use varmass_cli::kinds::laws::weather::read_weather_profile;

const ELEVATION_M: f64 = 407.0;
const DROP_HEIGHT_M: f64 = 2000.0;
const MASS_KG: f64 = 1.0;
const DRAG_COEFFICIENT: f64 = 1.0;
const AREA_M2: f64 = 0.1;
const LATITUDE_DEG: f64 = 47.2;

/// A 3-D particle dropped at rest from 2000 m above a ground at 407 m,
/// with Somigliana gravity and a drag in the profile's air and `wind`.
fn dropped(wind: &str) -> String {
    format!(
        "[scenario]\nkind = \"particle\"\n[particle]\ndimension = 3\n\
         position = [0.0, 0.0, {DROP_HEIGHT_M}]\nvelocity = [0.0, 0.0, 0.0]\nmass = {MASS_KG}\n\
         t_end = 1000.0\nstop_on = [\"impact\"]\n\
         [[particle.forces]]\ntype = \"somigliana\"\nlatitude = {LATITUDE_DEG}\nelevation = {ELEVATION_M}\n\
         [[particle.forces]]\ntype = \"drag\"\ndrag_coefficient = {DRAG_COEFFICIENT}\narea = {AREA_M2}\n\
         density = {{ model = \"profile\", file = \"weather.csv\", elevation = {ELEVATION_M} }}\n\
         wind = {wind}\n\
         [integrator]\nrtol = 1e-10\natol = 1e-10\n"
    )
}

/// The horizontal drift (x east, y north) at the impact, m.
fn drift(summary: &Value) -> (f64, f64) {
    (
        number(summary, "/final/state/x"),
        number(summary, "/final/state/y"),
    )
}

/// The profile's nodes as a `{ heights, east, north }` table.
fn profile_as_table(elevation: Option<f64>) -> String {
    let profile = read_weather_profile(&repository().join(BELLA_LUI)).unwrap();
    let list = |f: &dyn Fn(&varmass::environment::ProfileNode) -> f64| {
        let items: Vec<String> = profile
            .nodes()
            .iter()
            .map(|n| format!("{:?}", f(n)))
            .collect();
        format!("[{}]", items.join(", "))
    };
    let elevation = elevation.map_or(String::new(), |e| format!(", elevation = {e:?}"));
    format!(
        "{{ heights = {}, east = {}, north = {}{elevation} }}",
        list(&|n| n.height_m),
        list(&|n| n.wind_east_m_s),
        list(&|n| n.wind_north_m_s)
    )
}

#[test]
fn a_falling_particle_drifts_with_the_bella_lui_profile_wind() {
    let summary = run_json_with_weather("profile", &dropped("{ profile = \"weather.csv\" }"));
    let (x, y) = drift(&summary);
    // Between 407 m and 2407 m above sea level the profile blows towards
    // the east (0.7 to 10.5 m/s) more than towards the north (1 to 2.6 m/s).
    assert!(x > 0.0 && y > 0.0 && x > 1.5 * y, "drift {x}, {y}");
    // Rough magnitude: the body falls at its terminal speed
    // v_t(z) = sqrt(2 m g / (rho Cd A)) and moves with the wind, so the
    // drift is about the integral of w(z + 407) / v_t(z) dz.
    let profile = read_weather_profile(&repository().join(BELLA_LUI)).unwrap();
    let g = Somigliana::new(LATITUDE_DEG).unwrap();
    let (mut east_m, mut north_m) = (0.0, 0.0);
    let steps = 2000;
    let dz = DROP_HEIGHT_M / steps as f64;
    for i in 0..steps {
        let h = (i as f64 + 0.5) * dz + ELEVATION_M;
        let rho = profile.air_state(h).density_kg_m3;
        let terminal_m_s =
            (2.0 * MASS_KG * g.at_altitude_m_s2(h) / (rho * DRAG_COEFFICIENT * AREA_M2)).sqrt();
        let w = profile.wind_at(h);
        east_m += w.east_m_s * dz / terminal_m_s;
        north_m += w.north_m_s * dz / terminal_m_s;
    }
    assert!(relative(x, east_m) < 0.1, "east {x} vs about {east_m}");
    assert!(relative(y, north_m) < 0.1, "north {y} vs about {north_m}");
    // The gravity at the drop: m g(47.2 deg, 2000 m + 407 m) of (V.46).
    let weight = number(&summary, "/initial/diagnostics/force_gravity");
    let expected = MASS_KG * g.at_altitude_m_s2(DROP_HEIGHT_M + ELEVATION_M);
    assert!(relative(weight, expected) < 1e-12, "{weight} vs {expected}");
    // The dynamic pressure at rest is that of the wind at the drop height.
    let q = number(&summary, "/initial/diagnostics/dynamic_pressure");
    let site = SiteAtmosphere {
        atmosphere: Atmosphere::Profile(std::sync::Arc::new(profile.clone())),
        elevation_m: ELEVATION_M,
    };
    let w = profile.wind_at(DROP_HEIGHT_M + ELEVATION_M).speed_m_s();
    let expected = 0.5 * site.air_state(DROP_HEIGHT_M).density_kg_m3 * w * w;
    assert!(relative(q, expected) < 1e-12, "{q} vs {expected}");
}

#[test]
fn the_profile_wind_equals_the_same_wind_given_as_a_table() {
    let (x, y) = drift(&run_json_with_weather(
        "profile",
        &dropped("{ profile = \"weather.csv\" }"),
    ));
    // The elevation defaults to the density's (407 m) ...
    let (tx, ty) = drift(&run_json_with_weather(
        "table",
        &dropped(&profile_as_table(Some(ELEVATION_M))),
    ));
    assert!(
        relative(tx, x) < 1e-12 && relative(ty, y) < 1e-12,
        "{tx}, {ty} vs {x}, {y}"
    );
    let explicit = dropped(&format!(
        "{{ profile = \"weather.csv\", elevation = {ELEVATION_M:?} }}"
    ));
    let (ex, ey) = drift(&run_json_with_weather("explicit", &explicit));
    assert!(relative(ex, x) < 1e-12 && relative(ey, y) < 1e-12);
    // ... and a table's elevation may be given: at 0 the wind is taken
    // 407 m lower, weaker there, so the drift is smaller.
    let (lx, _) = drift(&run_json_with_weather(
        "low",
        &dropped(&profile_as_table(Some(0.0))),
    ));
    assert!(lx < 0.9 * x, "{lx} vs {x}");
}

#[test]
fn a_constant_wind_vector_still_works_and_equals_a_flat_table() {
    let (x, y) = drift(&run_json_with_weather(
        "constant",
        &dropped("[3.0, -2.0, 0.0]"),
    ));
    let (tx, ty) = drift(&run_json_with_weather(
        "flat",
        &dropped("{ heights = [0.0, 10000.0], east = [3.0, 3.0], north = [-2.0, -2.0] }"),
    ));
    assert!(x > 0.0 && y < 0.0, "{x}, {y}");
    assert!(
        relative(tx, x) < 1e-9 && relative(ty, y) < 1e-9,
        "{tx}, {ty} vs {x}, {y}"
    );
    // Carried along at the wind's speed for the fall of about 150 s.
    let t = number(
        &run_json_with_weather("constant-time", &dropped("[3.0, -2.0, 0.0]")),
        "/final/t",
    );
    assert!(
        relative(x, 3.0 * t) < 0.05 && relative(y, -2.0 * t) < 0.05,
        "{x}, {y}, {t}"
    );
}

#[test]
fn bad_winds_and_somigliana_gravities_are_refused_at_their_place() {
    let cases: &[(&str, &str, &[&str])] = &[
        (
            "{ profile = \"missing.csv\" }",
            "\"missing.csv\"",
            &["cannot read the weather profile"],
        ),
        (
            "{ heights = [0.0, 100.0], east = [1.0, 2.0], north = [1.0] }",
            "[1.0] }",
            &["has 1 entries"],
        ),
        (
            "{ heights = [100.0, 0.0], east = [1.0, 2.0], north = [1.0, 2.0] }",
            "0.0], east",
            &["does not increase"],
        ),
        (
            "{ profile = \"weather.csv\", heights = [0.0, 1.0] }",
            "[0.0, 1.0] }",
            &["both a `profile`"],
        ),
        (
            "{ profile = \"weather.csv\", gust = 3.0 }",
            "gust",
            &["unknown key `gust`"],
        ),
    ];
    // `refused_at` writes the scenario alone: a constant density, no CSV
    // needed beside it (only `missing.csv` is opened).
    let alone = |wind: &str| {
        dropped(wind).replace(
            &format!(
                "density = {{ model = \"profile\", file = \"weather.csv\", elevation = {ELEVATION_M} }}"
            ),
            "density = 1.2",
        )
    };
    for (wind, at, needles) in cases {
        let text = alone(wind);
        assert!(text.contains("density = 1.2"));
        let line_start = text.find("wind = {").unwrap();
        let (line, column) = {
            let offset = line_start + text[line_start..].find(at).unwrap();
            let line = text[..offset].matches('\n').count() + 1;
            let start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
            (line, offset - start + 1)
        };
        refused_at("wind", &text, line, column, needles);
    }
    // A latitude beyond the pole.
    let text = alone("[0.0, 0.0, 0.0]").replace("latitude = 47.2", "latitude = 95.0");
    let (line, column) = place(&text, "95.0");
    refused_at("latitude", &text, line, column, &["between -90 and 90"]);
    // A wind against height on a 1-D particle.
    let text = "[scenario]\nkind = \"particle\"\n[particle]\nposition = 100.0\nvelocity = 0.0\n\
                mass = 1.0\nt_end = 10.0\n[[particle.forces]]\ntype = \"drag\"\n\
                drag_coefficient = 1.0\narea = 0.1\ndensity = 1.2\n\
                wind = { heights = [0.0, 1.0], east = [1.0, 1.0], north = [0.0, 0.0] }\n";
    let (line, column) = place(text, "{ heights");
    refused_at("one-d", text, line, column, &["horizontal"]);
    // A wind against height about a round planet.
    let text = "[scenario]\nkind = \"particle\"\n[particle]\ndimension = 3\nplanet = \"earth\"\n\
                launch_site = { latitude = 10.0, longitude = 0.0 }\nmass = 1.0\nt_end = 10.0\n\
                [[particle.forces]]\ntype = \"drag\"\ndrag_coefficient = 1.0\narea = 0.1\n\
                density = 1.2\nwind = { heights = [0.0, 1.0], east = [1.0, 1.0], north = [0.0, 0.0] }\n";
    let (line, column) = place(text, "{ heights");
    refused_at("planet", text, line, column, &["round planet"]);
}
