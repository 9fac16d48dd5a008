//! Readers shared by the model kinds (particle, rocket, chain, rigid body)
//! for the pieces of a body of variable mass: rate laws, stream velocities,
//! forces, air densities, tables and vectors. Every value is checked where
//! it is written, so a problem is reported at its line and column.
//!
//! A formula in a law is compiled against a namespace the kind chooses; the
//! particle's is [`kinematics_namespace`] (`t, x, v, m` in 1-D, `t, x, y, z,
//! vx, vy, vz, m` in 3-D, plus the parameters). The readers return *specs*
//! that keep formulas as [`Formula`]s, so that a kind whose closures take
//! another argument than [`Kinematics`] (the rigid body) can wrap them
//! itself; the `into_*` methods make the particle's library values.
//!
//! The readers live here and in `laws/rate.rs` and `laws/forces.rs`:
//! - [`kinematics_namespace`], [`fill_1d`], [`fill_3d`]: the names a
//!   particle's law formulas see, and the values laid out in that order.
//! - [`constant_vector`]: a vector of numbers (or formulas of parameters):
//!   a scalar along z in 1-D, `[x, y, z]` in 3-D.
//! - [`read_vector_spec`] -> [`VectorSpec`]: a vector that may be formulas.
//! - [`read_rate`] -> [`RateSpec`]: a stream's `rate` (a formula, or
//!   `{ law = "constant" | "exponential" | "rate_table" | "mass_table" |
//!   "thrust" | "proportional" | "formula", ... }`).
//! - [`read_velocity`] -> [`VelocitySpec`]: a stream's `velocity`
//!   (`{ relative = .. }`, `{ absolute = .. }` or `{ along_velocity = .. }`).
//! - [`read_forces`] / [`read_force`] -> [`ForceSpec`]: `[[<kind>.forces]]`
//!   with `type = "gravity" | "inverse_square_gravity" | "drag" |
//!   "constant" | "formula"`.
//! - [`read_density`]: a drag's `density` (a number, `{ law =
//!   "exponential", .. }`, `{ law = "table", .. }` or an atmosphere `{ model
//!   = "isa" | "us1976" | "profile", .. }`); `laws/weather.rs` reads the
//!   weather-profile CSV of `model = "profile"`.
//! - [`read_table`]: a piecewise-linear table from two arrays.
//! - [`exhaust_speed`]: `exhaust_speed` (m/s) or `isp` (s), exactly one.
//! - [`unit_vector`]: a direction, normalized.
//! - [`name_list_item`], [`name_list`]: names checked against choices.

pub mod forces;
mod rate;
pub mod weather;

pub use forces::{
    read_density, read_drag_wind, read_force, read_forces, DragWind, ForceSpec, DENSITY_LAWS,
    FORCE_TYPES, MAX_FORCES, WIND_KEYS,
};
pub use rate::{
    exhaust_speed, matching_exhaust_speed, read_rate, RateSpec, EXHAUST_KEYS, RATE_LAWS,
};

use std::ops::Range;

use varmass::math::Vec3;
use varmass::model::{Dimension, Kinematics, RateLaw, StreamVelocity, Table as ValueTable};

use crate::error::did_you_mean;
use crate::formula::{Formula, Namespace};
use crate::kinds::bridge;
use crate::number::{format_number, format_rounded};
use crate::scenario::reader::{quoted_list, Node, Result, Table};
use crate::scenario::{compile_formula, Context};

/// Names of a 1-D particle's kinematics, in namespace order after `t`.
pub const NAMES_1D: [&str; 3] = ["x", "v", "m"];
/// Names of a 3-D particle's kinematics, in namespace order after `t`.
pub const NAMES_3D: [&str; 7] = ["x", "y", "z", "vx", "vy", "vz", "m"];

/// The namespace of a particle's law formulas: `t`, then the kinematics
/// (1-D: `x` the height, `v` the upward velocity, `m`; 3-D: `x, y, z, vx,
/// vy, vz, m`, z up), then the parameters as constants. `span` is where
/// a clash with a parameter's name is reported.
pub fn kinematics_namespace(
    context: &Context<'_>,
    dimension: Dimension,
    span: Range<usize>,
) -> Result<Namespace> {
    let names: &[&str] = match dimension {
        Dimension::One => &NAMES_1D,
        Dimension::Three => &NAMES_3D,
    };
    let states: Vec<(&str, Range<usize>)> = names.iter().map(|n| (*n, span.clone())).collect();
    context.namespace(&states)
}

