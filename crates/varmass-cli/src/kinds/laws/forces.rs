//! Forces and air densities of a body (see [`super`] for the list of
//! readers): `[[<kind>.forces]]` entries with their `type`, a drag's
//! `density` and its `wind` (a constant vector, or a wind against height:
//! a weather profile's winds or a table; the drag wind of theory (V.47)).

use std::sync::Arc;

use varmass::environment::{Atmosphere, SiteAtmosphere, SiteWind, Wind, WindNode, WindProfile};
use varmass::math::Vec3;
use varmass::model::{Density, Dimension, DragCoefficient, Force};

use super::{
    constant_vector, non_negative_constant, positive_constant, read_table, read_vector_spec,
    scalar_closure, tagged, vector_closure, VectorSpec,
};
use crate::formula::{Formula, Namespace};
use crate::scenario::reader::{Node, Result};
use crate::scenario::{compile_formula, Context};

/// A force as read.
#[derive(Debug, Clone)]
pub enum ForceSpec {
    /// A built-in force (never [`Force::Custom`]).
    Law(Force),
    /// Formulas of the components, N.
    Formula(Box<[Formula; 3]>),
    /// A drag whose coefficient is a formula of the namespace.
    VariableDrag {
        /// C_d, dimensionless.
        drag_coefficient: Box<Formula>,
        /// A, m².
        reference_area_m2: f64,
        /// Air density.
        density: Density,
        /// The wind.
        wind: DragWind,
    },
}

/// A drag's wind as read.
#[derive(Debug, Clone)]
pub enum DragWind {
    /// The same everywhere, m/s ([`Force::Drag`], [`Force::VariableDrag`]).
    Constant(Vec3),
    /// Against height over the launch site ([`Force::DragInWind`]).
    Site(SiteWind),
}

impl DragWind {
    /// The drag of a constant coefficient in this wind.
    fn drag(self, drag_coefficient: f64, reference_area_m2: f64, density: Density) -> Force {
        match self {
            DragWind::Constant(wind_m_s) => Force::Drag {
                drag_coefficient,
                reference_area_m2,
                density,
                wind_m_s,
            },
            DragWind::Site(wind) => {
                Force::drag_in_wind(drag_coefficient, reference_area_m2, density, wind)
            }
        }
    }
}

impl ForceSpec {
    /// The particle's force: formulas become [`Force::Custom`].
    pub fn into_force(self, dimension: Dimension) -> Force {
        match self {
            ForceSpec::Law(force) => force,
            ForceSpec::Formula(f) => Force::Custom(vector_closure(*f, dimension)),
            ForceSpec::VariableDrag {
                drag_coefficient,
                reference_area_m2,
                density,
                wind,
            } => {
                let drag_coefficient = scalar_closure(*drag_coefficient, dimension);
                match wind {
                    DragWind::Constant(wind_m_s) => Force::VariableDrag {
                        drag_coefficient,
                        reference_area_m2,
                        density,
                        wind_m_s,
                    },
                    DragWind::Site(wind) => Force::DragInWind {
                        drag_coefficient: DragCoefficient::Function(drag_coefficient),
                        reference_area_m2,
                        density,
                        wind,
                    },
                }
            }
        }
    }
}

/// The types of `[[<kind>.forces]]` and their keys.
pub const FORCE_TYPES: &[(&str, &[&str])] = &[
    ("gravity", &["g", "name", "enabled"]),
    ("somigliana", &["latitude", "elevation", "name", "enabled"]),
    (
        "inverse_square_gravity",
        &["g0", "radius", "name", "enabled"],
    ),
    (
        "drag",
        &[
            "drag_coefficient",
            "area",
            "density",
            "wind",
            "name",
            "enabled",
        ],
    ),
    ("constant", &["force", "name", "enabled"]),
    ("formula", &["force", "name", "enabled"]),
];

