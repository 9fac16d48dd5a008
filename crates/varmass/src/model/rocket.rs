//! Rockets: a particle with one expelled stream per stage and separations
//! that drop each spent stage's dry mass (theory §4).
//!
//! Stage k's engine expels its propellant with exhaust speed c_k relative to
//! the rocket, backwards along the thrust direction, so that its thrust is
//! q c_k along that direction ((8.19)-(8.21)). When stage k runs dry (event
//! `staging`) its dry mass is dropped with the rocket's own velocity (no
//! impulse) and stage k + 1's engine starts; the last stage's emptying is
//! `burnout`. Stages burn in order, the first at the start.

use super::error::{non_negative, positive, ModelError};
use super::particle::{Dimension, Particle, Separation, Trigger, Watch};
use super::stream::{MassStream, RateLaw, StreamVelocity, Table};
use super::{Force, ParticleSystem};
use crate::math::Vec3;

/// Standard gravity g0 used with a specific impulse, m/s².
pub const STANDARD_GRAVITY_M_S2: f64 = 9.80665;

/// How fast a stage's exhaust leaves, relative to the rocket.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Exhaust {
    /// The exhaust speed w, m/s.
    Speed {
        /// m/s.
        exhaust_speed_m_s: f64,
    },
    /// A specific impulse: c = Isp g0 with g0 = 9.80665 m/s².
    SpecificImpulse {
        /// Isp, s.
        specific_impulse_s: f64,
    },
}

impl Exhaust {
    /// The effective exhaust speed, m/s.
    pub fn speed_m_s(self) -> f64 {
        match self {
            Self::Speed { exhaust_speed_m_s } => exhaust_speed_m_s,
            Self::SpecificImpulse { specific_impulse_s } => {
                specific_impulse_s * STANDARD_GRAVITY_M_S2
            }
        }
    }
}

/// How a stage burns its propellant.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Burn {
    /// At a constant rate, all of it in `duration_s`.
    ConstantRate {
        /// Burn time, s.
        duration_s: f64,
    },
    /// q = alpha m (the exponential law (8.37) when alone), until the
    /// propellant is gone.
    Exponential {
        /// alpha, 1/s.
        alpha_per_s: f64,
    },
    /// From a thrust curve T(τ) (N against s from ignition): q = T / c.
    Thrust(Table),
}

/// One stage of a rocket.
#[derive(Debug, Clone, PartialEq)]
pub struct Stage {
    /// Name (its stream's name).
    pub name: String,
    /// Structure and engine, dropped at staging, kg.
    pub dry_mass_kg: f64,
    /// Propellant, kg.
    pub propellant_mass_kg: f64,
    /// Exhaust speed.
    pub exhaust: Exhaust,
    /// Burn law.
    pub burn: Burn,
}

impl Stage {
    /// A stage called `name` of `dry_mass_kg` structure and
    /// `propellant_mass_kg` propellant, whose engine's exhaust leaves at
    /// `exhaust_speed_m_s` relative to the rocket (its thrust q c, (8.19)).
    pub fn new(
        name: &str,
        dry_mass_kg: f64,
        propellant_mass_kg: f64,
        exhaust_speed_m_s: f64,
        burn: Burn,
    ) -> Self {
        Self {
            name: name.to_string(),
            dry_mass_kg,
            propellant_mass_kg,
            exhaust: Exhaust::Speed { exhaust_speed_m_s },
            burn,
        }
    }

    /// The same stage with its exhaust given as a specific impulse, s
    /// (c = Isp g0, g0 = 9.80665 m/s²).
    pub fn specific_impulse(mut self, specific_impulse_s: f64) -> Self {
        self.exhaust = Exhaust::SpecificImpulse { specific_impulse_s };
        self
    }
}

impl Burn {
    /// All the propellant at one rate, in `duration_s`.
    pub fn constant_rate(duration_s: f64) -> Self {
        Self::ConstantRate { duration_s }
    }

    /// q = alpha m until the propellant is gone ((8.37) when alone).
    pub fn exponential(alpha_per_s: f64) -> Self {
        Self::Exponential { alpha_per_s }
    }
}

/// Where the thrust points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ThrustDirection {
    /// A fixed unit direction (in 1-D: +z or −z).
    Fixed(Vec3),
    /// Along the velocity (a gravity turn); along the fallback while at rest.
    AlongVelocity {
        /// Unit direction used at rest.
        fallback: Vec3,
    },
}

/// A rocket: stages, payload, initial state, forces and what to watch.
#[derive(Debug, Clone)]
pub struct Rocket {
    /// Stages in firing order.
    pub stages: Vec<Stage>,
    /// Mass carried above the last stage, kg.
    pub payload_mass_kg: f64,
    /// Thrust direction.
    pub thrust_direction: ThrustDirection,
    /// The particle's state and environment: its mass, dry mass and streams
    /// are set from the stages; its forces, watches and stops are kept.
    pub body: Particle,
}

impl Rocket {
    /// A vertical rocket (1-D, thrust up), starting at rest at x = 0.
    pub fn vertical(stages: Vec<Stage>) -> Self {
        Self {
            stages,
            payload_mass_kg: 0.0,
            thrust_direction: ThrustDirection::Fixed(Vec3::z()),
            body: Particle::one_dimensional(0.0, 0.0, 1.0),
        }
    }

    /// A rocket in 3-D with the given thrust direction.
    pub fn three_dimensional(stages: Vec<Stage>, thrust_direction: ThrustDirection) -> Self {
        Self {
            stages,
            payload_mass_kg: 0.0,
            thrust_direction,
            body: Particle::three_dimensional(Vec3::zeros(), Vec3::zeros(), 1.0),
        }
    }