/// `[t, x, v, m]` of a 1-D particle (x the height z), for [`bridge`].
pub fn fill_1d(k: &Kinematics) -> [f64; 4] {
    [k.t_s, k.position_m.z, k.velocity_m_s.z, k.mass_kg]
}

/// `[t, x, y, z, vx, vy, vz, m]` of a 3-D particle, for [`bridge`].
pub fn fill_3d(k: &Kinematics) -> [f64; 8] {
    let (p, v) = (k.position_m, k.velocity_m_s);
    [k.t_s, p.x, p.y, p.z, v.x, v.y, v.z, k.mass_kg]
}

/// A scalar formula as a closure of the kinematics of a particle.
pub fn scalar_closure(
    formula: Formula,
    dimension: Dimension,
) -> std::sync::Arc<dyn Fn(&Kinematics) -> f64 + Send + Sync> {
    match dimension {
        Dimension::One => bridge::scalar(formula, fill_1d),
        Dimension::Three => bridge::scalar(formula, fill_3d),
    }
}

/// Three formulas as a vector closure of the kinematics of a particle.
pub fn vector_closure(
    formulas: [Formula; 3],
    dimension: Dimension,
) -> std::sync::Arc<dyn Fn(&Kinematics) -> Vec3 + Send + Sync> {
    match dimension {
        Dimension::One => bridge::vector(formulas, fill_1d),
        Dimension::Three => bridge::vector(formulas, fill_3d),
    }
}

/// A 1-D particle's vectors are numbers along the vertical: an array is
/// refused, with the way to a body in space.
fn refuse_array_in_one_dimension(node: &Node, unit: &str) -> Result<()> {
    if matches!(node.value, toml::de::DeValue::Array(_)) {
        return Err(node
            .error(format!(
                "`{}` is an array, but a 1-D particle's vectors are numbers along the vertical",
                node.path
            ))
            .expected(vector_shape(Dimension::One, unit))
            .help("for a body in space, set `dimension = 3`"));
    }
    Ok(())
}

/// What a vector is written as, for messages.
fn vector_shape(dimension: Dimension, unit: &str) -> String {
    match dimension {
        Dimension::One => format!("a number in {unit} (along the vertical, up positive)"),
        Dimension::Three => format!("[x, y, z] in {unit} (z up)"),
    }
}

/// The three component nodes of a 3-D vector written as an array.
fn three_components<'a>(node: &Node<'a>, unit: &str) -> Result<Vec<Node<'a>>> {
    let items = node
        .array()
        .map_err(|e| e.expected(vector_shape(Dimension::Three, unit)))?;
    if items.len() != 3 {
        return Err(node
            .error(format!(
                "`{}` has {} components; a vector has 3",
                node.path,
                items.len()
            ))
            .expected(vector_shape(Dimension::Three, unit)));
    }
    Ok(items)
}

/// A constant vector: in 1-D a number (or formula of parameters) along z,
/// in 3-D `[x, y, z]` of them. `unit` is for messages.
pub fn constant_vector(
    node: &Node<'_>,
    context: &Context<'_>,
    dimension: Dimension,
    unit: &str,
) -> Result<Vec3> {
    match dimension {
        Dimension::One => {
            refuse_array_in_one_dimension(node, unit)?;
            Ok(Vec3::new(0.0, 0.0, context.constant(node)?))
        }
        Dimension::Three => {
            let items = three_components(node, unit)?;
            let mut v = Vec3::zeros();
            for (i, item) in items.iter().enumerate() {
                v[i] = context.constant(item)?;
            }
            Ok(v)
        }
    }
}

/// A vector that is constant or given by formulas of the namespace.
#[derive(Debug, Clone)]
pub enum VectorSpec {
    /// Every component a number (or a formula of parameters only).
    Constant(Vec3),
    /// Formulas of the x, y and z components (in 1-D x and y are 0).
    Formulas(Box<[Formula; 3]>),
}

impl VectorSpec {
    /// The formulas of the components (constants as constant formulas).
    pub fn formulas(self) -> [Formula; 3] {
        match self {
            VectorSpec::Constant(v) => [
                Formula::constant(v.x),
                Formula::constant(v.y),
                Formula::constant(v.z),
            ],
            VectorSpec::Formulas(f) => *f,
        }
    }
}