/// One force, `{ type = "...", ... }`:
/// - `gravity`: `g` (m/s^2): -m g along z, on the current mass;
/// - `somigliana`: `latitude` (degrees, -90 to 90), `elevation` (m above
///   sea level of the ground z = 0, default 0): WGS84 gravity
///   -m g(latitude, z + elevation) along z (theory (V.45), (V.46));
/// - `inverse_square_gravity`: `g0` (m/s^2 at z = 0), `radius` (m):
///   -m g0 (R / (R + z))^2 along z;
/// - `drag`: `drag_coefficient` (a number, or a formula of `namespace`:
///   Cd(v), Cd(Mach)), `area` (m^2), `density` (see [`read_density`]) and
///   `wind` (see [`read_drag_wind`], default 0): -1/2 rho Cd A |v - wind|
///   (v - wind);
/// - `constant`: `force` (N), a vector of numbers;
/// - `formula`: `force` (N), a vector of formulas of `namespace`.
pub fn read_force(
    node: &Node<'_>,
    context: &Context<'_>,
    namespace: &Namespace,
    dimension: Dimension,
) -> Result<ForceSpec> {
    let (kind, table) = tagged(node, "type", FORCE_TYPES)?;
    let force = match kind {
        "gravity" => Force::UniformGravity {
            gravity_m_s2: context.constant(&table.required("g", "9.81")?)?,
        },
        "somigliana" => {
            let latitude = table.required("latitude", "46.5")?;
            let latitude_deg = context.constant(&latitude)?;
            let elevation_m = match table.get("elevation") {
                Some(e) => context.constant(&e)?,
                None => 0.0,
            };
            Force::somigliana_gravity(latitude_deg, elevation_m).map_err(|_| {
                latitude
                    .error(format!(
                        "`{}` must be between -90 and 90 degrees, got {}",
                        latitude.path,
                        crate::number::format_number(latitude_deg)
                    ))
                    .expected("a geodetic latitude in degrees, -90 to 90")
            })?
        }
        "inverse_square_gravity" => Force::InverseSquareGravity {
            surface_gravity_m_s2: context.constant(&table.required("g0", "9.80665")?)?,
            radius_m: positive_constant(&table.required("radius", "6371000.0")?, context)?,
        },
        "drag" => {
            let cd_node = table.required("drag_coefficient", "0.3")?;
            let coefficient = compile_formula(&cd_node, namespace)?;
            let reference_area_m2 =
                non_negative_constant(&table.required("area", "1.0")?, context)?;
            let density = read_density(&table.required("density", "1.225")?, context)?;
            let wind = match table.get("wind") {
                Some(w) => read_drag_wind(&w, context, dimension, &density)?,
                None => DragWind::Constant(Vec3::zeros()),
            };
            if !coefficient.is_constant() {
                return Ok(ForceSpec::VariableDrag {
                    drag_coefficient: Box::new(coefficient),
                    reference_area_m2,
                    density,
                    wind,
                });
            }
            // A number or a formula of the parameters: the constant drag.
            let drag_coefficient = non_negative_constant(&cd_node, context)?;
            wind.drag(drag_coefficient, reference_area_m2, density)
        }
        "constant" => Force::Constant(constant_vector(
            &table.required("force", "<N>")?,
            context,
            dimension,
            "N",
        )?),
        _ => {
            let spec = read_vector_spec(
                &table.required("force", "\"<formula in N>\"")?,
                namespace,
                dimension,
                "N",
            )?;
            return Ok(match spec {
                VectorSpec::Constant(v) => ForceSpec::Law(Force::Constant(v)),
                VectorSpec::Formulas(f) => ForceSpec::Formula(f),
            });
        }
    };
    Ok(ForceSpec::Law(force))
}

/// Most forces one body may have.
pub const MAX_FORCES: usize = 64;

