//! A rocket's flight in six degrees of freedom, from the rail to the
//! ground (theory §9.4, (V.60)–(V.69)), assembled from the library's
//! general parts: the flight **is** a [`RigidBody`](crate::model::rigid::RigidBody)
//! of variable mass in free flight (theory §5, the exit-point model with
//! jet damping, the migrating centre of mass and İ ω), run by
//! [`Augmented`](crate::model::Augmented) with scenario events, not a
//! hand-written ODE:
//!
//! - the motor's propellant is a mass element whose inertia about its own
//!   centre follows the grains' tables as a function of its mass
//!   (`InertiaLaw::Custom`, (V.35), (V.61));
//! - the exhaust is a stream q = T/c leaving at the nozzle with velocity
//!   −c along the axis relative to the body (`MassModel::ExitPoint`, (V.15),
//!   (V.62));
//! - gravity of the [`Environment`] at the centre of mass's height, and
//!   optionally the Coriolis force of the Earth's rotation, are forces (V.63);
//! - the aerodynamics (each surface's lift at its centre of pressure, the
//!   axial drag from C_d(Mach), power-on while the motor burns) are a
//!   [`BodyLoad`](crate::model::rigid::BodyLoad) (V.60), (V.64);
//! - the launch rail is the rigid body's [`Rail`](crate::model::rigid::Rail) (V.28), (V.65);
//! - each parachute is a drag force switched on by an event `lag_s` after
//!   its trigger, which also switches the rocket's aerodynamics off and
//!   holds the attitude (V.29), (V.66); a second parachute replaces the
//!   first, as in RocketPy;
//! - the events `apogee` (the centre of dry mass's vertical velocity falls
//!   through zero), `<parachute> trigger` and `landing` (the centre of dry
//!   mass reaches the ground, which ends the run), (V.67).
//!
//! # Frames
//!
//! Inertial: x east, y north, z up, origin on the ground at the launch
//! point (z is the height above the ground, the [`Environment`]'s heights).
//! Body axes: z along the rocket's axis towards the nose, origin B at the
//! rocket's axis coordinate 0 (the coordinates of [`RocketBody`] and of the
//! [`Aerodynamics`], RocketPy's `tail_to_nose`); the motor's axis
//! coordinates also grow towards the nose (RocketPy's
//! `nozzle_to_combustion_chamber`). At the start the centre of dry mass
//! (rocket and motor without propellant) is at the origin, as RocketPy's
//! state starts.

mod air;
mod build;
mod report;
mod summary;

pub use build::{Flight, AERODYNAMICS, APOGEE, EXHAUST, LANDING, MAX_SPEED, PROPELLANT};
pub use report::{euler_angles_deg, FLIGHT_QUANTITIES};
pub use summary::{Extreme, FlightInstant, FlightSummarizer, FlightSummary, ParachuteRecord};

use crate::aero::Aerodynamics;
use crate::environment::Environment;
use crate::integrate::Crossing;
use crate::model::Function;
use crate::motor::SolidMotor;

/// The rocket without its motor.
#[derive(Debug, Clone, PartialEq)]
pub struct RocketBody {
    /// Mass without the motor, kg.
    pub mass_kg: f64,
    /// Principal inertias (I11, I22, I33) about its centre of mass without
    /// the motor, kg m², the third about the axis.
    pub inertia_kg_m2: [f64; 3],
    /// Axis coordinate of its centre of mass without the motor, m.
    pub center_of_mass_without_motor_m: f64,
    /// Axis coordinate of the motor's origin (motor coordinate 0), m.
    pub motor_position_m: f64,
    /// Surfaces, reference radius and power-on/off drag curves.
    pub aerodynamics: Aerodynamics,
}

/// A launch rail.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaunchRail {
    /// Length, m.
    pub length_m: f64,
    /// Inclination above the horizontal, degrees (90: vertical).
    pub inclination_deg: f64,
    /// Heading, degrees clockwise from north.
    pub heading_deg: f64,
    /// Axis coordinate of the upper rail button, m, if any: the rocket is
    /// free when it has travelled the rail's length less the distance from
    /// the nozzle to that button (RocketPy's rule, (V.65)); without buttons
    /// it travels the whole length.
    pub upper_button_position_m: Option<f64>,
    /// The rail buttons' angular position, degrees: the initial roll
    /// (RocketPy's third Euler angle).
    pub button_angle_deg: f64,
}

/// When a parachute is released (its event `<name> trigger`, except at
/// apogee, which is the `apogee` event itself); it opens `lag_s` later.
#[derive(Clone)]
pub enum ParachuteTrigger {
    /// At apogee.
    Apogee,
    /// When the centre of dry mass descends through this height above the
    /// ground, m.
    HeightOnDescent {
        /// The height, m.
        height_m: f64,
    },
    /// `delay_s` after the first firing of one of the flight's events
    /// (`rail_exit`, `propellant empty`, `exhaust end`, `apogee`, another
    /// parachute's opening or trigger, ...).
    After {
        /// The event's name.
        event: String,
        /// The delay, s (>= 0).
        delay_s: f64,
    },
    /// At the first zero of a function of the values `[t, state...,
    /// quantities...]` (the flight model's state and
    /// [`Model::quantities`](crate::model::Model::quantities), in order)
    /// crossed in `crossing`'s direction.
    When {
        /// The function.
        function: Function,
        /// Which crossings count.
        crossing: Crossing,
    },
}

