//! A flight's summary (theory §9.5): the figures a rocketry user reads
//! after a flight — rail exit, burn-out, apogee, maxima, margins,
//! parachutes, landing — gathered from a run's samples and events by a
//! [`FlightSummarizer`], with the warnings and notes a flight deserves (a
//! negative stability margin at rail exit, a parachute that never opened,
//! a flight that did not reach the ground).
//!
//! Maxima are over the points the summarizer is given (every accepted
//! step and every event when fed by
//! [`simulate_observed`](crate::model::simulate_observed) with
//! [`OutputMode::EveryStep`](crate::integrate::OutputMode::EveryStep)):
//! the largest of the sampled values, not the interpolated extremum between
//! steps — except the speed, whose maxima are the located `max_speed`
//! events as well.

use super::build::{
    dry_centre_position_m, Flight, APOGEE, EXHAUST, LANDING, MAX_SPEED, PROPELLANT,
};
use super::report::{flight_quantity, FLIGHT_QUANTITIES};
use crate::integrate::{DynState, SolveError, Solver, State};
use crate::math::Vec3;
use crate::model::rigid::RAIL_EXIT;
use crate::model::{simulate_observed, ModelObserver, RunOutcome};

/// A value and when it was reached.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extreme {
    /// Time, s.
    pub t_s: f64,
    /// The value (in the unit of the summary's field).
    pub value: f64,
}

/// One instant of the flight as the summary reports it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightInstant {
    /// Time, s.
    pub t_s: f64,
    /// The centre of dry mass above the ground, m.
    pub height_m: f64,
    /// Its east and north coordinates from the launch point, m.
    pub east_m: f64,
    /// North coordinate, m.
    pub north_m: f64,
    /// Its speed, m/s.
    pub speed_m_s: f64,
    /// Its vertical velocity, m/s (up positive).
    pub vertical_speed_m_s: f64,
    /// Mach number at the centre of mass.
    pub mach: f64,
    /// Static margin, calibres.
    pub static_margin_calibres: f64,
    /// Stability margin at the current Mach number, calibres.
    pub stability_margin_calibres: f64,
    /// Angle of attack, degrees.
    pub angle_of_attack_deg: f64,
}

/// A parachute's events.
#[derive(Debug, Clone, PartialEq)]
pub struct ParachuteRecord {
    /// Its name.
    pub name: String,
    /// When its trigger fired (apogee or the height on descent), s.
    pub trigger_s: Option<f64>,
    /// When it opened (trigger + lag), and where.
    pub open: Option<FlightInstant>,
}

/// The flight's summary.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightSummary {
    /// The launch site's elevation above sea level, m.
    pub elevation_m: f64,
    /// At t = 0: static margin, calibres.
    pub initial_static_margin_calibres: f64,
    /// Leaving the rail.
    pub rail_exit: Option<FlightInstant>,
    /// Burn-out: the propellant empty or the thrust curve's end, whichever
    /// is first (they are one instant, up to the integration's round-off
    /// of the propellant's mass).
    pub burnout: Option<FlightInstant>,
    /// The apogee (the centre of dry mass's vertical velocity through 0).
    pub apogee: Option<FlightInstant>,
    /// Largest speed of the centre of dry mass, m/s.
    pub max_speed: Option<Extreme>,
    /// Largest upward vertical speed, m/s.
    pub max_vertical_speed: Option<Extreme>,
    /// Largest Mach number.
    pub max_mach: Option<Extreme>,
    /// Largest magnitude of the acceleration of the body origin, m/s².
    pub max_acceleration: Option<Extreme>,
    /// Largest dynamic pressure, Pa.
    pub max_dynamic_pressure: Option<Extreme>,
    /// Largest angle of attack in free flight on the rocket's own
    /// aerodynamics (from rail exit to the first parachute), degrees.
    pub max_angle_of_attack: Option<Extreme>,
    /// Smallest stability margin in the same span, calibres.
    pub min_stability_margin: Option<Extreme>,
    /// Largest stability margin in the same span, calibres.
    pub max_stability_margin: Option<Extreme>,
    /// The parachutes, in the flight's order.
    pub parachutes: Vec<ParachuteRecord>,
    /// Reaching the ground.
    pub landing: Option<FlightInstant>,
    /// What the user should look at (a negative margin at rail exit, a
    /// parachute that never opened, no landing).
    pub warnings: Vec<String>,
}

/// Indices of the quantities the summarizer reads.
#[derive(Debug, Clone, Copy)]
struct Columns {
    flight: usize,
    acceleration: [usize; 3],
}

/// The flight quantities [`FlightSummarizer::sample`] reads at every point.
const SAMPLED: [&str; 7] = [
    "speed",
    "vertical_speed",
    "mach",
    "dynamic_pressure",
    "angle_of_attack",
    "static_margin",
    "stability_margin",
];

