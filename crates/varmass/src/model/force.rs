//! External forces on a particle (the F of (8.15)-(8.18)), in the inertial
//! frame with z up, N.
//!
//! Gravity acts on the *current* mass m(t). Drag is the quadratic law
//! F = −½ ρ C_d A |v_air| v_air with v_air = v − wind, with a constant C_d
//! or one that depends on the state (C_d(|v|), C_d(Mach)).

use std::fmt;
use std::sync::Arc;

use super::error::{finite, non_negative, positive, ModelError};
use super::kinematics::Kinematics;
use super::stream::Table;
use crate::math::Vec3;

/// A force given as a closure of the body's kinematics; returns N.
pub type ForceFunction = Arc<dyn Fn(&Kinematics) -> Vec3 + Send + Sync>;
/// A drag coefficient given as a closure of the body's kinematics
/// (C_d(|v|), C_d(Mach)); dimensionless.
pub type DragCoefficientFunction = Arc<dyn Fn(&Kinematics) -> f64 + Send + Sync>;

/// Air density against altitude z (m), kg/m³.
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
        }
    }
}

/// One external force.
#[derive(Clone)]
#[non_exhaustive]
pub enum Force {
    /// Uniform gravity −m g ẑ on the current mass.
    UniformGravity {
        /// g, m/s².
        gravity_m_s2: f64,
    },
    /// Inverse-square gravity over a flat, non-rotating ground:
    /// −m g0 (R / (R + z))² ẑ.
    InverseSquareGravity {
        /// g0 at z = 0, m/s².
        surface_gravity_m_s2: f64,
        /// Planet radius R, m.
        radius_m: f64,
    },
    /// Quadratic drag −½ ρ(z) C_d A |v − wind| (v − wind).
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
            Self::Constant(v) => write!(f, "Constant({v:?})"),
            Self::Custom(_) => write!(f, "Custom(..)"),
        }
    }
}

impl Force {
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
            Self::Constant(v) => vector("force_n", v),
            Self::Custom(_) => Ok(()),
        }
    }

    /// The force, N.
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
            Self::Constant(v) => *v,
            Self::Custom(f) => f(k),
        }
    }

    /// The default name of a force of this kind: `gravity`, `drag` or `force`.
    pub fn kind_name(&self) -> &'static str {
        match self {
            Self::UniformGravity { .. } | Self::InverseSquareGravity { .. } => "gravity",
            Self::Drag { .. } | Self::VariableDrag { .. } => "drag",
            _ => "force",
        }
    }

    /// Potential energy of a conservative force, J (zero at z = 0); `None`
    /// for forces without a potential.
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
            Self::Constant(v) => Some(-v.dot(&k.position_m)),
            _ => None,
        }
    }
}
