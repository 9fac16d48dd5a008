//! The air and gravity a rocket flies through (theory §9.2, (V.40)–(V.49)):
//! standard atmospheres, a measured or reanalysed profile, gravity against
//! height and wind.
//!
//! - [`Atmosphere`]: the state of the air ([`AirState`]: temperature,
//!   pressure, density, speed of sound, viscosity) at a geometric altitude
//!   above sea level, from the ISA ([`Atmosphere::Isa`], ISO 2533, RocketPy's
//!   default), the US Standard Atmosphere 1976 to 86 km
//!   ([`Atmosphere::Us1976`]) or a table of height, pressure and temperature
//!   ([`Atmosphere::Profile`], such as the weather profiles RocketPy builds
//!   from ERA5 reanalyses).
//! - [`Gravity`]: constant, or WGS84 normal gravity (Somigliana) with
//!   RocketPy's second-order height correction at a latitude.
//! - [`Wind`]: a constant horizontal vector, or a profile against height.
//! - [`Environment`]: the three together with the launch site's elevation
//!   and latitude, evaluated at a height above the ground.
//!
//! Nothing here reads files (the command line reads the weather CSVs) and
//! no evaluation allocates. Bad parameters are [`EnvironmentError`]s, never
//! panics.
//!
//! **Outside a model's range the altitude is clamped**: the state is the one
//! at the nearest end of the range (the profile's constant extrapolation,
//! as RocketPy's; for the standard atmospheres the state at their top,
//! 80 km geopotential for the ISA and 86 km geometric for the US 1976).
//! [`Atmosphere::try_air_state`] refuses such altitudes instead.

mod gravity;
mod profile;
mod standard;
mod wind;

pub use gravity::{Gravity, Somigliana};
pub use profile::{AtmosphereProfile, ProfileNode, WindNode, WindProfile};
pub use standard::{
    geometric_altitude_m, geopotential_altitude_m, AIR_GAS_CONSTANT_J_KG_K, GEOPOTENTIAL_RADIUS_M,
    HEAT_CAPACITY_RATIO, MOLAR_MASS_AIR_KG_MOL, STANDARD_GRAVITY_M_S2, SUTHERLAND_BETA_KG_M_S_K05,
    SUTHERLAND_TEMPERATURE_K, UNIVERSAL_GAS_CONSTANT_J_MOL_K,
};
pub use wind::{HorizontalWind, SiteWind, Wind};

use std::sync::Arc;

/// Parameters of an environment that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum EnvironmentError {
    /// A number is not finite, or outside its allowed range.
    #[error("{parameter} must be {expected}, got {value}")]
    OutOfRange {
        /// The parameter, such as `latitude_deg` or `nodes[3].pressure_pa`.
        parameter: String,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// A table's heights do not strictly increase.
    #[error(
        "the heights must increase strictly: node {index} is at {height_m} m, \
         not above the {previous_height_m} m before it"
    )]
    HeightsNotIncreasing {
        /// The node out of order, from 0.
        index: usize,
        /// Its height, m.
        height_m: f64,
        /// The height of the node before it, m.
        previous_height_m: f64,
    },
    /// A table with fewer than two nodes.
    #[error("a profile needs at least 2 nodes, got {count}")]
    TooFewNodes {
        /// Nodes given.
        count: usize,
    },
    /// An altitude outside the atmosphere's range ([`Atmosphere::try_air_state`]).
    #[error("altitude {altitude_m} m is outside the model's range {bottom_m} m to {top_m} m")]
    AltitudeOutOfRange {
        /// The altitude asked for, m above sea level.
        altitude_m: f64,
        /// The lowest altitude of the model, m.
        bottom_m: f64,
        /// The highest altitude of the model, m.
        top_m: f64,
    },
}

/// `Ok` when `value` is finite.
pub(crate) fn finite(parameter: impl Into<String>, value: f64) -> Result<(), EnvironmentError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(EnvironmentError::OutOfRange {
            parameter: parameter.into(),
            value,
            expected: "finite",
        })
    }
}

/// `Ok` when `value` is finite and > 0.
pub(crate) fn positive(parameter: impl Into<String>, value: f64) -> Result<(), EnvironmentError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(EnvironmentError::OutOfRange {
            parameter: parameter.into(),
            value,
            expected: "finite and positive",
        })
    }
}

/// The state of the air at one altitude (V.40)–(V.43).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirState {
    /// Kinetic temperature T, K.
    pub temperature_k: f64,
    /// Pressure p, Pa.
    pub pressure_pa: f64,
    /// Density ρ = p / (R T) (with the molecular temperature in the US 1976), kg/m³.
    pub density_kg_m3: f64,
    /// Speed of sound a = √(γ R T), m/s.
    pub speed_of_sound_m_s: f64,
    /// Dynamic viscosity μ (Sutherland's law (V.43)), Pa s.
    pub dynamic_viscosity_pa_s: f64,
}

