//! The `rocket_flight` kind: a rocket's flight in six degrees of freedom
//! from the rail to the ground (theory §9.4), the library's
//! [`RocketFlight`] — a rigid body of variable mass with the motor as its
//! mass element and stream, the aerodynamics as a load, the rail and the
//! parachutes as phases — with RocketPy's inputs (its `SolidMotor`,
//! `Rocket`, `Environment` and `Flight` arguments, in SI units; lengths on
//! the rocket's axis grow towards the nose).
//!
//! ```toml
//! [rocket_flight]
//! t_end = 600.0                       # s, a limit: `landing` ends the run
//! radius = 0.0635                     # m, the reference radius
//! mass = 14.426                       # kg, without the motor
//! inertia = [6.321, 6.321, 0.034]     # kg m^2, about the centre of mass without the motor
//! centre_of_mass_without_motor = 0.0  # m
//! power_off_drag = "../data/rocketpy/powerOffDragCurve.csv"   # mach, cd
//! power_on_drag = "../data/rocketpy/powerOnDragCurve.csv"
//! atmosphere = "isa"                  # "us1976", or { profile = "weather.csv" }
//! gravity = "somigliana"              # or a number, m/s^2
//! elevation = 1400.0                  # m above sea level
//! latitude = 32.990254                # degrees
//! earth_rotation = true               # the Coriolis force
//! aerodynamics = true
//! rail = { length = 5.2, inclination = 85.0, heading = 0.0, upper_button = 0.0818, button_angle = 45.0 }
//! motor = { file = "...eng", grains = { .. }, grains_position = 0.397, dry_mass = 1.815, ... }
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
//! State: the library's free rigid body, `x y z vx vy vz qw qx qy qz
//! omega_x omega_y omega_z m_propellant` (x east, y north, z up, of the
//! origin of body axes at the rocket's axis coordinate 0); events
//! `rail_exit`, `max_speed`, `apogee`, each parachute's, `landing`. The
//! summary's notes give the centre of dry mass's height at apogee (the
//! height RocketPy reports).

mod parts;
mod report;

use varmass::environment::{Atmosphere, Environment, EnvironmentSpec, GravityModel, Wind};
use varmass::flight::{
    Flight, FlightSummarizer, FlightSummary, LaunchRail, Parachute, ParachuteTrigger, RocketBody,
    RocketFlight,
};
use varmass::model::rigid::RigidBodySystem;
use varmass::model::{Augmented, Model};

use crate::error::SolveFailure;
use crate::kinds::laws;
use crate::kinds::model::ModelRunner;
use crate::number::format_number;
use crate::output::summary::KindReport;
use crate::scenario::reader::{Node, Result, Table};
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
    "surfaces",
    "motor",
    "atmosphere",
    "gravity",
    "elevation",
    "latitude",
    "earth_rotation",
    "aerodynamics",
    "rail",
    "parachutes",
];

/// Keys of `rail = { ... }`.
const RAIL_KEYS: &[&str] = &[
    "length",
    "inclination",
    "heading",
    "upper_button",
    "button_angle",
];

/// Keys of a parachute.
const PARACHUTE_KEYS: &[&str] = &["name", "cd_s", "trigger", "lag"];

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
    let motor_node = table.required("motor", "{ file = \"motor.eng\", grains = { .. }, .. }")?;
    let (motor, motor_position) = parts::read_motor(&motor_node, context)?;
    let rocket = RocketBody {
        mass_kg: laws::positive_constant(&table.required("mass", "14.426  # kg")?, context)?,
        inertia_kg_m2: parts::moments(
            &table.required("inertia", "[6.321, 6.321, 0.034]  # kg m^2")?,
            context,
        )?,
        center_of_mass_without_motor_m: match table.get("centre_of_mass_without_motor") {
            Some(node) => context.constant(&node)?,
            None => 0.0,
        },
        motor_position_m: motor_position,
        aerodynamics: parts::read_aerodynamics(table, context, radius)?,
    };
    let environment = read_environment(table, context)?;
    let rail = read_rail(
        &table.required("rail", "{ length = 5.2, inclination = 85.0 }")?,
        context,
    )?;
    let mut flight = RocketFlight::new(rocket, motor, environment, rail);
    if let Some(node) = table.get("parachutes") {
        let mut names: Vec<String> = Vec::new();
        for item in node.array()? {
            let chute = read_parachute(&item, context)?;
            if names.contains(&chute.name) {
                return Err(item
                    .error(format!("a second parachute called `{}`", chute.name))
                    .expected("a name of its own for each parachute"));
            }
            names.push(chute.name.clone());
            flight = flight.parachute(chute);
        }
    }
    if let Some(node) = table.get("earth_rotation") {
        flight = flight.earth_rotation(node.boolean()?);
    }
    if let Some(node) = table.get("aerodynamics") {
        flight = flight.aerodynamics(node.boolean()?);
    }
    Ok(flight)
}

