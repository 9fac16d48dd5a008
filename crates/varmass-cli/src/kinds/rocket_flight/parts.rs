//! The parts of a `[rocket_flight]`: the motor (its thrust file cut to its
//! `burn_time`, grains, dry parts and nozzle, in its own `orientation`),
//! the aerodynamic surfaces (theory §9.3, (V.50)–(V.59)) and the drag
//! curves or constant drag coefficients. Axis coordinates are turned into
//! the library's `tail_to_nose` (and the motor's
//! `nozzle_to_combustion_chamber`) as they are read.

use varmass::aero::{
    Aerodynamics, AirfoilLift, AngleUnit, DragCurve, EllipticalFins, NoseCone, NoseShape, Sweep,
    Tail, TrapezoidalFins,
};
use varmass::model::Dimension;
use varmass::motor::{BatesGrains, DryParts, Nozzle, SolidMotor, ThrustCurve};

use super::site::{Orientation, MOTOR_ORIENTATIONS};
use crate::error::did_you_mean;
use crate::kinds::laws;
use crate::number::format_number;
use crate::scenario::reader::{Node, Result, Table};
use crate::scenario::Context;
use crate::source::{KeptParses, Source};

/// Keys of `motor = { ... }`.
pub const MOTOR_KEYS: &[&str] = &[
    "file",
    "burn_time",
    "orientation",
    "grains",
    "grains_position",
    "dry_mass",
    "dry_inertia",
    "dry_centre",
    "nozzle_position",
    "nozzle_radius",
    "throat_radius",
    "thrust_factor",
    "position",
];

/// Keys of `grains = { ... }`.
const GRAIN_KEYS: &[&str] = &[
    "count",
    "density",
    "outer_radius",
    "inner_radius",
    "height",
    "separation",
];

/// The surfaces and their keys.
const SURFACES: &[(&str, &[&str])] = &[
    ("nose", &["shape", "length", "base_radius", "position"]),
    (
        "fins",
        &[
            "count",
            "root_chord",
            "tip_chord",
            "span",
            "sweep_length",
            "sweep_angle",
            "cant_angle",
            "radius",
            "airfoil",
            "position",
        ],
    ),
    (
        "elliptical_fins",
        &[
            "count",
            "root_chord",
            "span",
            "cant_angle",
            "radius",
            "airfoil",
            "position",
        ],
    ),
    (
        "tail",
        &["top_radius", "bottom_radius", "length", "position"],
    ),
];

/// Nose shapes by their canonical spelling (what the docs and messages
/// show). Any spelling that reduces to the same letters is accepted, as
/// RocketPy accepts its `kind` whatever the case and spaces: see
/// [`nose_shape_key`].
const NOSE_SHAPES: &[(&str, NoseShape)] = &[
    ("conical", NoseShape::Conical),
    ("ogive", NoseShape::Ogive),
    ("tangent_ogive", NoseShape::TangentOgive),
    ("von_karman", NoseShape::VonKarman),
    ("lv_haack", NoseShape::LvHaack),
    ("elliptical", NoseShape::Elliptical),
    ("parabolic", NoseShape::Parabolic),
];

/// Other spellings (reduced by [`nose_shape_key`]): RocketPy's `"tangent"`
/// is its tangent ogive (the same branch as its `"ogive"`).
const NOSE_ALIASES: &[(&str, NoseShape)] = &[("tangent", NoseShape::TangentOgive)];

/// A nose shape's spelling reduced to its lower-case letters and digits:
/// `"von karman"`, `"vonKarman"`, `"Von-Karman"` and `"von_karman"` are all
/// `vonkarman`, `"lvhaack"` and `"LV Haack"` are `lvhaack` (RocketPy lowers
/// the case and drops spaces; varmass also drops `_` and `-`).
fn nose_shape_key(spelling: &str) -> String {
    spelling
        .chars()
        .filter(|c| c.is_ascii_alphanumeric())
        .map(|c| c.to_ascii_lowercase())
        .collect()
}

