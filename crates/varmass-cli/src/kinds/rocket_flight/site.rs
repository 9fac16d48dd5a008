//! The launch site of a `[rocket_flight]`: the atmosphere, gravity, wind,
//! elevation and latitude (theory §9.2, (V.40)–(V.49)), the launch rail
//! and its buttons ((V.65)), and the direction in which the scenario's
//! axis coordinates grow (RocketPy's `coordinate_system_orientation`),
//! which is turned into the library's `tail_to_nose` here, at read time.

use std::sync::Arc;

use varmass::environment::{
    Atmosphere, Environment, EnvironmentSpec, GravityModel, HorizontalWind, Wind,
};
use varmass::flight::LaunchRail;

use crate::kinds::laws;
use crate::number::format_number;
use crate::scenario::reader::{Node, Result, Table};
use crate::scenario::Context;

/// Keys of `rail = { ... }`.
pub const RAIL_KEYS: &[&str] = &[
    "length",
    "inclination",
    "heading",
    "upper_button",
    "lower_button",
    "button_angle",
];

/// The spelling of `wind` that takes the weather profile's own u, v columns.
pub const PROFILE_WIND: &str = "profile";

/// How a scenario's coordinates along an axis map to the library's: the
/// library's coordinate is `sign` times the scenario's. The rocket's axis
/// (`orientation`, RocketPy's `"tail_to_nose"` = +1 or `"nose_to_tail"` =
/// −1) and the motor's own (`motor.orientation`,
/// `"nozzle_to_combustion_chamber"` = +1 or `"combustion_chamber_to_nozzle"`
/// = −1) each have one. A point keeps its meaning (a nose's tip, a fin
/// root's leading edge, a tail's top): only the sign of its coordinate
/// changes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orientation {
    /// +1 when the scenario's coordinates already grow as the library's, −1
    /// when they grow the other way.
    pub sign: f64,
}

impl Orientation {
    /// Reads `key` of `table` among `(spelling, sign)` pairs, the first
    /// being the default when the key is absent.
    pub fn read(table: &Table<'_>, key: &str, spellings: &[(&str, f64)]) -> Result<Self> {
        let Some(node) = table.get(key) else {
            return Ok(Self {
                sign: spellings[0].1,
            });
        };
        let names: Vec<&str> = spellings.iter().map(|(n, _)| *n).collect();
        let chosen = node.choice(&names)?;
        Ok(Self {
            sign: spellings
                .iter()
                .find(|(n, _)| *n == chosen)
                .map_or(1.0, |(_, s)| *s),
        })
    }

    /// A scenario coordinate, m, as the library's (a zero as +0, so that
    /// both readings of a file give the very same numbers).
    pub fn axis_m(self, coordinate_m: f64) -> f64 {
        self.sign * coordinate_m + 0.0
    }
}

/// The rocket's orientations, as RocketPy spells them.
pub const ROCKET_ORIENTATIONS: &[(&str, f64)] = &[("tail_to_nose", 1.0), ("nose_to_tail", -1.0)];

/// The motor's orientations, as RocketPy spells them.
pub const MOTOR_ORIENTATIONS: &[(&str, f64)] = &[
    ("nozzle_to_combustion_chamber", 1.0),
    ("combustion_chamber_to_nozzle", -1.0),
];