/// A vector whose components may be formulas of `namespace`: in 1-D one
/// number or formula (the z component), in 3-D an array of three.
pub fn read_vector_spec(
    node: &Node<'_>,
    namespace: &Namespace,
    dimension: Dimension,
    unit: &str,
) -> Result<VectorSpec> {
    let formulas: [Formula; 3] = match dimension {
        Dimension::One => {
            refuse_array_in_one_dimension(node, unit)?;
            [
                Formula::constant(0.0),
                Formula::constant(0.0),
                compile_formula(node, namespace)?,
            ]
        }
        Dimension::Three => {
            let items = three_components(node, unit)?;
            [
                compile_formula(&items[0], namespace)?,
                compile_formula(&items[1], namespace)?,
                compile_formula(&items[2], namespace)?,
            ]
        }
    };
    if formulas.iter().all(Formula::is_constant) {
        let v = Vec3::new(
            formulas[0].eval(&[]),
            formulas[1].eval(&[]),
            formulas[2].eval(&[]),
        );
        if let Some(bad) = (0..3).find(|&i| !v[i].is_finite()) {
            return Err(node
                .error(format!(
                    "component {bad} of `{}` is {}",
                    node.path,
                    format_number(v[bad])
                ))
                .expected("finite values"));
        }
        return Ok(VectorSpec::Constant(v));
    }
    Ok(VectorSpec::Formulas(Box::new(formulas)))
}