/// `atmosphere`, `gravity`, `elevation`, `latitude`.
fn read_environment(table: &Table<'_>, context: &Context<'_>) -> Result<Environment> {
    let atmosphere = match table.get("atmosphere") {
        None => Atmosphere::Isa,
        Some(node) if matches!(node.value, toml::de::DeValue::Table(_)) => {
            let t = node.table(&["profile"])?;
            let file = t.required("profile", "\"weather.csv\"")?;
            let path = parts::file_path(&file, "weather profile", "a weather-profile CSV")?;
            Atmosphere::Profile(std::sync::Arc::new(
                crate::kinds::laws::weather::read_weather_profile(&path)?,
            ))
        }
        Some(node) => match node.choice(&["isa", "us1976"])? {
            "us1976" => Atmosphere::Us1976,
            _ => Atmosphere::Isa,
        },
    };
    let gravity = match table.get("gravity") {
        None => GravityModel::Somigliana,
        Some(node) if matches!(node.value, toml::de::DeValue::String(_)) => {
            node.choice(&["somigliana"])?;
            GravityModel::Somigliana
        }
        Some(node) => GravityModel::Constant {
            gravity_m_s2: laws::positive_constant(&node, context)?,
        },
    };
    let number = |key: &str| -> Result<f64> {
        match table.get(key) {
            Some(node) => context.constant(&node),
            None => Ok(0.0),
        }
    };
    Environment::new(EnvironmentSpec {
        atmosphere,
        gravity,
        wind: Wind::calm(),
        elevation_m: number("elevation")?,
        latitude_deg: number("latitude")?,
    })
    .map_err(|e| table.error(format!("the environment cannot be built: {e}")))
}

/// `rail = { length, inclination, heading, upper_button, button_angle }`.
fn read_rail(node: &Node<'_>, context: &Context<'_>) -> Result<LaunchRail> {
    let t = node.table(RAIL_KEYS)?;
    let optional = |key: &str, default: f64| -> Result<f64> {
        match t.get(key) {
            Some(n) => context.constant(&n),
            None => Ok(default),
        }
    };
    let inclination = optional("inclination", 90.0)?;
    if !(inclination > 0.0 && inclination <= 90.0) {
        let message = format!(
            "a rail inclined {}° above the horizontal",
            format_number(inclination)
        );
        let error = match t.get("inclination") {
            Some(n) => n.error(message),
            None => t.error(message),
        };
        return Err(error.expected("an inclination above 0 and at most 90 degrees"));
    }
    Ok(LaunchRail {
        length_m: laws::non_negative_constant(&t.required("length", "5.2  # m")?, context)?,
        inclination_deg: inclination,
        heading_deg: optional("heading", 0.0)?,
        upper_button_position_m: match t.get("upper_button") {
            Some(n) => Some(context.constant(&n)?),
            None => None,
        },
        button_angle_deg: optional("button_angle", 45.0)?,
    })
}

/// A parachute: `name`, `cd_s`, `trigger` ("apogee" or a height), `lag`.
fn read_parachute(node: &Node<'_>, context: &Context<'_>) -> Result<Parachute> {
    let t = node.table(PARACHUTE_KEYS)?;
    let trigger_node = t.required("trigger", "\"apogee\" or a height on descent, m")?;
    let trigger = match trigger_node.value {
        toml::de::DeValue::String(_) => {
            trigger_node.choice(&["apogee"])?;
            ParachuteTrigger::Apogee
        }
        _ => ParachuteTrigger::HeightOnDescent {
            height_m: context.constant(&trigger_node)?,
        },
    };
    Ok(Parachute {
        name: t.required("name", "\"drogue\"")?.label()?.to_string(),
        drag_area_m2: laws::positive_constant(&t.required("cd_s", "1.0  # m^2")?, context)?,
        trigger,
        lag_s: match t.get("lag") {
            Some(n) => laws::non_negative_constant(&n, context)?,
            None => 0.0,
        },
    })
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
        let mut summarizing = report::Summarizing {
            inner: observer,
            summarizer,
        };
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