/// `atmosphere`, `gravity`, `wind`, `elevation`, `latitude`.
pub fn read_environment(table: &Table<'_>, context: &Context<'_>) -> Result<Environment> {
    let atmosphere = match table.get("atmosphere") {
        None => Atmosphere::Isa,
        Some(node) if matches!(node.value, toml::de::DeValue::Table(_)) => {
            let t = node.table(&["profile"])?;
            let file = t.required("profile", "\"weather.csv\"")?;
            Atmosphere::Profile(Arc::new(crate::kinds::laws::weather::read_weather_file(
                &file,
            )?))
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
    let wind = match table.get("wind") {
        None => Wind::calm(),
        Some(node) => read_wind(&node, &atmosphere, context)?,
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
        wind,
        elevation_m: number("elevation")?,
        latitude_deg: number("latitude")?,
    })
    .map_err(|e| table.error(format!("the environment cannot be built: {e}")))
}

/// `wind`: `[east, north]` m/s, the same at every height, or `"profile"`,
/// the u (east) and v (north) columns of the weather profile of
/// `atmosphere = { profile = .. }`, linear in height and constant beyond
/// its ends (V.47), as RocketPy's `custom_atmosphere` and reanalysis winds.
fn read_wind(node: &Node<'_>, atmosphere: &Atmosphere, context: &Context<'_>) -> Result<Wind> {
    let expected = "`[east, north]` in m/s, or \"profile\" for the weather profile's u, v columns";
    match node.value {
        toml::de::DeValue::String(_) => {
            node.choice(&[PROFILE_WIND])?;
            match atmosphere {
                Atmosphere::Profile(profile) => Ok(Wind::Atmosphere(profile.clone())),
                _ => Err(node
                    .error("`wind = \"profile\"` takes the wind of a weather profile, and the atmosphere is not one")
                    .expected("`atmosphere = { profile = \"weather.csv\" }`, or a constant `wind = [east, north]`")),
            }
        }
        toml::de::DeValue::Array(_) => {
            let items = node.array()?;
            if items.len() != 2 {
                return Err(node
                    .error(format!(
                        "`{}` has {} components, a horizontal wind has 2",
                        node.path,
                        items.len()
                    ))
                    .expected(expected));
            }
            Ok(Wind::Constant(HorizontalWind {
                east_m_s: context.constant(&items[0])?,
                north_m_s: context.constant(&items[1])?,
            }))
        }
        _ => Err(node
            .error(format!(
                "wrong type for `{}`: found {}",
                node.path,
                crate::scenario::reader::type_name(node.value)
            ))
            .expected(expected)),
    }
}

/// `rail = { length, inclination, heading, upper_button, lower_button,
/// button_angle }`, the buttons' coordinates on the rocket's axis in the
/// scenario's `orientation`.
///
/// `lower_button` is read and checked (it needs an upper button and must
/// lie aft of it, nearer the nozzle) but changes nothing in the flight:
/// RocketPy uses it for the rail buttons' forces, which it computes after
/// the flight, and for the upper button's place, `lower + |upper − lower|`
/// towards the nose, which is the upper button itself whenever the lower
/// one lies aft of it — the case this check leaves.
pub fn read_rail(node: &Node<'_>, context: &Context<'_>, axis: Orientation) -> Result<LaunchRail> {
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
    let upper = match t.get("upper_button") {
        Some(n) => Some(axis.axis_m(context.constant(&n)?)),
        None => None,
    };
    if let Some(lower_node) = t.get("lower_button") {
        let lower = axis.axis_m(context.constant(&lower_node)?);
        match upper {
            None => {
                return Err(lower_node
                    .error("a lower rail button without an upper one")
                    .expected("`upper_button` too (the button furthest from the nozzle), m"))
            }
            Some(upper) if lower >= upper => {
                return Err(lower_node
                    .error("the lower rail button is not aft of the upper one")
                    .expected(
                        "a lower button nearer the nozzle than `upper_button` in the rocket's `orientation`",
                    ))
            }
            Some(_) => {}
        }
    }
    // RocketPy's initial roll for `nose_to_tail` is 2π − the buttons'
    // angle (its x axis turns over with the axis, (V.65)).
    let angle = optional("button_angle", 45.0)?;
    Ok(LaunchRail {
        length_m: laws::non_negative_constant(&t.required("length", "5.2  # m")?, context)?,
        inclination_deg: inclination,
        heading_deg: optional("heading", 0.0)?,
        upper_button_position_m: upper,
        button_angle_deg: if axis.sign < 0.0 {
            360.0 - angle
        } else {
            angle
        },
    })
}