    /// Sets the payload, the mass carried above the last stage, kg.
    pub fn payload(mut self, payload_mass_kg: f64) -> Self {
        self.payload_mass_kg = payload_mass_kg;
        self
    }

    /// Adds a force.
    pub fn force(mut self, force: Force) -> Self {
        self.body.forces.push(force);
        self
    }

    /// Adds a watched condition.
    pub fn watch(mut self, watch: Watch) -> Self {
        self.body.watches.push(watch);
        self
    }

    /// Ends the run at the event of that name; `"apogee"` or `"impact"`
    /// without a watch of that name is watched too (see
    /// [`Particle::stop_on`]).
    pub fn stop_on(mut self, event: &str) -> Self {
        self.body.stop_on.push(event.to_string());
        self
    }

    /// Lift-off mass: all stages plus the payload, kg.
    pub fn initial_mass_kg(&self) -> f64 {
        self.payload_mass_kg
            + self
                .stages
                .iter()
                .map(|s| s.dry_mass_kg + s.propellant_mass_kg)
                .sum::<f64>()
    }

    /// The ideal velocity change Σ c_k ln(m_start,k / m_end,k) of the
    /// rocket equation (8.29), stage by stage, m/s. A stage whose thrust
    /// curve burns less than its propellant counts only what it burns (the
    /// rest leaves with the stage).
    pub fn delta_v_m_s(&self) -> f64 {
        let mut mass = self.initial_mass_kg();
        let mut dv = 0.0;
        for s in &self.stages {
            let burnt = match &s.burn {
                Burn::Thrust(table) => {
                    (table.integral() / s.exhaust.speed_m_s()).min(s.propellant_mass_kg)
                }
                _ => s.propellant_mass_kg,
            };
            dv += s.exhaust.speed_m_s() * (mass / (mass - burnt)).ln();
            mass -= s.propellant_mass_kg + s.dry_mass_kg;
        }
        dv
    }

    /// The particle this rocket is.
    pub fn particle(&self) -> Result<Particle, ModelError> {
        if self.stages.is_empty() {
            return Err(ModelError::Inconsistent {
                parameter: "stages".into(),
                reason: "a rocket needs at least one stage".into(),
            });
        }
        non_negative("payload_mass_kg", self.payload_mass_kg)?;
        let mut p = self.body.clone();
        p.mass_kg = self.initial_mass_kg();
        let last = self.stages.len() - 1;
        p.dry_mass_kg = self.payload_mass_kg + self.stages[last].dry_mass_kg;
        p.streams.clear();
        let direction = match self.thrust_direction {
            ThrustDirection::Fixed(d) => d,
            ThrustDirection::AlongVelocity { fallback } => fallback,
        };
        if !direction.norm().is_finite() || (direction.norm() - 1.0).abs() > 1e-9 {
            return Err(ModelError::OutOfRange {
                parameter: "thrust_direction".into(),
                value: direction.norm(),
                expected: "a unit vector",
            });
        }
        if p.dimension == Dimension::One && (direction.x != 0.0 || direction.y != 0.0) {
            return Err(ModelError::Inconsistent {
                parameter: "thrust_direction".into(),
                reason: "a 1-D rocket thrusts along the vertical line".into(),
            });
        }
        for (k, stage) in self.stages.iter().enumerate() {
            let p_name = format!("stages[{k}]");
            non_negative(format!("{p_name}.dry_mass_kg"), stage.dry_mass_kg)?;
            positive(
                format!("{p_name}.propellant_mass_kg"),
                stage.propellant_mass_kg,
            )?;
            let c = stage.exhaust.speed_m_s();
            positive(format!("{p_name}.exhaust_speed_m_s"), c)?;
            let rate = match &stage.burn {
                Burn::ConstantRate { duration_s } => {
                    positive(format!("{p_name}.duration_s"), *duration_s)?;
                    RateLaw::Constant {
                        rate_kg_s: stage.propellant_mass_kg / duration_s,
                        duration_s: *duration_s,
                    }
                }
                Burn::Exponential { alpha_per_s } => RateLaw::Exponential {
                    alpha_per_s: *alpha_per_s,
                },
                Burn::Thrust(table) => RateLaw::Thrust {
                    thrust_n: table.clone(),
                    exhaust_speed_m_s: c,
                },
            };
            let velocity = match self.thrust_direction {
                ThrustDirection::Fixed(d) => StreamVelocity::Relative(-d * c),
                ThrustDirection::AlongVelocity { fallback } => StreamVelocity::AlongVelocity {
                    speed_m_s: -c,
                    fallback_direction: fallback,
                },
            };
            let mut stream =
                MassStream::expel(&stage.name, rate, velocity, stage.propellant_mass_kg);
            stream.starts_active = k == 0;
            if k == last {
                stream.empty_event_name = Some("burnout".into());
            }
            p.streams.push(stream);
            if k < last {
                p.separations.push(Separation {
                    name: "staging".into(),
                    trigger: Trigger::StreamEmpty(stage.name.clone()),
                    drop_mass_kg: stage.dry_mass_kg,
                    start_streams: vec![self.stages[k + 1].name.clone()],
                });
            }
        }
        Ok(p)
    }

    /// Checks the rocket and builds the system to integrate.
    pub fn build(&self) -> Result<ParticleSystem, ModelError> {
        self.particle()?.build()
    }
}