/// Gathers a [`FlightSummary`] from a run's points and events.
#[derive(Debug, Clone)]
pub struct FlightSummarizer {
    columns: Columns,
    /// The centre of dry mass, body axes, m.
    dry_centre_m: Vec3,
    summary: FlightSummary,
    /// (t, angle of attack, stability margin) at every point, for the
    /// extremes between rail exit and the first canopy (whose times may
    /// come after the points: the command line reports events last).
    window: Vec<(f64, f64, f64)>,
    /// When the rocket left the rail, s.
    rail_exit_s: Option<f64>,
    /// When the first parachute opened, s.
    first_open_s: Option<f64>,
    /// The parachutes' names and triggers' event names.
    triggers: Vec<(String, String)>,
}

impl FlightSummarizer {
    /// A summarizer for `flight`, reading the quantities in the order
    /// `names` lists them (the flight model's
    /// [`Model::quantities`](crate::model::Model::quantities), possibly
    /// with more after them). `None` when a flight quantity is missing.
    pub fn new(flight: &Flight, names: &[&str]) -> Option<Self> {
        let find = |name: &str| names.iter().position(|n| *n == name);
        let columns = Columns {
            flight: find(FLIGHT_QUANTITIES[0].0)?,
            acceleration: [find("ax")?, find("ay")?, find("az")?],
        };
        let triggers = flight
            .parachutes
            .iter()
            .map(|(name, trigger)| (name.clone(), trigger.clone()))
            .collect::<Vec<_>>();
        Some(Self {
            columns,
            dry_centre_m: flight.dry_centre_m,
            summary: FlightSummary {
                elevation_m: flight.elevation_m,
                initial_static_margin_calibres: f64::NAN,
                rail_exit: None,
                burnout: None,
                apogee: None,
                max_speed: None,
                max_vertical_speed: None,
                max_mach: None,
                max_acceleration: None,
                max_dynamic_pressure: None,
                max_angle_of_attack: None,
                min_stability_margin: None,
                max_stability_margin: None,
                parachutes: triggers
                    .iter()
                    .map(|(name, _)| ParachuteRecord {
                        name: name.clone(),
                        trigger_s: None,
                        open: None,
                    })
                    .collect(),
                landing: None,
                warnings: Vec::new(),
            },
            window: Vec::new(),
            rail_exit_s: None,
            first_open_s: None,
            triggers,
        })
    }

    fn flight_value(&self, quantities: &[f64], name: &str) -> f64 {
        quantities
            .get(self.columns.flight + flight_quantity(name))
            .copied()
            .unwrap_or(f64::NAN)
    }

    fn instant(&self, t: f64, y: &[f64], quantities: &[f64]) -> FlightInstant {
        let get = |name: &str| self.flight_value(quantities, name);
        let place = if y.len() >= 13 {
            dry_centre_position_m(self.dry_centre_m, y)
        } else {
            Vec3::repeat(f64::NAN)
        };
        FlightInstant {
            t_s: t,
            height_m: get("height"),
            east_m: place.x,
            north_m: place.y,
            speed_m_s: get("speed"),
            vertical_speed_m_s: get("vertical_speed"),
            mach: get("mach"),
            static_margin_calibres: get("static_margin"),
            stability_margin_calibres: get("stability_margin"),
            angle_of_attack_deg: get("angle_of_attack"),
        }
    }

    /// One point of the trajectory: its time and quantities (points and
    /// events may come in any order).
    pub fn sample(&mut self, t: f64, quantities: &[f64]) {
        let column = self.columns.flight;
        let get = |name: &str| {
            quantities
                .get(column + flight_quantity(name))
                .copied()
                .unwrap_or(f64::NAN)
        };
        if self.summary.initial_static_margin_calibres.is_nan() {
            self.summary.initial_static_margin_calibres = get("static_margin");
        }
        let a = self
            .columns
            .acceleration
            .map(|i| quantities.get(i).copied());
        let acceleration = match a {
            [Some(x), Some(y), Some(z)] => (x * x + y * y + z * z).sqrt(),
            _ => f64::NAN,
        };
        let s = &mut self.summary;
        raise(&mut s.max_speed, t, get("speed"));
        raise(&mut s.max_vertical_speed, t, get("vertical_speed"));
        raise(&mut s.max_mach, t, get("mach"));
        raise(&mut s.max_acceleration, t, acceleration);
        raise(&mut s.max_dynamic_pressure, t, get("dynamic_pressure"));
        self.window
            .push((t, get("angle_of_attack"), get("stability_margin")));
    }