impl std::fmt::Debug for ParachuteTrigger {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Apogee => write!(f, "Apogee"),
            Self::HeightOnDescent { height_m } => f
                .debug_struct("HeightOnDescent")
                .field("height_m", height_m)
                .finish(),
            Self::After { event, delay_s } => f
                .debug_struct("After")
                .field("event", event)
                .field("delay_s", delay_s)
                .finish(),
            Self::When { crossing, .. } => f
                .debug_struct("When")
                .field("crossing", crossing)
                .finish_non_exhaustive(),
        }
    }
}

/// A parachute: a drag −½ ρ (C_d S) |v| v on the rocket (V.66).
#[derive(Debug, Clone)]
pub struct Parachute {
    /// Name (its force and events are called after it).
    pub name: String,
    /// Drag area C_d S, m².
    pub drag_area_m2: f64,
    /// When it is released.
    pub trigger: ParachuteTrigger,
    /// Time from the trigger to the open canopy, s.
    pub lag_s: f64,
    /// The air the open canopy carries along (RocketPy's), if modelled.
    pub added_mass: Option<CanopyAddedMass>,
}

/// The air an open canopy drags along with it, as RocketPy models it
/// (V.75): m_a = k_a ρ (2/3) π R² h with
/// k_a = 1.068 (1 − 1.465 P − 0.25975 P² + 1.2626 P³), so that under the
/// canopy (m + m_a) a = D − m g ẑ, with the Coriolis acceleration added
/// unscaled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CanopyAddedMass {
    /// Canopy radius R, m (RocketPy's default: √(C_d S / (1.4 π))).
    pub radius_m: f64,
    /// Canopy height h, m (RocketPy's default: the radius).
    pub height_m: f64,
    /// Geometric porosity P (open area over canopy area; RocketPy's
    /// default 0.0432, which makes k_a ≈ 1).
    pub porosity: f64,
}

impl CanopyAddedMass {
    /// RocketPy's defaults for a canopy of drag area `drag_area_m2`:
    /// R = √(C_d S / (1.4 π)), h = R, P = 0.0432.
    pub fn rocketpy_default(drag_area_m2: f64) -> Self {
        let radius_m = (drag_area_m2 / (1.4 * std::f64::consts::PI)).sqrt();
        Self {
            radius_m,
            height_m: radius_m,
            porosity: 0.0432,
        }
    }

    /// k_a of the porosity (V.75).
    pub fn coefficient(&self) -> f64 {
        let p = self.porosity;
        1.068 * (1.0 - 1.465 * p - 0.25975 * p * p + 1.2626 * p * p * p)
    }

    /// m_a in air of density `density_kg_m3`, kg (V.75).
    pub fn mass_kg(&self, density_kg_m3: f64) -> f64 {
        self.coefficient()
            * density_kg_m3
            * (2.0 / 3.0)
            * std::f64::consts::PI
            * self.radius_m
            * self.radius_m
            * self.height_m
    }
}

/// Everything a flight is built from; [`RocketFlight::build`] makes the
/// rigid body and its events.
#[derive(Debug, Clone)]
pub struct RocketFlight {
    /// The rocket without its motor.
    pub rocket: RocketBody,
    /// The motor.
    pub motor: SolidMotor,
    /// Atmosphere, gravity, wind and the site.
    pub environment: Environment,
    /// The launch rail.
    pub rail: LaunchRail,
    /// Parachutes, in any order.
    pub parachutes: Vec<Parachute>,
    /// Whether the aerodynamic load acts (false: a vacuum flight, for checks).
    pub aerodynamics_on: bool,
    /// Whether the Coriolis force of the Earth's rotation acts (RocketPy
    /// includes it).
    pub earth_rotation: bool,
    /// Whether the attitude is integrated in non-rolling axes about the
    /// rocket's axis (theory (V.84), the default: the same flight, and the
    /// roll no longer sets the steps), or in body axes.
    pub non_rolling: bool,
}

impl RocketFlight {
    /// A flight with aerodynamics and the Earth's rotation, no parachutes.
    pub fn new(
        rocket: RocketBody,
        motor: SolidMotor,
        environment: Environment,
        rail: LaunchRail,
    ) -> Self {
        Self {
            rocket,
            motor,
            environment,
            rail,
            parachutes: Vec::new(),
            aerodynamics_on: true,
            earth_rotation: true,
            non_rolling: true,
        }
    }

    /// Adds a parachute.
    pub fn parachute(mut self, parachute: Parachute) -> Self {
        self.parachutes.push(parachute);
        self
    }

    /// Switches the aerodynamic load off (or on).
    pub fn aerodynamics(mut self, on: bool) -> Self {
        self.aerodynamics_on = on;
        self
    }

    /// Integrates the attitude in non-rolling axes (true, the default) or in
    /// body axes (false) (theory (V.84)).
    pub fn non_rolling(mut self, on: bool) -> Self {
        self.non_rolling = on;
        self
    }

    /// Switches the Coriolis force of the Earth's rotation off (or on).
    pub fn earth_rotation(mut self, on: bool) -> Self {
        self.earth_rotation = on;
        self
    }
}
