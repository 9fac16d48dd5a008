//! The `rocket_flight` kind's summary: the library's [`FlightSummary`]
//! (theory §9.5) as the `flight` object of `summary.json` and as the lines
//! `varmass run` prints under `flight:`; its numbers alone by their paths
//! for a Monte Carlo sample's outputs (written by the same code as the
//! object, [`Members`], without building it); and the observer that
//! gathers it from a run.

use serde_json::{Map, Value};
use varmass::flight::{Extreme, FlightInstant, FlightSummarizer, FlightSummary};

use crate::number::format_rounded;
use crate::output::summary::KindReport;
use crate::simulation::RunObserver;

/// Significant digits of the text lines.
const DIGITS: usize = 7;

fn number(value: f64) -> String {
    format_rounded(value, DIGITS)
}

/// Where the `flight` object is written, member by member in its order:
/// the JSON object ([`to_json`]) or its numbers by their paths
/// ([`numbers`]).
trait Members {
    /// A number (null when it is not finite: no centre of pressure, say).
    fn number(&mut self, key: &str, value: f64);
    /// Null.
    fn null(&mut self, key: &str);
    /// Text.
    fn text(&mut self, key: &str, value: &str);
    /// An object, whose members `members` writes.
    fn object(&mut self, key: &str, members: impl FnOnce(&mut Self));
    /// An array of `count` objects, the members of object i written by
    /// `members(i)`.
    fn objects(&mut self, key: &str, count: usize, members: impl FnMut(&mut Self, usize));
}

/// The `flight` object as JSON.
#[derive(Default)]
struct JsonMembers(Map<String, Value>);

impl Members for JsonMembers {
    fn number(&mut self, key: &str, value: f64) {
        // serde_json's number of a non-finite value is null.
        self.0.insert(key.into(), Value::from(value));
    }
    fn null(&mut self, key: &str) {
        self.0.insert(key.into(), Value::Null);
    }
    fn text(&mut self, key: &str, value: &str) {
        self.0.insert(key.into(), Value::from(value));
    }
    fn object(&mut self, key: &str, members: impl FnOnce(&mut Self)) {
        let mut object = Self::default();
        members(&mut object);
        self.0.insert(key.into(), Value::Object(object.0));
    }
    fn objects(&mut self, key: &str, count: usize, mut members: impl FnMut(&mut Self, usize)) {
        let items = (0..count)
            .map(|i| {
                let mut object = Self::default();
                members(&mut object, i);
                Value::Object(object.0)
            })
            .collect();
        self.0.insert(key.into(), Value::Array(items));
    }
}

/// The `flight` object's numbers by their paths (`flight.apogee.t_s`,
/// `flight.parachutes[0].open.t_s`): its nulls and text left out.
struct NumberMembers<'o> {
    /// The path of the object being written.
    path: String,
    out: &'o mut dyn FnMut(&str, f64),
}

impl NumberMembers<'_> {
    /// `write` with `path` followed by `.key`, then back.
    fn under(&mut self, key: &str, write: impl FnOnce(&mut Self)) {
        let length = self.path.len();
        self.path.push('.');
        self.path.push_str(key);
        write(self);
        self.path.truncate(length);
    }
}

impl Members for NumberMembers<'_> {
    fn number(&mut self, key: &str, value: f64) {
        if value.is_finite() {
            self.under(key, |members| (members.out)(&members.path, value));
        }
    }
    fn null(&mut self, _key: &str) {}
    fn text(&mut self, _key: &str, _value: &str) {}
    fn object(&mut self, key: &str, members: impl FnOnce(&mut Self)) {
        self.under(key, members);
    }
    fn objects(&mut self, key: &str, count: usize, mut members: impl FnMut(&mut Self, usize)) {
        self.under(key, |this| {
            let length = this.path.len();
            for i in 0..count {
                this.path.push('[');
                this.path.push_str(&i.to_string());
                this.path.push(']');
                members(this, i);
                this.path.truncate(length);
            }
        });
    }
}

fn instant_members(members: &mut impl Members, instant: &FlightInstant) {
    members.number("t_s", instant.t_s);
    members.number("height_m", instant.height_m);
    members.number("east_m", instant.east_m);
    members.number("north_m", instant.north_m);
    members.number("speed_m_s", instant.speed_m_s);
    members.number("vertical_speed_m_s", instant.vertical_speed_m_s);
    members.number("mach", instant.mach);
    members.number("static_margin_calibres", instant.static_margin_calibres);
    members.number(
        "stability_margin_calibres",
        instant.stability_margin_calibres,
    );
    members.number("angle_of_attack_deg", instant.angle_of_attack_deg);
}

/// An instant's object, or null.
fn optional(members: &mut impl Members, key: &str, instant: &Option<FlightInstant>) {
    match instant {
        Some(instant) => members.object(key, |m| instant_members(m, instant)),
        None => members.null(key),
    }
}

