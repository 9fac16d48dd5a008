//! External forces on a particle (the F of (8.15)-(8.18)), in the inertial
//! frame, N.
//!
//! Gravity acts on the *current* mass m(t). Drag is the quadratic law
//! F = −½ ρ C_d A |v_air| v_air with v_air = v − wind, with a constant C_d
//! or one that depends on the state (C_d(|v|), C_d(Mach)).
//!
//! **Flat Earth and round planet.** [`Force::UniformGravity`] and
//! [`Force::InverseSquareGravity`] are flat-Earth forces: the ground is the
//! plane z = 0, z is the altitude and gravity points along −z everywhere.
//! [`Force::CentralGravity`] is the gravity of a round planet (V.1) in the
//! planet-centred inertial frame of [`super::planet`]. [`Force::Drag`] is
//! flat-Earth too (ρ at the altitude z, air at rest apart from the wind)
//! unless the particle has a [`Planet`](super::Planet): then ρ is taken at
//! the altitude |r| − R above the sphere and the air turns with the planet
//! ([`Force::force_about_planet_n`]).
//!
//! **A launch site's environment** (theory §9.2, `force/environment_forces.rs`):
//! [`Force::DragInWind`], a drag whose wind varies with height (a
//! [`SiteWind`]: constant, a table, or an atmosphere profile's winds), and
//! [`Force::SomiglianaGravity`], WGS84 gravity against height; both
//! flat-Earth, both out of line.

mod environment_forces;

pub use environment_forces::DragCoefficient;

use std::fmt;
use std::sync::Arc;

use super::error::{finite, non_negative, positive, ModelError};
use super::kinematics::Kinematics;
use super::planet::{central_gravity_m_s2, central_potential_j_kg, Planet};
use super::stream::Table;
use crate::environment::{SiteAtmosphere, SiteWind, Somigliana};
use crate::math::Vec3;

/// A force given as a closure of the body's kinematics; returns N.
pub type ForceFunction = Arc<dyn Fn(&Kinematics) -> Vec3 + Send + Sync>;
/// A drag coefficient given as a closure of the body's kinematics
/// (C_d(|v|), C_d(Mach)); dimensionless.
pub type DragCoefficientFunction = Arc<dyn Fn(&Kinematics) -> f64 + Send + Sync>;

/// Air density against altitude (m), kg/m³: the altitude is z over a flat
/// Earth, |r| − R above a round planet's sphere.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Density {
    /// The same everywhere.
    Constant {
        /// kg/m³.
        density_kg_m3: f64,
    },
    /// ρ = ρ0 exp(−z / H).
    Exponential {
        /// ρ0 at z = 0, kg/m³.
        sea_level_kg_m3: f64,
        /// Scale height H, m.
        scale_height_m: f64,
    },
    /// Interpolated in a table of density (kg/m³) against altitude (m).
    Table(Table),
    /// The density of an atmosphere model (ISA, US 1976, a weather profile)
    /// at the altitude plus the launch site's elevation above sea level
    /// (theory §9.2, (V.48)).
    Atmosphere(SiteAtmosphere),
}

impl Density {
    /// Checks the parameters; errors name them under `p`.
    pub(crate) fn validate(&self, p: &str) -> Result<(), ModelError> {
        match self {
            Self::Constant { density_kg_m3 } => {
                non_negative(format!("{p}.density_kg_m3"), *density_kg_m3)
            }
            Self::Exponential {
                sea_level_kg_m3,
                scale_height_m,
            } => {
                non_negative(format!("{p}.sea_level_kg_m3"), *sea_level_kg_m3)?;
                positive(format!("{p}.scale_height_m"), *scale_height_m)
            }
            Self::Table(table) => match table.values().iter().find(|v| **v < 0.0) {
                Some(&bad) => Err(ModelError::OutOfRange {
                    parameter: format!("{p}.densities_kg_m3"),
                    value: bad,
                    expected: "non-negative",
                }),
                None => Ok(()),
            },
            Self::Atmosphere(site) => finite(format!("{p}.elevation_m"), site.elevation_m),
        }
    }

