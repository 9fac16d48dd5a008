//! The `rocket_flight` kind's summary: the library's [`FlightSummary`]
//! (theory §9.5) as the `flight` object of `summary.json` and as the lines
//! `varmass run` prints under `flight:`; and the observer that gathers it
//! from a run.

use serde_json::{json, Map, Value};
use varmass::flight::{Extreme, FlightInstant, FlightSummarizer, FlightSummary};

use crate::number::format_rounded;
use crate::output::summary::KindReport;
use crate::simulation::RunObserver;

/// Significant digits of the text lines.
const DIGITS: usize = 7;

fn number(value: f64) -> String {
    format_rounded(value, DIGITS)
}

/// A JSON number, or null for NaN (no centre of pressure, say).
fn finite(value: f64) -> Value {
    if value.is_finite() {
        json!(value)
    } else {
        Value::Null
    }
}

fn instant_json(instant: &FlightInstant) -> Value {
    json!({
        "t_s": instant.t_s,
        "height_m": finite(instant.height_m),
        "east_m": finite(instant.east_m),
        "north_m": finite(instant.north_m),
        "speed_m_s": finite(instant.speed_m_s),
        "vertical_speed_m_s": finite(instant.vertical_speed_m_s),
        "mach": finite(instant.mach),
        "static_margin_calibres": finite(instant.static_margin_calibres),
        "stability_margin_calibres": finite(instant.stability_margin_calibres),
        "angle_of_attack_deg": finite(instant.angle_of_attack_deg),
    })
}

fn extreme_json(extreme: Option<Extreme>) -> Value {
    match extreme {
        Some(e) => json!({ "t_s": e.t_s, "value": finite(e.value) }),
        None => Value::Null,
    }
}

fn optional(instant: &Option<FlightInstant>) -> Value {
    instant.as_ref().map_or(Value::Null, instant_json)
}

/// The `flight` object of `summary.json` (docs/scenarios.md).
pub fn to_json(summary: &FlightSummary) -> Value {
    let mut object = Map::new();
    object.insert("elevation_m".into(), json!(summary.elevation_m));
    object.insert(
        "initial_static_margin_calibres".into(),
        finite(summary.initial_static_margin_calibres),
    );
    object.insert("rail_exit".into(), optional(&summary.rail_exit));
    object.insert("burnout".into(), optional(&summary.burnout));
    let mut apogee = optional(&summary.apogee);
    if let (Some(a), Value::Object(map)) = (&summary.apogee, &mut apogee) {
        map.insert(
            "altitude_m".into(),
            finite(a.height_m + summary.elevation_m),
        );
    }
    object.insert("apogee".into(), apogee);
    for (key, extreme) in [
        ("max_speed_m_s", summary.max_speed),
        ("max_vertical_speed_m_s", summary.max_vertical_speed),
        ("max_mach", summary.max_mach),
        ("max_acceleration_m_s2", summary.max_acceleration),
        ("max_dynamic_pressure_pa", summary.max_dynamic_pressure),
        ("max_angle_of_attack_deg", summary.max_angle_of_attack),
        (
            "min_stability_margin_calibres",
            summary.min_stability_margin,
        ),
        (
            "max_stability_margin_calibres",
            summary.max_stability_margin,
        ),
    ] {
        object.insert(key.into(), extreme_json(extreme));
    }
    let parachutes: Vec<Value> = summary
        .parachutes
        .iter()
        .map(|p| {
            json!({
                "name": p.name,
                "trigger_s": p.trigger_s,
                "open": optional(&p.open),
            })
        })
        .collect();
    object.insert("parachutes".into(), Value::Array(parachutes));
    object.insert("landing".into(), optional(&summary.landing));
    Value::Object(object)
}

fn at(extreme: &Option<Extreme>, unit: &str) -> String {
    match extreme {
        Some(e) => format!("{}{unit} at t = {} s", number(e.value), number(e.t_s)),
        None => "none".to_string(),
    }
}