/// `[[<kind>.forces]]` (absent means none).
pub fn read_forces(
    node: Option<Node<'_>>,
    context: &Context<'_>,
    namespace: &Namespace,
    dimension: Dimension,
) -> Result<Vec<ForceSpec>> {
    let Some(node) = node else {
        return Ok(Vec::new());
    };
    let items = node.array().map_err(|e| {
        e.expected("an array of tables: `[[...forces]]` headers, each with a `type`")
    })?;
    if items.len() > MAX_FORCES {
        return Err(node.error(format!(
            "{} forces; at most {MAX_FORCES} are allowed",
            items.len()
        )));
    }
    items
        .iter()
        .map(|item| read_force(item, context, namespace, dimension))
        .collect()
}

/// The forces' `name`s and the names of those with `enabled = false` (a
/// parachute that an event's action turns on), from `[[<kind>.forces]]`.
/// A force without a name is named by its kind (`gravity`, `drag`,
/// `force`; `drag_2` for the second drag, and so on).
pub fn read_force_labels(node: Option<&Node<'_>>) -> Result<(Vec<String>, Vec<String>)> {
    read_labels(node, "force")
}

/// [`read_force_labels`] for any named list (`what`: "force", "moment").
pub fn read_labels(node: Option<&Node<'_>>, what: &str) -> Result<(Vec<String>, Vec<String>)> {
    let Some(node) = node else {
        return Ok((Vec::new(), Vec::new()));
    };
    let mut names = Vec::new();
    let mut off = Vec::new();
    for item in node.array()? {
        let table = item.open_table()?;
        let name = match table.get("name") {
            Some(n) => {
                let name = n.label()?.trim().to_string();
                if let Err(why) = crate::formula::check_name(&name) {
                    return Err(n.error(why));
                }
                if names.contains(&name) {
                    return Err(n.error(format!("two {what}s are called `{name}`")));
                }
                name
            }
            None => String::new(),
        };
        if let Some(enabled) = table.get("enabled") {
            if !enabled.boolean()? {
                if name.is_empty() {
                    return Err(enabled
                        .error(format!("a {what} that starts switched off needs a `name`"))
                        .expected("`name = \"chute\"`, for the action that turns it on"));
                }
                off.push(name.clone());
            }
        }
        names.push(name);
    }
    Ok((names, off))
}

/// The laws of a `density = { law = ... }` table and their keys.
pub const DENSITY_LAWS: &[(&str, &[&str])] = &[
    ("exponential", &["sea_level", "scale_height"]),
    ("table", &["altitudes", "densities"]),
];

/// The atmosphere models of a `density = { model = ... }` table and their keys.
pub const ATMOSPHERE_MODELS: &[(&str, &[&str])] = &[
    ("isa", &["elevation"]),
    ("us1976", &["elevation"]),
    ("profile", &["file", "elevation"]),
];

/// A drag's air `density`, kg/m^3: a number (the same everywhere),
/// `{ law = "exponential", sea_level = 1.225, scale_height = 8500 }`
/// (rho0 exp(-z / H)), `{ law = "table", altitudes = [...] (m),
/// densities = [...] (kg/m^3) }` (linear between, constant beyond), or an
/// atmosphere model (see [`read_atmosphere`]).
pub fn read_density(node: &Node<'_>, context: &Context<'_>) -> Result<Density> {
    if !matches!(node.value, toml::de::DeValue::Table(_)) {
        return Ok(Density::Constant {
            density_kg_m3: non_negative_constant(node, context)?,
        });
    }
    if node.open_table()?.get("model").is_some() {
        return Ok(Density::Atmosphere(read_atmosphere(node, context)?));
    }
    let (law, table) = tagged(node, "law", DENSITY_LAWS)?;
    Ok(match law {
        "exponential" => Density::Exponential {
            sea_level_kg_m3: non_negative_constant(
                &table.required("sea_level", "1.225")?,
                context,
            )?,
            scale_height_m: positive_constant(&table.required("scale_height", "8500.0")?, context)?,
        },
        _ => Density::Table(read_table(
            &table,
            context,
            ("altitudes", "m"),
            ("densities", "kg/m^3"),
            true,
        )?),
    })
}