/// A model of the atmosphere: the [`AirState`] at a geometric altitude above
/// sea level.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Atmosphere {
    /// The International Standard Atmosphere (ISO 2533), RocketPy's default,
    /// −2 km to 80 km geopotential, computed exactly in geopotential height
    /// (V.41). RocketPy samples it instead (see theory §9.2).
    Isa,
    /// The US Standard Atmosphere 1976 from −5 km to 86 km geometric (V.42),
    /// with its molecular-temperature scale above 80 km.
    Us1976,
    /// A table of (height, pressure, temperature) nodes, linear between
    /// them, constant beyond (V.44).
    Profile(Arc<AtmosphereProfile>),
}

impl Atmosphere {
    /// The air at the geometric altitude `altitude_m` above sea level, the
    /// altitude clamped into [`Atmosphere::altitude_range_m`].
    #[inline]
    pub fn air_state(&self, altitude_m: f64) -> AirState {
        match self {
            Self::Isa => standard::isa_air_state(altitude_m),
            Self::Us1976 => standard::us1976_air_state(altitude_m),
            Self::Profile(profile) => profile.air_state(altitude_m),
        }
    }

    /// [`Atmosphere::air_state`], refusing an altitude outside the model's
    /// range (or not finite) instead of clamping it.
    pub fn try_air_state(&self, altitude_m: f64) -> Result<AirState, EnvironmentError> {
        let (bottom_m, top_m) = self.altitude_range_m();
        if (bottom_m..=top_m).contains(&altitude_m) {
            Ok(self.air_state(altitude_m))
        } else {
            Err(EnvironmentError::AltitudeOutOfRange {
                altitude_m,
                bottom_m,
                top_m,
            })
        }
    }

    /// Density alone, kg/m³ (the same as `air_state(altitude_m).density_kg_m3`).
    #[inline]
    pub fn density_kg_m3(&self, altitude_m: f64) -> f64 {
        self.density_and_speed_of_sound(altitude_m).0
    }

    /// The density ρ, kg/m³, and the speed of sound a, m/s, at the geometric
    /// altitude `altitude_m` (V.41), (V.42): `air_state(altitude_m)`'s
    /// `density_kg_m3` and `speed_of_sound_m_s` bit for bit, without the
    /// rest (a standard atmosphere skips its kinetic temperature and
    /// Sutherland's viscosity (V.43)). Allocates nothing.
    #[inline]
    pub fn density_and_speed_of_sound(&self, altitude_m: f64) -> (f64, f64) {
        match self {
            Self::Isa => standard::isa_density_speed(altitude_m),
            Self::Us1976 => standard::us1976_density_speed(altitude_m),
            Self::Profile(profile) => {
                let air = profile.air_state(altitude_m);
                (air.density_kg_m3, air.speed_of_sound_m_s)
            }
        }
    }

    /// The lowest and highest geometric altitudes (m above sea level) the
    /// model covers; beyond them [`Atmosphere::air_state`] clamps.
    pub fn altitude_range_m(&self) -> (f64, f64) {
        match self {
            Self::Isa => standard::ISA_RANGE_M,
            Self::Us1976 => standard::US1976_RANGE_M,
            Self::Profile(profile) => profile.height_range_m(),
        }
    }
}

/// An [`Atmosphere`] seen from a launch site: the air at a height z above
/// the ground is the model's at z + the site's elevation. The density of a
/// drag (`Density::Atmosphere`).
#[derive(Debug, Clone, PartialEq)]
pub struct SiteAtmosphere {
    /// The model.
    pub atmosphere: Atmosphere,
    /// The ground's elevation above sea level, m.
    pub elevation_m: f64,
}

impl SiteAtmosphere {
    /// The air at `height_m` above the ground.
    #[inline]
    pub fn air_state(&self, height_m: f64) -> AirState {
        self.atmosphere.air_state(height_m + self.elevation_m)
    }

    /// The density at `height_m` above the ground, kg/m³
    /// ([`Atmosphere::density_kg_m3`]).
    #[inline]
    pub fn density_kg_m3(&self, height_m: f64) -> f64 {
        self.atmosphere.density_kg_m3(height_m + self.elevation_m)
    }

    /// Checks that the elevation is finite.
    pub fn validate(&self) -> Result<(), EnvironmentError> {
        finite("elevation_m", self.elevation_m)
    }
}

/// The environment of a flight: atmosphere, gravity and wind over a launch
/// site at `elevation_m` above sea level and `latitude_deg`. Heights passed
/// to its methods are above the ground (AGL); the models see them above
/// sea level.
#[derive(Debug, Clone, PartialEq)]
pub struct Environment {
    atmosphere: Atmosphere,
    gravity: Gravity,
    wind: Wind,
    elevation_m: f64,
    latitude_deg: f64,
}