    /// ρ(z), kg/m³.
    #[inline]
    pub fn at_altitude(&self, altitude_m: f64) -> f64 {
        match self {
            Self::Constant { density_kg_m3 } => *density_kg_m3,
            Self::Exponential {
                sea_level_kg_m3,
                scale_height_m,
            } => sea_level_kg_m3 * (-altitude_m / scale_height_m).exp(),
            Self::Table(table) => table.value(altitude_m),
            Self::Atmosphere(site) => atmosphere_density_kg_m3(site, altitude_m),
        }
    }
}

/// ρ of [`Density::Atmosphere`], out of line so that the other densities'
/// inlined path stays short.
#[inline(never)]
fn atmosphere_density_kg_m3(site: &SiteAtmosphere, altitude_m: f64) -> f64 {
    site.density_kg_m3(altitude_m)
}

/// One external force.
#[derive(Clone)]
#[non_exhaustive]
pub enum Force {
    /// Uniform gravity −m g ẑ on the current mass (V.21). Flat-Earth: z is
    /// the altitude (refused on a particle with a round planet).
    UniformGravity {
        /// g, m/s².
        gravity_m_s2: f64,
    },
    /// Inverse-square gravity over a flat, non-rotating ground:
    /// −m g0 (R / (R + z))² ẑ (V.21). Flat-Earth: z is the altitude and the force
    /// is always along −z (refused on a particle with a round planet; use
    /// [`Force::CentralGravity`] there).
    InverseSquareGravity {
        /// g0 at z = 0, m/s².
        surface_gravity_m_s2: f64,
        /// Planet radius R, m.
        radius_m: f64,
    },
    /// Quadratic drag −½ ρ(h) C_d A |v_air| v_air (V.22), (V.8). Flat-Earth (no planet
    /// on the particle): h = z and v_air = v − wind. With a round planet:
    /// h = |r| − R and v_air = v − ω × r − wind, the air turning with the
    /// planet and the wind a constant vector in the inertial axes.
    Drag {
        /// Drag coefficient C_d (dimensionless).
        drag_coefficient: f64,
        /// Reference area A, m².
        reference_area_m2: f64,
        /// Air density.
        density: Density,
        /// Wind velocity, m/s.
        wind_m_s: Vec3,
    },
    /// Quadratic drag −½ ρ(z) C_d(k) A |v − wind| (v − wind) whose
    /// coefficient is a function of the kinematics k (C_d of the speed, or
    /// of a Mach number the function computes); [`Force::Drag`] is the
    /// constant case (and its faster path). The coefficient is used as the
    /// function gives it.
    VariableDrag {
        /// C_d(k), dimensionless.
        drag_coefficient: DragCoefficientFunction,
        /// Reference area A, m².
        reference_area_m2: f64,
        /// Air density.
        density: Density,
        /// Wind velocity, m/s.
        wind_m_s: Vec3,
    },
    /// Quadratic drag in a wind that varies with height, (V.22) with (V.47):
    /// −½ ρ(z) C_d A |v_air| v_air, v_air = v − w(z + z_site), the wind's
    /// (east, north) along (x, y) at the body's height z above the ground
    /// plus the wind's `elevation_m` above sea level (a profile's heights
    /// are above sea level). Flat-Earth only (refused on a particle with a
    /// round planet and on a 1-D particle: the wind is horizontal). A
    /// constant wind is cheaper as [`Force::Drag`]. Build it with
    /// [`Force::drag_in_wind`] for a constant C_d.
    DragInWind {
        /// C_d, a number or a function of the kinematics.
        drag_coefficient: DragCoefficient,
        /// Reference area A, m².
        reference_area_m2: f64,
        /// Air density (its own elevation, for [`Density::Atmosphere`]).
        density: Density,
        /// The wind over the launch site.
        wind: SiteWind,
    },
    /// WGS84 normal gravity −m g(φ, z + z_site) ẑ of (V.45), (V.46) on the
    /// current mass: flat Earth, z up, z the height above the ground and
    /// z_site the ground's elevation above sea level (RocketPy takes h in
    /// (V.46) above sea level). Its potential energy is (V.70), zero at
    /// z = 0. Refused on a particle with a round planet. Build it with
    /// [`Force::somigliana_gravity`].
    SomiglianaGravity {
        /// g at the latitude φ, against the height above sea level.
        gravity: Somigliana,
        /// The ground's elevation above sea level z_site, m.
        elevation_m: f64,
    },
    /// The gravity of a round planet (V.1), in the planet-centred inertial
    /// frame (z along the planet's axis): −m μ r/r³ − m (3/2) J2 μ R²/r⁵
    /// [x (1 − 5z²/r²), y (1 − 5z²/r²), z (3 − 5z²/r²)], on the current
    /// mass. Its potential energy is m U, U = −μ/r + μ J2 R² (3z²/r² − 1) /
    /// (2r³), zero at infinity. Build it with [`Force::central_gravity`].
    CentralGravity {
        /// Gravitational parameter μ, m³/s².
        mu_m3_s2: f64,
        /// Reference radius R of J2, m.
        radius_m: f64,
        /// Second zonal harmonic J2 (0: purely central).
        j2: f64,
    },
    /// A constant force, N.
    Constant(Vec3),
    /// Any force of (t, state), N.
    Custom(ForceFunction),
}