/// The members of the `flight` object (docs/scenarios.md), in order.
fn flight_members(members: &mut impl Members, summary: &FlightSummary) {
    members.number("elevation_m", summary.elevation_m);
    members.number(
        "initial_static_margin_calibres",
        summary.initial_static_margin_calibres,
    );
    optional(members, "rail_exit", &summary.rail_exit);
    optional(members, "burnout", &summary.burnout);
    match &summary.apogee {
        Some(a) => members.object("apogee", |m| {
            instant_members(m, a);
            m.number("altitude_m", a.height_m + summary.elevation_m);
        }),
        None => members.null("apogee"),
    }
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
        match extreme {
            Some(Extreme { t_s, value }) => members.object(key, |m| {
                m.number("t_s", t_s);
                m.number("value", value);
            }),
            None => members.null(key),
        }
    }
    members.objects("parachutes", summary.parachutes.len(), |m, i| {
        let parachute = &summary.parachutes[i];
        m.text("name", &parachute.name);
        match parachute.trigger_s {
            Some(t) => m.number("trigger_s", t),
            None => m.null("trigger_s"),
        }
        optional(m, "open", &parachute.open);
    });
    optional(members, "landing", &summary.landing);
}

/// The `flight` object of `summary.json` (docs/scenarios.md).
pub fn to_json(summary: &FlightSummary) -> Value {
    let mut members = JsonMembers::default();
    flight_members(&mut members, summary);
    Value::Object(members.0)
}

/// The numbers of the `flight` object ([`to_json`]) by their paths under
/// `name` (`flight.apogee.height_m`), in its order, to `out`: what the
/// Monte Carlo table reads of it, without the object.
pub fn numbers(summary: &FlightSummary, name: &str, out: &mut dyn FnMut(&str, f64)) {
    let mut members = NumberMembers {
        path: name.to_string(),
        out,
    };
    flight_members(&mut members, summary);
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
    inner: &'a mut dyn RunObserver,
    /// The flight's summarizer.
    pub summarizer: FlightSummarizer,
    /// What the summarizer reads at every sample
    /// ([`FlightSummarizer::sample_quantities`]).
    read: Vec<usize>,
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

#[cfg(test)]
mod tests {
    use super::*;
    use varmass::flight::ParachuteRecord;

    fn instant(t_s: f64) -> FlightInstant {
        FlightInstant {
            t_s,
            height_m: 10.0 * t_s,
            east_m: 1.5,
            north_m: -2.0,
            speed_m_s: 3.0,
            vertical_speed_m_s: -4.0,
            mach: 0.25,
            static_margin_calibres: f64::NAN,
            stability_margin_calibres: 2.5,
            angle_of_attack_deg: 1.0,
        }
    }

    #[test]
    fn the_numbers_are_those_of_the_flight_object_in_its_order() {
        let extreme = Some(Extreme {
            t_s: 3.0,
            value: 250.0,
        });
        let summary = FlightSummary {
            elevation_m: 1400.0,
            initial_static_margin_calibres: 2.1,
            rail_exit: Some(instant(0.4)),
            burnout: None,
            apogee: Some(instant(25.0)),
            max_speed: extreme,
            max_vertical_speed: None,
            max_mach: Some(Extreme {
                t_s: 3.0,
                value: f64::NAN,
            }),
            max_acceleration: extreme,
            max_dynamic_pressure: None,
            max_angle_of_attack: extreme,
            min_stability_margin: extreme,
            max_stability_margin: None,
            parachutes: vec![
                ParachuteRecord {
                    name: "drogue".into(),
                    trigger_s: Some(25.0),
                    open: Some(instant(26.5)),
                },
                ParachuteRecord {
                    name: "main".into(),
                    trigger_s: None,
                    open: None,
                },
            ],
            landing: Some(instant(90.0)),
            warnings: Vec::new(),
        };
        let json = to_json(&summary);
        assert_eq!(json["apogee"]["altitude_m"], 1650.0);
        assert!(json["burnout"].is_null());
        assert!(json["rail_exit"]["static_margin_calibres"].is_null());
        assert!(json["max_mach"]["value"].is_null());
        assert_eq!(json["parachutes"][0]["name"], "drogue");
        assert!(json["parachutes"][1]["trigger_s"].is_null());
        let keys: Vec<&str> = json
            .as_object()
            .map(|o| o.keys().map(String::as_str).collect())
            .unwrap_or_default();
        assert_eq!(
            keys[..5],
            [
                "elevation_m",
                "initial_static_margin_calibres",
                "rail_exit",
                "burnout",
                "apogee"
            ]
        );
        assert_eq!(keys.last(), Some(&"landing"));
        // The walk of the JSON that a kind without its own numbers gets.
        let mut walked = Vec::new();
        crate::simulation::json_numbers(&mut "flight".to_string(), &json, &mut |path, value| {
            walked.push((path.to_string(), value));
        });
        let mut written = Vec::new();
        numbers(&summary, "flight", &mut |path, value| {
            written.push((path.to_string(), value));
        });
        assert_eq!(written, walked);
        assert!(written.contains(&("flight.parachutes[0].open.t_s".to_string(), 26.5)));
    }
}
