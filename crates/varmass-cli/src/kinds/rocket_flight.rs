//! The `rocket_flight` kind: a rocket's flight in six degrees of freedom
//! from the rail to the ground (theory §9.4), the library's
//! [`RocketFlight`] — a rigid body of variable mass with the motor as its
//! mass element and stream, the aerodynamics as a load, the rail and the
//! parachutes as phases — with RocketPy's inputs (its `SolidMotor`,
//! `Rocket`, `Environment` and `Flight` arguments, in SI units; lengths on
//! the rocket's axis grow towards the nose, or towards the tail with
//! `orientation = "nose_to_tail"`, turned into the library's convention at
//! read time by `site::Orientation`).
//!
//! ```toml
//! [rocket_flight]
//! t_end = 600.0                       # s, a limit: `landing` ends the run
//! radius = 0.0635                     # m, the reference radius
//! mass = 14.426                       # kg, without the motor
//! inertia = [6.321, 6.321, 0.034]     # kg m^2, about the centre of mass without the motor
//! centre_of_mass_without_motor = 0.0  # m
//! power_off_drag = "../data/rocketpy/powerOffDragCurve.csv"   # mach, cd; or a constant
//! power_on_drag = "../data/rocketpy/powerOnDragCurve.csv"
//! orientation = "tail_to_nose"        # or "nose_to_tail"
//! atmosphere = "isa"                  # "us1976", or { profile = "weather.csv" }
//! wind = [0.0, 0.0]                   # m/s east, north; or "profile" (the profile's u, v)
//! gravity = "somigliana"              # or a number, m/s^2
//! elevation = 1400.0                  # m above sea level
//! latitude = 32.990254                # degrees
//! earth_rotation = true               # the Coriolis force
//! aerodynamics = true
//! rail = { length = 5.2, inclination = 85.0, heading = 0.0, upper_button = 0.0818, lower_button = -0.6182, button_angle = 45.0 }
//! motor = { file = "...eng", burn_time = 3.9, grains = { .. }, grains_position = 0.397, dry_mass = 1.815, ... }
//!
//! [[rocket_flight.surfaces]]
//! type = "nose"                       # "fins", "tail"
//!
//! [[rocket_flight.parachutes]]
//! name = "drogue"
//! cd_s = 1.0                          # m^2
//! trigger = "apogee"                  # or a height on descent, m
//! lag = 1.5                           # s
//! ```
//!
//! State: the library's free rigid body in non-rolling axes about the
//! rocket's axis (theory (V.84)), `x y z vx vy vz qw_n qx_n qy_n qz_n
//! omega_n_x omega_n_y omega_n_z roll m_propellant` (x east, y north, z up,
//! of the origin of body axes at the rocket's axis coordinate 0; the body's
//! `qw..qz` and `omega_x..z` are quantities); events
//! `lift_off`, `rail_exit`, `max_speed`, `apogee`, each parachute's, `landing`. The
//! summary's `flight` block gives the centre of dry mass's apogee (the
//! height RocketPy reports), the maxima, margins and landing (theory §9.5).

mod parts;
mod recovery;
mod report;
mod site;

use varmass::flight::{Flight, FlightSummarizer, FlightSummary, RocketBody, RocketFlight};
use varmass::model::rigid::RigidBodySystem;
use varmass::model::{Augmented, Model};

use crate::error::SolveFailure;
use crate::kinds::laws;
use crate::kinds::model::ModelRunner;
use crate::output::summary::KindReport;
use crate::scenario::reader::{Result, Table};
use crate::scenario::Context;
use crate::simulation::{Quantity, RunEnd, RunObserver, RunSettings, Simulation, UserEvents};

/// Keys of `[rocket_flight]`.
pub const KEYS: &[&str] = &[
    "t_end",
    "radius",
    "mass",
    "inertia",
    "centre_of_mass_without_motor",
    "power_off_drag",
    "power_on_drag",
    "power_off_drag_factor",
    "power_on_drag_factor",
    "surfaces",
    "motor",
    "orientation",
    "atmosphere",
    "gravity",
    "wind",
    "elevation",
    "latitude",
    "earth_rotation",
    "aerodynamics",
    "rail",
    "parachutes",
];

/// A rocket's flight, ready to run.
pub struct RocketFlightSimulation {
    runner: ModelRunner<Augmented<RigidBodySystem>>,
    variables: Vec<Quantity>,
    span: (f64, f64),
    /// The built flight (where its centre of dry mass is).
    flight: Flight,
    /// The summary of the last run that was sampled.
    last: Option<FlightSummary>,
}

impl std::fmt::Debug for RocketFlightSimulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RocketFlightSimulation")
            .field("variables", &self.variables)
            .field("span", &self.span)
            .finish_non_exhaustive()
    }
}

/// The unit of a state variable of the flight.
fn unit(name: &str) -> &'static str {
    match name {
        "x" | "y" | "z" => "m",
        "vx" | "vy" | "vz" => "m/s",
        n if n.starts_with("omega") => "rad/s",
        n if n.starts_with("m_") => "kg",
        _ => "",
    }
}