    /// One event: its name, time, state and quantities (before its
    /// change). It counts as a point too.
    pub fn event(&mut self, name: &str, t: f64, y: &[f64], quantities: &[f64]) {
        self.sample(t, quantities);
        let instant = self.instant(t, y, quantities);
        match name {
            RAIL_EXIT => {
                self.summary.rail_exit = Some(instant);
                self.rail_exit_s = Some(t);
            }
            APOGEE => self.summary.apogee = Some(instant),
            LANDING => self.summary.landing = Some(instant),
            MAX_SPEED => {}
            // Whichever comes first: the propellant runs out, or the
            // thrust curve ends with a round-off of it left.
            _ if self.summary.burnout.is_none()
                && (name.strip_suffix(" empty") == Some(PROPELLANT)
                    || name.strip_suffix(" end") == Some(EXHAUST)) =>
            {
                self.summary.burnout = Some(instant)
            }
            _ => {}
        }
        for ((chute, trigger), record) in self.triggers.iter().zip(&mut self.summary.parachutes) {
            if name == trigger && record.trigger_s.is_none() {
                record.trigger_s = Some(t);
            }
            if name == chute && record.open.is_none() {
                record.open = Some(instant);
                if !self.first_open_s.is_some_and(|first| first <= t) {
                    self.first_open_s = Some(t);
                }
            }
        }
    }

    /// The indices (in the `names` it was made with) of the quantities
    /// that [`sample`](Self::sample) reads: the speeds, Mach number,
    /// dynamic pressure, angle of attack, margins and acceleration (for a
    /// run that evaluates only those at every step,
    /// [`ModelObserver::sample_quantities`]; events read them all).
    pub fn sample_quantities(&self) -> Vec<usize> {
        let mut read: Vec<usize> = SAMPLED
            .iter()
            .map(|name| self.columns.flight + flight_quantity(name))
            .collect();
        read.extend(self.columns.acceleration);
        read
    }

    /// The summary, with its warnings.
    pub fn finish(mut self) -> FlightSummary {
        let s = &mut self.summary;
        if let Some(start) = self.rail_exit_s {
            let end = self.first_open_s.unwrap_or(f64::INFINITY);
            for &(t, attack, margin) in &self.window {
                if t < start || t > end {
                    continue;
                }
                raise(&mut s.max_angle_of_attack, t, attack);
                raise(&mut s.max_stability_margin, t, margin);
                if margin.is_finite() && !s.min_stability_margin.is_some_and(|m| margin >= m.value)
                {
                    s.min_stability_margin = Some(Extreme {
                        t_s: t,
                        value: margin,
                    });
                }
            }
        }
        if let Some(exit) = &s.rail_exit {
            if exit.stability_margin_calibres < 0.0 {
                s.warnings.push(format!(
                    "the stability margin at rail exit is negative ({:.3} calibres): the rocket is unstable",
                    exit.stability_margin_calibres
                ));
            }
        }
        for record in &s.parachutes {
            match (record.trigger_s, &record.open) {
                (None, _) => s.warnings.push(format!(
                    "the parachute `{}` was never triggered",
                    record.name
                )),
                (Some(_), None) => s.warnings.push(format!(
                    "the parachute `{}` was triggered but had not opened when the run ended",
                    record.name
                )),
                _ => {}
            }
        }
        if s.landing.is_none() {
            s.warnings
                .push("the flight ended before the rocket reached the ground".to_string());
        }
        self.summary
    }
}

/// `slot` = (t, value) when `value` is larger (NaN is ignored).
fn raise(slot: &mut Option<Extreme>, t: f64, value: f64) {
    if value.is_finite() && !slot.is_some_and(|m| value <= m.value) {
        *slot = Some(Extreme { t_s: t, value });
    }
}

/// Feeds every accepted step's quantities to a summarizer.
struct Feed<'a> {
    summarizer: &'a mut FlightSummarizer,
    /// What it reads at every step.
    read: Vec<usize>,
}

impl ModelObserver for Feed<'_> {
    fn wants_quantities(&self) -> bool {
        true
    }
    fn sample_quantities(&self) -> Option<&[usize]> {
        Some(&self.read)
    }
    fn sample(&mut self, t: f64, _y: &DynState, quantities: &[f64]) {
        self.summarizer.sample(t, quantities);
    }
}

impl Flight {
    /// Flies the flight from its start to the landing (or `t_end_s`) with
    /// `solver`, and summarizes it over every accepted step and event.
    /// The model is left as the run leaves it (reset by its next start).
    pub fn fly(
        &mut self,
        solver: &mut Solver<DynState>,
        t_end_s: f64,
    ) -> Result<(RunOutcome, FlightSummary), Box<SolveError<DynState>>> {
        let mut summarizer = self.summarizer();
        let read = summarizer.sample_quantities();
        let run = simulate_observed(
            &mut self.model,
            solver,
            t_end_s,
            &mut Feed {
                summarizer: &mut summarizer,
                read,
            },
        )?;
        for event in &run.events {
            summarizer.event(&event.name, event.t, event.y.as_slice(), &event.quantities);
        }
        Ok((run, summarizer.finish()))
    }
}