impl fmt::Debug for Force {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::UniformGravity { gravity_m_s2 } => write!(f, "UniformGravity({gravity_m_s2})"),
            Self::InverseSquareGravity {
                surface_gravity_m_s2,
                radius_m,
            } => write!(
                f,
                "InverseSquareGravity({surface_gravity_m_s2}, {radius_m})"
            ),
            Self::Drag {
                drag_coefficient,
                reference_area_m2,
                density,
                ..
            } => write!(
                f,
                "Drag(Cd {drag_coefficient}, A {reference_area_m2}, {density:?})"
            ),
            Self::VariableDrag {
                reference_area_m2,
                density,
                ..
            } => write!(
                f,
                "VariableDrag(Cd(..), A {reference_area_m2}, {density:?})"
            ),
            Self::CentralGravity {
                mu_m3_s2,
                radius_m,
                j2,
            } => write!(f, "CentralGravity({mu_m3_s2}, {radius_m}, J2 {j2})"),
            Self::DragInWind {
                drag_coefficient,
                reference_area_m2,
                density,
                wind,
            } => write!(
                f,
                "DragInWind(Cd {drag_coefficient:?}, A {reference_area_m2}, {density:?}, {wind:?})"
            ),
            Self::SomiglianaGravity {
                gravity,
                elevation_m,
            } => write!(
                f,
                "SomiglianaGravity({} deg, elevation {elevation_m})",
                gravity.latitude_deg()
            ),
            Self::Constant(v) => write!(f, "Constant({v:?})"),
            Self::Custom(_) => write!(f, "Custom(..)"),
        }
    }
}

impl Force {
    /// The gravity of `planet` (V.1): [`Force::CentralGravity`] with its μ,
    /// radius and J2.
    pub fn central_gravity(planet: &Planet) -> Self {
        Self::CentralGravity {
            mu_m3_s2: planet.mu_m3_s2,
            radius_m: planet.radius_m,
            j2: planet.j2,
        }
    }

    /// Whether the force assumes a flat Earth with z the altitude (uniform,
    /// inverse-square and Somigliana gravity along −z).
    pub fn is_flat_earth_gravity(&self) -> bool {
        matches!(
            self,
            Self::UniformGravity { .. }
                | Self::InverseSquareGravity { .. }
                | Self::SomiglianaGravity { .. }
        )
    }

    /// Whether the force is a drag ([`Force::Drag`], [`Force::VariableDrag`]
    /// or [`Force::DragInWind`]).
    pub fn is_drag(&self) -> bool {
        matches!(
            self,
            Self::Drag { .. } | Self::VariableDrag { .. } | Self::DragInWind { .. }
        )
    }

    /// A drag's density and its wind at the kinematics `k` (flat Earth: the
    /// wind at the height z), m/s; `None` for other forces.
    pub fn drag_air(&self, k: &Kinematics) -> Option<(&Density, Vec3)> {
        match self {
            Self::Drag {
                density, wind_m_s, ..
            }
            | Self::VariableDrag {
                density, wind_m_s, ..
            } => Some((density, *wind_m_s)),
            Self::DragInWind { density, wind, .. } => {
                Some((density, wind.velocity_m_s(k.position_m.z)))
            }
            _ => None,
        }
    }