/// Reads `[rocket_flight]` into the library's [`RocketFlight`].
pub fn read_flight(table: &Table<'_>, context: &Context<'_>) -> Result<RocketFlight> {
    let radius = laws::positive_constant(&table.required("radius", "0.0635  # m")?, context)?;
    let axis = site::Orientation::read(table, "orientation", site::ROCKET_ORIENTATIONS)?;
    let motor_node = table.required("motor", "{ file = \"motor.eng\", grains = { .. }, .. }")?;
    let (motor, motor_position) = parts::read_motor(&motor_node, context, axis)?;
    let rocket = RocketBody {
        mass_kg: laws::positive_constant(&table.required("mass", "14.426  # kg")?, context)?,
        inertia_kg_m2: parts::moments(
            &table.required("inertia", "[6.321, 6.321, 0.034]  # kg m^2")?,
            context,
        )?,
        center_of_mass_without_motor_m: match table.get("centre_of_mass_without_motor") {
            Some(node) => axis.axis_m(context.constant(&node)?),
            None => 0.0,
        },
        motor_position_m: motor_position,
        aerodynamics: parts::read_aerodynamics(table, context, radius, axis)?,
    };
    let environment = site::read_environment(table, context)?;
    let rail = site::read_rail(
        &table.required("rail", "{ length = 5.2, inclination = 85.0 }")?,
        context,
        axis,
    )?;
    let mut flight = RocketFlight::new(rocket, motor, environment, rail);
    flight = recovery::read_parachutes(table, context, flight)?;
    if let Some(node) = table.get("earth_rotation") {
        flight = flight.earth_rotation(node.boolean()?);
    }
    if let Some(node) = table.get("aerodynamics") {
        flight = flight.aerodynamics(node.boolean()?);
    }
    Ok(flight)
}

/// The library's [`RocketFlight`] of the scenario file at `path`: its
/// `[rocket_flight]` section (with its `[parameters]`) read as `varmass
/// run` reads it, the file checked only as far as that section needs. For
/// tests and tools that fly a scenario with the library (its events, its
/// dense output); errors are the command line's, at their place in the file.
pub fn load_flight(path: &std::path::Path) -> Result<RocketFlight> {
    let source = crate::source::Source::read(path)?;
    let root = crate::scenario::reader::parse(&source)?;
    let mut allowed: Vec<&str> = crate::scenario::SHARED_SECTIONS.to_vec();
    allowed.push("rocket_flight");
    let top = Table::root(&source, &root, &allowed)?;
    let parameters = crate::scenario::parameters::read(
        top.get("parameters").map(|n| n.open_table()).transpose()?,
    )?;
    let context = Context {
        source: &source,
        parameters: &parameters,
    };
    let section = top
        .required("rocket_flight", "a [rocket_flight] section")?
        .table(KEYS)?;
    read_flight(&section, &context)
}

/// Reads `[rocket_flight]`.
pub fn read(table: &Table<'_>, context: &Context<'_>) -> Result<Box<dyn Simulation>> {
    let t_end_node = table.required("t_end", "600.0  # s")?;
    let t_end = laws::positive_constant(&t_end_node, context)?;
    let flight = read_flight(table, context)?;
    let built = flight
        .build()
        .map_err(|e| table.error(format!("the flight cannot be built: {e}")))?;
    let variables = built
        .model
        .state_names()
        .iter()
        .map(|n| Quantity::new(n.as_str(), unit(n)))
        .collect();
    let start = built.model.model().config().start_time_s;
    Ok(Box::new(RocketFlightSimulation {
        runner: ModelRunner::new(built.model.clone()),
        variables,
        span: (start, t_end),
        flight: built,
        last: None,
    }))
}

impl Simulation for RocketFlightSimulation {
    fn kind(&self) -> &'static str {
        "rocket_flight"
    }

    fn span(&self) -> (f64, f64) {
        self.span
    }

    /// The height, speed and Mach number of the flight, its angle of
    /// attack and static margin, the thrust, the dynamic pressure and the
    /// drag (theory §9.5).
    fn default_plots(&self) -> Vec<String> {
        [
            "height",
            "speed",
            "mach",
            "angle_of_attack",
            "static_margin",
            "thrust",
            "dynamic_pressure",
            "drag_force",
        ]
        .map(String::from)
        .to_vec()
    }

    /// The ground track and the height against the distance (`path.svg`).
    fn path_columns(&self) -> Option<[&'static str; 3]> {
        Some(["x", "y", "height"])
    }

    crate::model_kind_methods!();

    /// The flight's summary of the last run (theory §9.5).
    fn report(&self) -> Option<KindReport> {
        self.last.as_ref().map(report::report)
    }

    /// The `flight` object's numbers, without the object or its text lines.
    fn report_numbers(&self, out: &mut dyn FnMut(&str, f64)) {
        if let Some(summary) = &self.last {
            report::numbers(summary, "flight", out);
        }
    }

    fn run(
        &mut self,
        settings: &RunSettings,
        events: &UserEvents,
        observer: &mut dyn RunObserver,
    ) -> std::result::Result<RunEnd, SolveFailure> {
        if !observer.wants_samples() {
            return self
                .runner
                .run(self.span.1, &self.variables, settings, events, observer);
        }
        let quantities = self.quantities();
        let names: Vec<&str> = quantities.iter().map(|q| q.name.as_str()).collect();
        let summarizer =
            FlightSummarizer::new(&self.flight, &names).ok_or_else(|| SolveFailure {
                message: "the flight's quantities are missing".into(),
                t: self.span.0,
                state: Vec::new(),
            })?;
        let mut summarizing = report::Summarizing::new(observer, summarizer);
        let end = self.runner.run(
            self.span.1,
            &self.variables,
            settings,
            events,
            &mut summarizing,
        )?;
        self.last = Some(summarizing.summarizer.finish());
        Ok(end)
    }
}