/// `shape` of a nose: one of [`NOSE_SHAPES`] or [`NOSE_ALIASES`] in any
/// spelling that reduces to it; anything else is refused at the value
/// with the canonical spellings and the nearest of them.
fn read_nose_shape(node: &Node<'_>) -> Result<NoseShape> {
    let given = node.string()?;
    let key = nose_shape_key(given);
    let found = NOSE_SHAPES
        .iter()
        .chain(NOSE_ALIASES)
        .find(|(name, _)| nose_shape_key(name) == key);
    if let Some((_, shape)) = found {
        return Ok(*shape);
    }
    let names: Vec<&str> = NOSE_SHAPES.iter().map(|(n, _)| *n).collect();
    let nearest = did_you_mean(
        &given.to_ascii_lowercase(),
        NOSE_SHAPES.iter().chain(NOSE_ALIASES).map(|(n, _)| *n),
    );
    Err(node
        .error(format!(
            "`{}` cannot be \"{}\": not a nose shape",
            node.path,
            crate::error::shown(given)
        ))
        .expected(format!(
            "one of {} (RocketPy's spellings such as \"tangent\", \"von karman\" or \"lvhaack\" too)",
            crate::scenario::reader::quoted_list(&names)
        ))
        .maybe_help(nearest))
}

fn positive(table: &Table<'_>, key: &str, example: &str, context: &Context<'_>) -> Result<f64> {
    laws::positive_constant(&table.required(key, example)?, context)
}

fn number(table: &Table<'_>, key: &str, example: &str, context: &Context<'_>) -> Result<f64> {
    context.constant(&table.required(key, example)?)
}

fn optional(table: &Table<'_>, key: &str, default: f64, context: &Context<'_>) -> Result<f64> {
    match table.get(key) {
        Some(node) => context.constant(&node),
        None => Ok(default),
    }
}

/// Three principal moments `[I11, I22, I33]`, kg m².
pub fn moments(node: &Node<'_>, context: &Context<'_>) -> Result<[f64; 3]> {
    let v = laws::constant_vector(node, context, Dimension::Three, "kg m^2")?;
    Ok([v.x, v.y, v.z])
}

/// `motor = { ... }`: a solid motor (RocketPy's `SolidMotor`), and its
/// position on the rocket's axis (RocketPy's `add_motor(position=)`), the
/// rocket's axis read in `axis`. The motor's own coordinates
/// (`grains_position`, `dry_centre`, `nozzle_position`) grow as its
/// `orientation` says; `burn_time` cuts the thrust curve as RocketPy's
/// does (V.30), before the exhaust speed c = I/m_p (V.32) is taken from it.
pub fn read_motor(
    node: &Node<'_>,
    context: &Context<'_>,
    axis: Orientation,
) -> Result<(SolidMotor, f64)> {
    let table = node.table(MOTOR_KEYS)?;
    let own = Orientation::read(&table, "orientation", MOTOR_ORIENTATIONS)?;
    let file = table.required("file", "\"../data/motors/Cesaroni_M1670.eng\"")?;
    let path = laws::file_path(&file, "motor file", "a .eng, .rse or .csv thrust file")?;
    let mut curve = crate::motor_files::read(&path)?.curve;
    if let Some(burn) = table.get("burn_time") {
        curve = read_burn_time(&burn, &curve, context)?;
    }
    if let Some(factor) = table.get("thrust_factor") {
        // The total impulse's dispersion at a fixed burn time (V.30).
        let f = laws::positive_constant(&factor, context)?;
        curve = curve
            .scaled(f)
            .map_err(|e| factor.error(format!("the thrust curve cannot be scaled: {e}")))?;
    }
    let grains_node = table.required(
        "grains",
        "{ count = 5, density = 1815, outer_radius = 0.033, inner_radius = 0.015, height = 0.12, separation = 0.005 }",
    )?;
    let g = grains_node.table(GRAIN_KEYS)?;
    let count = g.required("count", "5")?;
    let grains = BatesGrains {
        count: u32::try_from(count.count()?).map_err(|_| count.error("too many grains"))?,
        density_kg_m3: positive(&g, "density", "1815.0  # kg/m^3", context)?,
        outer_radius_m: positive(&g, "outer_radius", "0.033  # m", context)?,
        initial_inner_radius_m: positive(&g, "inner_radius", "0.015  # m", context)?,
        initial_height_m: positive(&g, "height", "0.12  # m", context)?,
        separation_m: laws::non_negative_constant(
            &g.required("separation", "0.005  # m")?,
            context,
        )?,
        position_m: own.axis_m(number(&table, "grains_position", "0.397  # m", context)?),
    };
    let dry = DryParts {
        mass_kg: positive(&table, "dry_mass", "1.815  # kg", context)?,
        inertia_kg_m2: moments(
            &table.required("dry_inertia", "[0.125, 0.125, 0.002]")?,
            context,
        )?,
        center_of_mass_m: own.axis_m(number(&table, "dry_centre", "0.317  # m", context)?),
    };
    let nozzle = Nozzle {
        position_m: own.axis_m(optional(&table, "nozzle_position", 0.0, context)?),
        exit_radius_m: positive(&table, "nozzle_radius", "0.033  # m", context)?,
        throat_radius_m: positive(&table, "throat_radius", "0.011  # m", context)?,
    };
    let position = axis.axis_m(number(&table, "position", "-1.255  # m", context)?);
    let motor = SolidMotor::new(curve, grains, dry, nozzle)
        .map_err(|e| node.error(format!("the motor cannot be built: {e}")))?;
    Ok((motor, position))
}