    /// Checks the parameters; errors name them under `p` (such as `forces[0]`).
    pub(crate) fn validate(&self, p: &str) -> Result<(), ModelError> {
        let vector = |name: &str, v: &Vec3| {
            (0..3).try_for_each(|i| finite(format!("{p}.{name}[{i}]"), v[i]))
        };
        match self {
            Self::UniformGravity { gravity_m_s2 } => {
                finite(format!("{p}.gravity_m_s2"), *gravity_m_s2)
            }
            Self::InverseSquareGravity {
                surface_gravity_m_s2,
                radius_m,
            } => {
                finite(format!("{p}.surface_gravity_m_s2"), *surface_gravity_m_s2)?;
                positive(format!("{p}.radius_m"), *radius_m)
            }
            Self::Drag {
                drag_coefficient,
                reference_area_m2,
                density,
                wind_m_s,
            } => {
                non_negative(format!("{p}.drag_coefficient"), *drag_coefficient)?;
                non_negative(format!("{p}.reference_area_m2"), *reference_area_m2)?;
                density.validate(&format!("{p}.density"))?;
                vector("wind_m_s", wind_m_s)
            }
            Self::VariableDrag {
                reference_area_m2,
                density,
                wind_m_s,
                ..
            } => {
                non_negative(format!("{p}.reference_area_m2"), *reference_area_m2)?;
                density.validate(&format!("{p}.density"))?;
                vector("wind_m_s", wind_m_s)
            }
            Self::CentralGravity {
                mu_m3_s2,
                radius_m,
                j2,
            } => {
                positive(format!("{p}.mu_m3_s2"), *mu_m3_s2)?;
                positive(format!("{p}.radius_m"), *radius_m)?;
                non_negative(format!("{p}.j2"), *j2)
            }
            Self::DragInWind {
                drag_coefficient,
                reference_area_m2,
                density,
                wind,
            } => environment_forces::validate_drag_in_wind(
                p,
                drag_coefficient,
                *reference_area_m2,
                density,
                wind,
            ),
            Self::SomiglianaGravity { elevation_m, .. } => {
                finite(format!("{p}.elevation_m"), *elevation_m)
            }
            Self::Constant(v) => vector("force_n", v),
            Self::Custom(_) => Ok(()),
        }
    }

    /// The force, N, over a flat Earth (see the module's note): a drag's
    /// density at the altitude z, its air at rest apart from the wind.
    #[inline]
    pub fn force_n(&self, k: &Kinematics) -> Vec3 {
        match self {
            Self::UniformGravity { gravity_m_s2 } => Vec3::new(0.0, 0.0, -k.mass_kg * gravity_m_s2),
            Self::InverseSquareGravity {
                surface_gravity_m_s2,
                radius_m,
            } => {
                let ratio = radius_m / (radius_m + k.position_m.z);
                Vec3::new(0.0, 0.0, -k.mass_kg * surface_gravity_m_s2 * ratio * ratio)
            }
            Self::Drag {
                drag_coefficient,
                reference_area_m2,
                density,
                wind_m_s,
            } => {
                let air = k.velocity_m_s - wind_m_s;
                let rho = density.at_altitude(k.position_m.z);
                air * (-0.5 * rho * drag_coefficient * reference_area_m2 * air.norm())
            }
            Self::VariableDrag { .. }
            | Self::CentralGravity { .. }
            | Self::DragInWind { .. }
            | Self::SomiglianaGravity { .. } => self.force_out_of_line_n(k),
            Self::Constant(v) => *v,
            Self::Custom(f) => f(k),
        }
    }

    /// The forces of [`Force::force_n`] whose code is long (a drag
    /// coefficient that calls a function, gravity about a planet's centre
    /// with J2, a wind or gravity against height), kept out of line so that the short forces' common path
    /// does not pay for their registers and stack (measured: 10
    /// instructions more per call of a uniform gravity with them inline).
    #[inline(never)]
    fn force_out_of_line_n(&self, k: &Kinematics) -> Vec3 {
        match self {
            Self::VariableDrag {
                drag_coefficient,
                reference_area_m2,
                density,
                wind_m_s,
            } => {
                let air = k.velocity_m_s - wind_m_s;
                let rho = density.at_altitude(k.position_m.z);
                let cd = drag_coefficient(k);
                air * (-0.5 * rho * cd * reference_area_m2 * air.norm())
            }
            Self::CentralGravity {
                mu_m3_s2,
                radius_m,
                j2,
            } => central_gravity_m_s2(*mu_m3_s2, *radius_m, *j2, &k.position_m) * k.mass_kg,
            Self::DragInWind {
                drag_coefficient,
                reference_area_m2,
                density,
                wind,
            } => environment_forces::drag_in_wind_n(
                drag_coefficient,
                *reference_area_m2,
                density,
                wind,
                k,
            ),
            Self::SomiglianaGravity {
                gravity,
                elevation_m,
            } => environment_forces::somigliana_gravity_n(gravity, *elevation_m, k),
            _ => Vec3::zeros(),
        }
    }