/// An atmosphere over the launch site, `{ model = "isa" | "us1976" |
/// "profile", elevation = 407 }`: the ISA, the US Standard Atmosphere 1976
/// or a weather-profile CSV (`file`, relative to the scenario's folder; see
/// [`super::weather`]), seen at the height z above the ground plus the
/// ground's `elevation` (m above sea level, default 0).
pub fn read_atmosphere(node: &Node<'_>, context: &Context<'_>) -> Result<SiteAtmosphere> {
    let (model, table) = tagged(node, "model", ATMOSPHERE_MODELS)?;
    let elevation_m = match table.get("elevation") {
        Some(e) => context.constant(&e)?,
        None => 0.0,
    };
    let atmosphere = match model {
        "isa" => Atmosphere::Isa,
        "us1976" => Atmosphere::Us1976,
        _ => Atmosphere::Profile(Arc::new(super::weather::read_weather_file(
            &table.required("file", "\"weather.csv\"")?,
        )?)),
    };
    Ok(SiteAtmosphere {
        atmosphere,
        elevation_m,
    })
}

/// The keys of a drag's `wind = { ... }` table.
pub const WIND_KEYS: &[&str] = &["profile", "heights", "east", "north", "elevation"];

/// A drag's `wind`: a constant vector (m/s; a number along z in 1-D), or
/// a horizontal wind against height (3-D only, theory (V.47)): the winds of
/// a weather-profile CSV, `{ profile = "weather.csv" }` (its
/// `wind_u_east_mps` and `wind_v_north_mps` columns), or a table
/// `{ heights = [...] (m), east = [...], north = [...] (m/s) }`, linear
/// between the heights and constant beyond. x is east, y north. Both give
/// heights above sea level: the wind at a height z above the ground is
/// the one at z + `elevation` (m), which defaults to the density's
/// `elevation` when the density is an atmosphere model, else 0.
pub fn read_drag_wind(
    node: &Node<'_>,
    context: &Context<'_>,
    dimension: Dimension,
    density: &Density,
) -> Result<DragWind> {
    if !matches!(node.value, toml::de::DeValue::Table(_)) {
        return Ok(DragWind::Constant(constant_vector(
            node, context, dimension, "m/s",
        )?));
    }
    if dimension == Dimension::One {
        return Err(node
            .error("a wind against height is horizontal: a 1-D particle moves on the vertical line")
            .expected("a number (m/s along z), or a 3-D body"));
    }
    let table = node.table(WIND_KEYS)?;
    let elevation_m = match (table.get("elevation"), density) {
        (Some(e), _) => context.constant(&e)?,
        (None, Density::Atmosphere(site)) => site.elevation_m,
        (None, _) => 0.0,
    };
    let wind = match (table.get("profile"), table.get("heights")) {
        (Some(file), None) => {
            if let Some(extra) = table.get("east").or_else(|| table.get("north")) {
                return Err(extra
                    .error("a wind from a `profile` file takes no table")
                    .expected("either `profile = \"weather.csv\"` or `heights`, `east`, `north`"));
            }
            Wind::Atmosphere(Arc::new(super::weather::read_weather_file(&file)?))
        }
        (Some(_), Some(heights)) => {
            return Err(heights
                .error("a wind has both a `profile` file and a table of `heights`")
                .expected("either `profile = \"weather.csv\"` or `heights`, `east`, `north`"))
        }
        (None, _) => {
            let east = read_table(&table, context, ("heights", "m"), ("east", "m/s"), false)?;
            let north = read_table(&table, context, ("heights", "m"), ("north", "m/s"), false)?;
            let nodes = east
                .times_s()
                .iter()
                .zip(east.values().iter().zip(north.values()))
                .map(|(&height_m, (&east_m_s, &north_m_s))| WindNode {
                    height_m,
                    east_m_s,
                    north_m_s,
                })
                .collect();
            let profile =
                WindProfile::new(nodes).map_err(|e| node.error(format!("the wind table: {e}")))?;
            Wind::Profile(Arc::new(profile))
        }
    };
    Ok(DragWind::Site(SiteWind { wind, elevation_m }))
}