/// `burn_time`: the end of the burn, s (from 0), or `[start, end]`, within
/// the thrust file's times. The curve keeps its points strictly inside and
/// gains the ends at their interpolated thrusts, then drops to zero
/// (RocketPy's clipping, [`ThrustCurve::clipped`]).
fn read_burn_time(
    node: &Node<'_>,
    curve: &ThrustCurve,
    context: &Context<'_>,
) -> Result<ThrustCurve> {
    let (start, end, at) = match node.value {
        toml::de::DeValue::Array(_) => {
            let items = node.array()?;
            if items.len() != 2 {
                return Err(node
                    .error(format!("`{}` has {} items", node.path, items.len()))
                    .expected("`[start, end]` in s, or the end alone"));
            }
            let start = laws::non_negative_constant(&items[0], context)?;
            (start, context.constant(&items[1])?, items[1].clone())
        }
        _ => (0.0, laws::positive_constant(node, context)?, node.clone()),
    };
    let (first, last) = (curve.burn_start_s(), curve.burn_end_s());
    if start < first || start >= end {
        return Err(node
            .error(format!(
                "a burn from {} s to {} s",
                format_number(start),
                format_number(end)
            ))
            .expected(format!(
                "a start not before the thrust file's first time, {} s, and before the end",
                format_number(first)
            )));
    }
    if end > last {
        return Err(at
            .error(format!(
                "a burn to {} s, after the thrust file's last time, {} s",
                format_number(end),
                format_number(last)
            ))
            .expected(format!(
                "an end of the burn at most {} s",
                format_number(last)
            )));
    }
    curve
        .clipped(start, end)
        .map_err(|e| node.error(format!("the thrust curve cannot be cut there: {e}")))
}

/// A drag curve: a CSV of `mach, cd` lines (RocketPy's drag files), every
/// problem at its line and column of that file.
pub fn read_drag_curve(node: &Node<'_>) -> Result<DragCurve> {
    let (source, points) = read_pairs(
        node,
        "drag curve",
        "a CSV file of Mach number, drag coefficient",
        "mach, cd",
    )?;
    let end = source.text.len()..source.text.len();
    DragCurve::table(points).map_err(|e| source.error(end, format!("not a drag curve: {e}")))
}

/// A file of pairs as read: its source and its points.
type Pairs = (Source, Vec<(f64, f64)>);

thread_local! {
    /// The files of pairs read on this thread (at most 16) with their
    /// points, by path and text ([`KeptParses`]): every sample of a Monte
    /// Carlo reads the same drag curves, whose parse was about 0.5 M
    /// instructions of a Calisto sample's 19 M.
    static PAIRS: KeptParses<Vec<(f64, f64)>> = const { KeptParses::new(16) };
}

/// The (x, y) lines of the two-column CSV file named at `node` (a header
/// line first is skipped; `#` starts a comment line), with the file's
/// source for errors at a line of it.
fn read_pairs(node: &Node<'_>, what: &str, expected: &str, line_form: &str) -> Result<Pairs> {
    let path = laws::file_path(node, what, expected)?;
    let text = std::fs::read_to_string(&path)
        .map_err(|e| node.error(format!("cannot read the {what} `{}`: {e}", path.display())))?;
    let source = Source::new(&path, text);
    let points =
        PAIRS.with(|kept| kept.get_or_parse(&source, |source| parse_pairs(source, line_form)))?;
    Ok((source, points))
}