/// The lines under `flight:` in the text summary.
pub fn to_text(summary: &FlightSummary) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = |label: &str, text: String| lines.push(format!("{label:<22}{text}"));
    let place =
        |i: &FlightInstant| format!("x = {} m, y = {} m", number(i.east_m), number(i.north_m));
    if let Some(i) = &summary.rail_exit {
        line(
            "rail exit",
            format!(
                "t = {} s: {} m/s, stability margin {} cal",
                number(i.t_s),
                number(i.speed_m_s),
                number(i.stability_margin_calibres)
            ),
        );
    }
    if let Some(i) = &summary.burnout {
        line(
            "burn-out",
            format!(
                "t = {} s: {} m above the ground, {} m/s, Mach {}",
                number(i.t_s),
                number(i.height_m),
                number(i.speed_m_s),
                number(i.mach)
            ),
        );
    }
    if let Some(i) = &summary.apogee {
        line(
            "apogee",
            format!(
                "t = {} s: {} m above the ground ({} m above sea level), {}",
                number(i.t_s),
                number(i.height_m),
                number(i.height_m + summary.elevation_m),
                place(i)
            ),
        );
    }
    line("max speed", at(&summary.max_speed, " m/s"));
    line("max Mach", at(&summary.max_mach, ""));
    line("max acceleration", at(&summary.max_acceleration, " m/s2"));
    line(
        "max dynamic pressure",
        at(&summary.max_dynamic_pressure, " Pa"),
    );
    line(
        "max angle of attack",
        at(&summary.max_angle_of_attack, " deg"),
    );
    line(
        "static margin",
        format!(
            "{} cal at t = 0; stability margin in flight {} to {} cal",
            number(summary.initial_static_margin_calibres),
            summary
                .min_stability_margin
                .map_or("-".into(), |e| number(e.value)),
            summary
                .max_stability_margin
                .map_or("-".into(), |e| number(e.value)),
        ),
    );
    for p in &summary.parachutes {
        let text = match (&p.trigger_s, &p.open) {
            (Some(t), Some(open)) => format!(
                "triggered t = {} s, open t = {} s at {} m, {} m/s",
                number(*t),
                number(open.t_s),
                number(open.height_m),
                number(open.speed_m_s)
            ),
            (Some(t), None) => format!("triggered t = {} s, not open", number(*t)),
            _ => "never triggered".to_string(),
        };
        line(&p.name, text);
    }
    if let Some(i) = &summary.landing {
        line(
            "landing",
            format!(
                "t = {} s: {}, vertical speed {} m/s",
                number(i.t_s),
                place(i),
                number(i.vertical_speed_m_s)
            ),
        );
    }
    lines
}

/// The kind's report of `summary`.
pub fn report(summary: &FlightSummary) -> KindReport {
    KindReport {
        name: "flight".into(),
        json: to_json(summary),
        text: to_text(summary),
        warnings: summary.warnings.clone(),
    }
}

/// Forwards a run to `inner` and, when it wants samples (`varmass run`,
/// not `bench`), feeds every point and event to a summarizer.
pub struct Summarizing<'a> {
    /// The run's own observer.
    pub inner: &'a mut dyn RunObserver,
    /// The flight's summarizer.
    pub summarizer: FlightSummarizer,
    /// What the summarizer reads at every sample
    /// ([`FlightSummarizer::sample_quantities`]).
    pub read: Vec<usize>,
}

impl<'a> Summarizing<'a> {
    /// Forwards to `inner` and feeds `summarizer`.
    pub fn new(inner: &'a mut dyn RunObserver, summarizer: FlightSummarizer) -> Self {
        let read = summarizer.sample_quantities();
        Self {
            inner,
            summarizer,
            read,
        }
    }
}

impl RunObserver for Summarizing<'_> {
    fn wants_samples(&self) -> bool {
        self.inner.wants_samples()
    }
    /// The summarizer's, when the run's own observer reads none (a Monte
    /// Carlo sample); all of them otherwise.
    fn sample_quantities(&self) -> Option<&[usize]> {
        match self.inner.sample_quantities() {
            Some([]) => Some(&self.read),
            _ => None,
        }
    }
    fn sample(&mut self, t: f64, state: &[f64], quantities: &[f64]) {
        self.summarizer.sample(t, quantities);
        self.inner.sample(t, state, quantities);
    }
    fn event(&mut self, name: &str, t: f64, state: &[f64], quantities: &[f64]) {
        self.summarizer.event(name, t, state, quantities);
        self.inner.event(name, t, state, quantities);
    }
}