    /// The default name of a force of this kind: `gravity`, `drag` or `force`.
    pub fn kind_name(&self) -> &'static str {
        match self {
            Self::UniformGravity { .. }
            | Self::InverseSquareGravity { .. }
            | Self::CentralGravity { .. }
            | Self::SomiglianaGravity { .. } => "gravity",
            Self::Drag { .. } | Self::VariableDrag { .. } | Self::DragInWind { .. } => "drag",
            _ => "force",
        }
    }

    /// The force, N, on a particle over the round `planet`, the position in
    /// its planet-centred inertial frame: a drag's density is taken at the
    /// altitude |r| − R (V.3) and its air turns with the planet,
    /// v_air = v − ω × r − wind; every other force is [`Force::force_n`]
    /// (a particle with a planet refuses the flat-Earth [`Force::DragInWind`]
    /// and [`Force::SomiglianaGravity`]).
    #[inline]
    pub fn force_about_planet_n(&self, k: &Kinematics, planet: &Planet) -> Vec3 {
        match self {
            Self::Drag {
                drag_coefficient,
                reference_area_m2,
                density,
                wind_m_s,
            } => {
                let air = k.velocity_m_s - planet.rotation_velocity_m_s(&k.position_m) - wind_m_s;
                let rho = density.at_altitude(planet.altitude_m(&k.position_m));
                air * (-0.5 * rho * drag_coefficient * reference_area_m2 * air.norm())
            }
            Self::VariableDrag {
                drag_coefficient,
                reference_area_m2,
                density,
                wind_m_s,
            } => {
                let air = k.velocity_m_s - planet.rotation_velocity_m_s(&k.position_m) - wind_m_s;
                let rho = density.at_altitude(planet.altitude_m(&k.position_m));
                let cd = drag_coefficient(k);
                air * (-0.5 * rho * cd * reference_area_m2 * air.norm())
            }
            _ => self.force_n(k),
        }
    }

    /// Potential energy of a conservative force, J (the flat-Earth forces'
    /// zero at z = 0, the central gravity's at infinity; Somigliana's
    /// (V.70)); `None` for forces without a potential (the drags).
    pub fn potential_energy_j(&self, k: &Kinematics) -> Option<f64> {
        match self {
            Self::UniformGravity { gravity_m_s2 } => {
                Some(k.mass_kg * gravity_m_s2 * k.position_m.z)
            }
            Self::InverseSquareGravity {
                surface_gravity_m_s2,
                radius_m,
            } => {
                // U = −m g0 R² / (R + z) + m g0 R, zero at the ground.
                let r = radius_m + k.position_m.z;
                Some(k.mass_kg * surface_gravity_m_s2 * radius_m * (1.0 - radius_m / r))
            }
            Self::CentralGravity {
                mu_m3_s2,
                radius_m,
                j2,
            } => Some(k.mass_kg * central_potential_j_kg(*mu_m3_s2, *radius_m, *j2, &k.position_m)),
            Self::SomiglianaGravity {
                gravity,
                elevation_m,
            } => Some(environment_forces::somigliana_potential_j(
                gravity,
                *elevation_m,
                k,
            )),
            Self::Constant(v) => Some(-v.dot(&k.position_m)),
            _ => None,
        }
    }
}

/// Labels for a list of forces (or couples, loads): the name given for
/// each, else its kind's, numbered from the second of a name on
/// (`drag`, `drag_2`).
pub(crate) fn unique_labels<'a>(
    given: &[String],
    kinds: impl Iterator<Item = &'a str>,
) -> Vec<String> {
    let mut labels: Vec<String> = Vec::new();
    for (i, kind) in kinds.enumerate() {
        let base = match given.get(i).filter(|n| !n.is_empty()) {
            Some(name) => name.clone(),
            None => kind.to_string(),
        };
        let mut label = base.clone();
        let mut k = 2;
        while labels.contains(&label) {
            label = format!("{base}_{k}");
            k += 1;
        }
        labels.push(label);
    }
    labels
}