/// The (x, y) lines of `source` ([`read_pairs`]).
fn parse_pairs(source: &Source, line_form: &str) -> Result<Vec<(f64, f64)>> {
    let text = source.text.as_str();
    let mut points = Vec::new();
    let mut offset = 0;
    for raw in text.split_inclusive('\n') {
        let start = offset;
        offset += raw.len();
        let line = raw.trim_end_matches(['\n', '\r']);
        if line.trim().is_empty() || line.trim_start().starts_with('#') {
            continue;
        }
        let span = start..start + line.len();
        let parsed = line.split_once(',').and_then(|(mach, cd)| {
            Some((
                mach.trim().parse::<f64>().ok()?,
                cd.trim().parse::<f64>().ok()?,
            ))
        });
        match parsed {
            Some((mach, cd)) if mach.is_finite() && cd.is_finite() => points.push((mach, cd)),
            // A header line first is skipped.
            _ if points.is_empty() && !line.chars().any(|c| c.is_ascii_digit()) => {}
            _ => {
                return Err(source
                    .error(span, format!("not a line `{line_form}` of two numbers"))
                    .expected(format!("lines of {line_form}")))
            }
        }
    }
    Ok(points)
}

/// A fin set's `airfoil`: `{ file = "lift.csv", unit = "degrees" }`, a
/// CSV of angle of attack and section lift coefficient whose slope at 0
/// RocketPy takes (V.53), or `{ lift_slope = 6.0 }` per radian. Without
/// it the fins are flat plates (2π).
fn read_airfoil(s: &Table<'_>, context: &Context<'_>) -> Result<Option<AirfoilLift>> {
    let Some(node) = s.get("airfoil") else {
        return Ok(None);
    };
    let t = node.table(&["file", "unit", "lift_slope"])?;
    let lift = match (t.get("file"), t.get("lift_slope")) {
        (Some(file), None) => {
            let unit = match t.get("unit") {
                None => AngleUnit::Radians,
                Some(u) => match u.choice(&["radians", "degrees"])? {
                    "degrees" => AngleUnit::Degrees,
                    _ => AngleUnit::Radians,
                },
            };
            let (source, points) = read_pairs(
                &file,
                "airfoil lift table",
                "a CSV file of angle of attack, lift coefficient",
                "angle, cl",
            )?;
            let end = source.text.len()..source.text.len();
            AirfoilLift::from_table(&points, unit)
                .map_err(|e| source.error(end, format!("not an airfoil lift table: {e}")))?
        }
        (None, Some(slope)) => AirfoilLift::from_slope(laws::positive_constant(&slope, context)?)
            .map_err(|e| slope.error(format!("not a lift slope: {e}")))?,
        _ => {
            return Err(node
                .error("an airfoil needs one of `file` and `lift_slope`")
                .expected("{ file = \"lift.csv\", unit = \"degrees\" } or { lift_slope = 6.0 }"))
        }
    };
    Ok(Some(lift))
}

/// A fin set's `count` and the body radius at the fins (RocketPy's fin
/// `radius`, default the reference radius): their interference factor and
/// roll coefficients, (V.53)–(V.55).
fn fin_count_and_radius(s: &Table<'_>, context: &Context<'_>, radius_m: f64) -> Result<(u32, f64)> {
    let count = s.required("count", "4")?;
    let n = u32::try_from(count.count()?).map_err(|_| count.error("too many fins"))?;
    let radius = match s.get("radius") {
        Some(r) => laws::positive_constant(&r, context)?,
        None => radius_m,
    };
    Ok((n, radius))
}

/// `power_on_drag` or `power_off_drag`: a CSV file of `mach, cd` lines
/// (a string), or a drag coefficient >= 0 that does not depend on Mach
/// (a number, RocketPy's `power_off_drag = 0.44`), (V.59).
fn read_drag(node: &Node<'_>, context: &Context<'_>) -> Result<DragCurve> {
    match node.value {
        toml::de::DeValue::String(_) => read_drag_curve(node),
        _ => {
            let cd = laws::non_negative_constant(node, context)?;
            DragCurve::constant(cd).map_err(|e| node.error(format!("not a drag coefficient: {e}")))
        }
    }
}