/// Reads the tag `key` of a tagged table (`law = "..."`, `type = "..."`)
/// and re-opens the table with the keys of that choice.
pub(crate) fn tagged<'a>(
    node: &Node<'a>,
    key: &str,
    choices: &[(&'static str, &'static [&'static str])],
) -> Result<(&'static str, Table<'a>)> {
    let names: Vec<&str> = choices.iter().map(|(n, _)| *n).collect();
    let open = node.open_table()?;
    let tag_node = open.required(key, &quoted_list(&names))?;
    let tag = tag_node.choice(&names)?;
    let (name, keys) = choices
        .iter()
        .find(|(n, _)| *n == tag)
        .copied()
        .unwrap_or(choices[0]);
    let mut allowed: Vec<&str> = vec![key];
    allowed.extend_from_slice(keys);
    Ok((name, node.table(&allowed)?))
}

/// A number that must be >= 0 (or a formula of parameters).
pub fn non_negative_constant(node: &Node<'_>, context: &Context<'_>) -> Result<f64> {
    let v = context.constant(node)?;
    if v < 0.0 {
        return Err(node
            .error(format!(
                "`{}` must not be negative, got {}",
                node.path,
                format_number(v)
            ))
            .expected("a number >= 0"));
    }
    Ok(v)
}

/// A number that must be > 0 (or a formula of parameters).
pub fn positive_constant(node: &Node<'_>, context: &Context<'_>) -> Result<f64> {
    let v = context.constant(node)?;
    if v <= 0.0 {
        return Err(node
            .error(format!(
                "`{}` must be positive, got {}",
                node.path,
                format_number(v)
            ))
            .expected("a number > 0"));
    }
    Ok(v)
}

/// A piecewise-linear table from two arrays of `table`: `x_key` (strictly
/// increasing) and `y_key`, of the same length (at least 2), numbers or
/// formulas of parameters; with `non_negative`, every y must be >= 0.
pub fn read_table(
    table: &Table<'_>,
    context: &Context<'_>,
    (x_key, x_unit): (&str, &str),
    (y_key, y_unit): (&str, &str),
    non_negative: bool,
) -> Result<ValueTable> {
    let x_node = table.required(x_key, &format!("[0.0, 10.0] (in {x_unit})"))?;
    let y_node = table.required(y_key, &format!("[1.0, 2.0] (in {y_unit})"))?;
    let xs = x_node.array()?;
    let ys = y_node.array()?;
    if xs.len() < 2 {
        return Err(x_node
            .error(format!("`{}` has {} entries", x_node.path, xs.len()))
            .expected("at least 2 points"));
    }
    if xs.len() != ys.len() {
        return Err(y_node
            .error(format!(
                "`{}` has {} entries, but `{}` has {}",
                y_node.path,
                ys.len(),
                x_node.path,
                xs.len()
            ))
            .expected(format!("one `{y_key}` entry per `{x_key}` entry")));
    }
    let mut x_values = Vec::with_capacity(xs.len());
    for (i, item) in xs.iter().enumerate() {
        let x = context.constant(item)?;
        if i > 0 && x <= x_values[i - 1] {
            return Err(item
                .error(format!(
                    "`{}` = {} does not increase on the entry before it ({})",
                    item.path,
                    format_number(x),
                    format_number(x_values[i - 1])
                ))
                .expected(format!("strictly increasing `{x_key}`")));
        }
        x_values.push(x);
    }
    let mut y_values = Vec::with_capacity(ys.len());
    for item in &ys {
        y_values.push(if non_negative {
            non_negative_constant(item, context)?
        } else {
            context.constant(item)?
        });
    }
    ValueTable::new(x_values, y_values).ok_or_else(|| table.error("the table is not usable"))
}

/// A stream's velocity as read.
#[derive(Debug, Clone)]
pub enum VelocitySpec {
    /// The absolute velocity u, m/s.
    Absolute(VectorSpec),
    /// The velocity relative to the body, w = u - v, m/s.
    Relative(VectorSpec),
    /// Relative, along the body's velocity: w = speed v/|v| (negative:
    /// against it); along `fallback` at rest.
    AlongVelocity {
        /// Signed relative speed, m/s.
        speed_m_s: f64,
        /// Unit direction used at rest.
        fallback: Vec3,
    },
}

impl VelocitySpec {
    /// The particle's stream velocity (formulas become closures).
    pub fn into_stream_velocity(self, dimension: Dimension) -> StreamVelocity {
        match self {
            VelocitySpec::Absolute(VectorSpec::Constant(u)) => StreamVelocity::Absolute(u),
            VelocitySpec::Relative(VectorSpec::Constant(w)) => StreamVelocity::Relative(w),
            VelocitySpec::Absolute(VectorSpec::Formulas(f)) => {
                StreamVelocity::AbsoluteFunction(vector_closure(*f, dimension))
            }
            VelocitySpec::Relative(VectorSpec::Formulas(f)) => {
                StreamVelocity::RelativeFunction(vector_closure(*f, dimension))
            }
            VelocitySpec::AlongVelocity {
                speed_m_s,
                fallback,
            } => StreamVelocity::AlongVelocity {
                speed_m_s,
                fallback_direction: fallback,
            },
        }
    }
}

/// A `thrust` law's rate q = T / c makes the thrust T only when its mass
/// leaves at the speed c relative to the body; a stream whose `velocity`
/// says another speed would fly another thrust (q |w| = T |w| / c), so it
/// is refused at `node` (the `velocity`). A velocity that is not a constant
/// relative one (absolute, formulas) is refused too: its relative speed is
/// not c in general. Other laws pass.
pub fn check_thrust_velocity(
    law: &RateLaw,
    velocity: &VelocitySpec,
    node: &Node<'_>,
) -> Result<()> {
    let RateLaw::Thrust {
        exhaust_speed_m_s: c,
        ..
    } = law
    else {
        return Ok(());
    };
    let speed = match velocity {
        VelocitySpec::Relative(VectorSpec::Constant(w)) => Some(w.norm()),
        VelocitySpec::AlongVelocity { speed_m_s, .. } => Some(speed_m_s.abs()),
        _ => None,
    };
    let expected = format!(
        "a relative velocity of speed {} m/s (the `thrust` law's exhaust speed), such as `{{ relative = -{} }}` in 1-D",
        format_number(*c),
        format_number(*c)
    );
    match speed {
        Some(s) if (s - c).abs() <= 1e-9 * c => Ok(()),
        Some(s) => Err(node
            .error(format!(
                "the stream's mass leaves at {} m/s relative to the body, but its `thrust` law's exhaust speed is {} m/s: it would fly {} times the thrust curve",
                format_number(s),
                format_number(*c),
                format_rounded(s / c, 6)
            ))
            .expected(expected)
            .help("the `thrust` law's exhaust speed (or isp) sets both the rate and the thrust: give the velocity the same speed")),
        None => Err(node
            .error(
                "a stream with a `thrust` law needs a constant relative velocity: with another velocity its thrust is not the curve's",
            )
            .expected(expected)),
    }
}

/// Keys of a stream's `velocity` table.
pub const VELOCITY_KEYS: &[&str] = &["relative", "absolute", "along_velocity", "fallback"];

/// A stream's `velocity`: a table with one of
/// - `relative`: w = u - v relative to the body (a rocket's exhaust:
///   `relative = -2000` in 1-D);
/// - `absolute`: u in the inertial frame (links picked up at rest: 0);
/// - `along_velocity`: a signed speed along the body's velocity (negative:
///   backwards), with `fallback` the unit direction used at rest (default
///   up);
///
/// `relative` and `absolute` are vectors (a number along the vertical in
/// 1-D, `[x, y, z]` in 3-D) of numbers or formulas of `namespace`.
pub fn read_velocity(
    node: &Node<'_>,
    context: &Context<'_>,
    namespace: &Namespace,
    dimension: Dimension,
) -> Result<VelocitySpec> {
    let table = node.table(VELOCITY_KEYS).map_err(|e| {
        e.expected("`{ relative = ... }`, `{ absolute = ... }` or `{ along_velocity = <m/s> }`")
    })?;
    let given: Vec<(&str, Node<'_>)> = ["relative", "absolute", "along_velocity"]
        .iter()
        .filter_map(|k| table.get(k).map(|n| (*k, n)))
        .collect();
    if given.len() > 1 {
        return Err(given[1]
            .1
            .error("a stream's velocity is one of `relative`, `absolute` or `along_velocity`")
            .expected("exactly one of them"));
    }
    let Some((key, which)) = given.first() else {
        return Err(table
            .error("the stream's velocity says neither `relative`, `absolute` nor `along_velocity`")
            .expected(
                "`{ relative = ... }`, `{ absolute = ... }` or `{ along_velocity = <m/s> }`",
            ));
    };
    let fallback = table.get("fallback");
    if *key == "along_velocity" {
        let speed_m_s = context.constant(which)?;
        let fallback = match fallback {
            Some(f) => unit_vector(&f, context, dimension)?,
            None => Vec3::z(),
        };
        return Ok(VelocitySpec::AlongVelocity {
            speed_m_s,
            fallback,
        });
    }
    if let Some(f) = fallback {
        return Err(f.error("`fallback` applies only to `along_velocity`"));
    }
    let spec = read_vector_spec(which, namespace, dimension, "m/s")?;
    Ok(if *key == "absolute" {
        VelocitySpec::Absolute(spec)
    } else {
        VelocitySpec::Relative(spec)
    })
}

/// A direction: any non-zero constant vector, normalized (in 1-D `1` up or
/// `-1` down).
pub fn unit_vector(node: &Node<'_>, context: &Context<'_>, dimension: Dimension) -> Result<Vec3> {
    let v = constant_vector(node, context, dimension, "any unit (it is normalized)")?;
    let norm = v.norm();
    if !(norm > 0.0 && norm.is_finite()) {
        return Err(node
            .error(format!(
                "`{}` is not a direction: its length is {}",
                node.path,
                format_number(norm)
            ))
            .expected("a non-zero vector"));
    }
    Ok(v / norm)
}

/// The string at `node`, which must be one of `choices` (with a "did you
/// mean" otherwise); `what` names them in messages ("stream").
pub fn name_list_item<'a>(node: &Node<'a>, choices: &[&str], what: &str) -> Result<&'a str> {
    let name = node.string()?;
    if choices.contains(&name) {
        return Ok(name);
    }
    Err(node
        .error(format!(
            "`{}` names no {what}: \"{}\"",
            node.path,
            crate::error::shown(name)
        ))
        .expected(if choices.is_empty() {
            format!("no {what} exists here")
        } else {
            format!("one of {}", quoted_list(choices))
        })
        .maybe_help(did_you_mean(name, choices.iter().copied())))
}

/// An array of strings at `node`, each checked by [`name_list_item`].
pub fn name_list<'a>(node: &Node<'a>, choices: &[&str], what: &str) -> Result<Vec<&'a str>> {
    node.array()?
        .iter()
        .map(|item| name_list_item(item, choices, what))
        .collect()
}

/// The file named by the string `node`, relative to the scenario's folder;
/// a missing file is refused at the string, with the path it looked for.
pub fn file_path(node: &Node<'_>, what: &str, expected: &str) -> Result<std::path::PathBuf> {
    let name = node.string()?;
    let folder = node
        .source
        .path
        .parent()
        .unwrap_or(std::path::Path::new(""));
    let path = folder.join(name);
    if !path.is_file() {
        return Err(node
            .error(format!("cannot read the {what} `{}`", path.display()))
            .expected(format!(
                "{expected}, its path relative to the scenario's folder"
            )));
    }
    Ok(path)
}