/// How gravity is to be computed in an [`Environment`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum GravityModel {
    /// The same everywhere, m/s².
    Constant {
        /// g, m/s².
        gravity_m_s2: f64,
    },
    /// WGS84 normal gravity at the site's latitude with RocketPy's height
    /// correction (V.45), (V.46).
    Somigliana,
}

/// What an [`Environment`] is built from (see [`Environment::new`]).
#[derive(Debug, Clone, PartialEq)]
pub struct EnvironmentSpec {
    /// The atmosphere.
    pub atmosphere: Atmosphere,
    /// The gravity model.
    pub gravity: GravityModel,
    /// The wind.
    pub wind: Wind,
    /// The launch site's elevation above sea level, m.
    pub elevation_m: f64,
    /// The launch site's geodetic latitude, degrees (−90 to 90).
    pub latitude_deg: f64,
}

impl Default for EnvironmentSpec {
    /// RocketPy's defaults: the ISA, Somigliana gravity, no wind, at sea
    /// level on the equator.
    fn default() -> Self {
        Self {
            atmosphere: Atmosphere::Isa,
            gravity: GravityModel::Somigliana,
            wind: Wind::calm(),
            elevation_m: 0.0,
            latitude_deg: 0.0,
        }
    }
}

impl Environment {
    /// Checks `spec` and builds the environment.
    pub fn new(spec: EnvironmentSpec) -> Result<Self, EnvironmentError> {
        finite("elevation_m", spec.elevation_m)?;
        if !(-90.0..=90.0).contains(&spec.latitude_deg) {
            return Err(EnvironmentError::OutOfRange {
                parameter: "latitude_deg".into(),
                value: spec.latitude_deg,
                expected: "between -90 and 90",
            });
        }
        let gravity = match spec.gravity {
            GravityModel::Constant { gravity_m_s2 } => {
                finite("gravity_m_s2", gravity_m_s2)?;
                Gravity::Constant { gravity_m_s2 }
            }
            GravityModel::Somigliana => Gravity::Somigliana(Somigliana::new(spec.latitude_deg)?),
        };
        spec.wind.validate()?;
        Ok(Self {
            atmosphere: spec.atmosphere,
            gravity,
            wind: spec.wind,
            elevation_m: spec.elevation_m,
            latitude_deg: spec.latitude_deg,
        })
    }

    /// The atmosphere model.
    pub fn atmosphere(&self) -> &Atmosphere {
        &self.atmosphere
    }

    /// The gravity model.
    pub fn gravity(&self) -> &Gravity {
        &self.gravity
    }

    /// The wind model.
    pub fn wind(&self) -> &Wind {
        &self.wind
    }

    /// The launch site's elevation above sea level, m.
    pub fn elevation_m(&self) -> f64 {
        self.elevation_m
    }

    /// The launch site's latitude, degrees.
    pub fn latitude_deg(&self) -> f64 {
        self.latitude_deg
    }

    /// The air at `height_m` above the ground.
    #[inline]
    pub fn air_state(&self, height_m: f64) -> AirState {
        self.atmosphere.air_state(height_m + self.elevation_m)
    }

    /// The density ρ, kg/m³, and the speed of sound a, m/s, at `height_m`
    /// above the ground: `air_state(height_m)`'s, bit for bit
    /// ([`Atmosphere::density_and_speed_of_sound`]).
    #[inline]
    pub fn density_and_speed_of_sound(&self, height_m: f64) -> (f64, f64) {
        self.atmosphere
            .density_and_speed_of_sound(height_m + self.elevation_m)
    }

    /// The density at `height_m` above the ground, kg/m³: `air_state(height_m)`'s.
    #[inline]
    pub fn density_kg_m3(&self, height_m: f64) -> f64 {
        self.atmosphere.density_kg_m3(height_m + self.elevation_m)
    }

    /// The magnitude of gravity at `height_m` above the ground, m/s².
    #[inline]
    pub fn gravity_m_s2(&self, height_m: f64) -> f64 {
        self.gravity.at_altitude_m_s2(height_m + self.elevation_m)
    }

    /// The wind at `height_m` above the ground.
    #[inline]
    pub fn wind_at(&self, height_m: f64) -> HorizontalWind {
        self.wind.at_altitude(height_m + self.elevation_m)
    }

    /// The environment as a drag's density source: its atmosphere over its
    /// launch site.
    pub fn site_atmosphere(&self) -> SiteAtmosphere {
        SiteAtmosphere {
            atmosphere: self.atmosphere.clone(),
            elevation_m: self.elevation_m,
        }
    }
}