/// `[[rocket_flight.surfaces]]` with the power-on and power-off drag
/// curves: the rocket's aerodynamics, of reference radius `radius_m`, the
/// surfaces' positions read in `axis`.
pub fn read_aerodynamics(
    table: &Table<'_>,
    context: &Context<'_>,
    radius_m: f64,
    axis: Orientation,
) -> Result<Aerodynamics> {
    let mut builder = Aerodynamics::builder(radius_m);
    let surfaces = table.required("surfaces", "[[rocket_flight.surfaces]] tables")?;
    for item in surfaces.array()? {
        let (kind, s) = laws::tagged(&item, "type", SURFACES)?;
        let position = axis.axis_m(number(
            &s,
            "position",
            "1.278  # m, on the rocket's axis",
            context,
        )?);
        builder = match kind {
            "nose" => {
                let shape = read_nose_shape(&s.required("shape", "\"von_karman\"")?)?;
                builder.surface(NoseCone {
                    shape,
                    length_m: positive(&s, "length", "0.55829  # m", context)?,
                    base_radius_m: optional(&s, "base_radius", radius_m, context)?,
                    position_m: position,
                })
            }
            "fins" => {
                let (count, body_radius_m) = fin_count_and_radius(&s, context, radius_m)?;
                let sweep = match (s.get("sweep_length"), s.get("sweep_angle")) {
                    (Some(l), None) => Sweep::Length(context.constant(&l)?),
                    (None, Some(a)) => Sweep::Angle(context.constant(&a)?.to_radians()),
                    (Some(_), Some(a)) => {
                        return Err(a
                            .error("a fin set has one sweep")
                            .expected("`sweep_length` (m) or `sweep_angle` (degrees), not both"))
                    }
                    (None, None) => Sweep::SquareTrailingEdge,
                };
                builder.surface(TrapezoidalFins {
                    count,
                    root_chord_m: positive(&s, "root_chord", "0.120  # m", context)?,
                    tip_chord_m: laws::non_negative_constant(
                        &s.required("tip_chord", "0.060  # m")?,
                        context,
                    )?,
                    span_m: positive(&s, "span", "0.110  # m", context)?,
                    sweep,
                    cant_angle_rad: optional(&s, "cant_angle", 0.0, context)?.to_radians(),
                    body_radius_m,
                    position_m: position,
                    airfoil: read_airfoil(&s, context)?,
                })
            }
            "elliptical_fins" => {
                let (count, body_radius_m) = fin_count_and_radius(&s, context, radius_m)?;
                builder.surface(EllipticalFins {
                    count,
                    root_chord_m: positive(&s, "root_chord", "0.120  # m", context)?,
                    span_m: positive(&s, "span", "0.110  # m", context)?,
                    cant_angle_rad: optional(&s, "cant_angle", 0.0, context)?.to_radians(),
                    body_radius_m,
                    position_m: position,
                    airfoil: read_airfoil(&s, context)?,
                })
            }
            _ => builder.surface(Tail {
                top_radius_m: positive(&s, "top_radius", "0.0635  # m", context)?,
                bottom_radius_m: positive(&s, "bottom_radius", "0.0435  # m", context)?,
                length_m: positive(&s, "length", "0.060  # m", context)?,
                position_m: position,
            }),
        };
    }
    let example = "\"powerOnDragCurve.csv\" or a constant such as 0.44";
    let scaled = |curve: DragCurve, key: &str| -> Result<DragCurve> {
        match table.get(key) {
            None => Ok(curve),
            Some(node) => {
                let f = laws::positive_constant(&node, context)?;
                curve
                    .scaled(f)
                    .map_err(|e| node.error(format!("the drag curve cannot be scaled: {e}")))
            }
        }
    };
    let on = scaled(
        read_drag(&table.required("power_on_drag", example)?, context)?,
        "power_on_drag_factor",
    )?;
    let off = scaled(
        read_drag(&table.required("power_off_drag", example)?, context)?,
        "power_off_drag_factor",
    )?;
    builder
        .drag(on, off)
        .build()
        .map_err(|e| surfaces.error(format!("the aerodynamics cannot be built: {e}")))
}
