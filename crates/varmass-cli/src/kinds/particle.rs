//! The `particle` kind: a particle of variable mass in 1-D or 3-D, with
//! mass streams, forces, separations and built-in watches, integrated by
//! the library's generalized Meshcherskiy equation (8.16)/(8.18).
//!
//! ```toml
//! [particle]
//! dimension = 1               # 1 (on the vertical line, x the height) or 3 (z up)
//! position = 0.0              # m: a number in 1-D, [x, y, z] in 3-D (default 0)
//! velocity = 0.0              # m/s (default 0)
//! mass = 1000.0               # kg, initial
//! dry_mass = 250.0            # kg, below which expulsion may not go (default: mass)
//! t_end = 100.0            # s, the run's time limit
//! watch = ["apogee"]          # built-in events recorded: "apogee", "impact"
//! stop_on = ["burnout"]       # event names that end the run
//!
//! [[particle.streams]]
//! name = "engine"             # state `transferred_engine`; event `burnout` when it runs dry
//! kind = "expel"              # or "absorb"
//! rate = { law = "exponential", alpha = 0.05 }
//! velocity = { relative = -2000.0 }
//! reservoir = 750.0           # kg it can move
//!
//! [[particle.forces]]
//! type = "gravity"
//! g = 9.81
//! ```
//!
//! The state is `x, v, m` (1-D) or `x, y, z, vx, vy, vz, m` (3-D), then
//! `transferred_<stream>` for each stream (kg moved so far) and, with
//! `impulse = true`, `impulse` or `impulse_x, impulse_y, impulse_z` (N s).
//! Formulas of rate laws, stream velocities and forces see `t` and the
//! kinematics (see [`laws::kinematics_namespace`]). The pieces common to
//! the particle, the rocket and the chain (the simulation, the watches, the
//! diagnostics, the places of the library's errors) are in
//! `particle/common.rs`.

mod common;
pub mod planet;

pub use common::{
    read_motion, read_outcomes, read_time_limit, Motion, Outcomes, ParticleSimulation, Places,
    WATCHES,
};

use varmass::model::{
    mass_round_off_kg, Dimension, MassStream, Particle, RateLaw, Separation, StreamKind, Trigger,
};

use crate::formula::{check_name, Namespace};
use crate::kinds::laws::{self, RateSpec};
use crate::number::format_number;
use crate::scenario::reader::{Node, Result, Table};
use crate::scenario::Context;
use crate::simulation::Simulation;

/// Keys of `[particle]`.
pub const KEYS: &[&str] = &[
    "dimension",
    "position",
    "velocity",
    "mass",
    "dry_mass",
    "start_time",
    "t_end",
    "streams",
    "forces",
    "separations",
    "watch",
    "stop_on",
    "ground",
    "impulse",
    "planet",
    "launch_site",
];

/// Keys of one `[[particle.streams]]` entry.
pub const STREAM_KEYS: &[&str] = &[
    "name",
    "kind",
    "rate",
    "velocity",
    "reservoir",
    "starts_active",
    "empty_event",
];

/// Keys of one `[[particle.separations]]` entry.
pub const SEPARATION_KEYS: &[&str] = &["name", "when_empty", "at", "drop_mass", "start_streams"];

/// Most streams (each adds a state component; a state holds 32).
pub const MAX_STREAMS: usize = 24;

/// Reads `[particle]`.
pub fn read(table: &Table<'_>, context: &Context<'_>) -> Result<Box<dyn Simulation>> {
    let motion = read_motion(table, context)?;
    let dimension = motion.dimension;
    let namespace = laws::kinematics_namespace(context, dimension, table.span.clone())?;
    let mass_node = table.required("mass", "1000.0")?;
    let mass_kg = laws::positive_constant(&mass_node, context)?;
    let dry_node = table.get("dry_mass");
    let dry_mass_kg = match &dry_node {
        Some(node) => {
            let dry = laws::positive_constant(node, context)?;
            if dry > mass_kg {
                return Err(node
                    .error(format!(
                        "the dry mass {} kg is above the total mass {} kg",
                        format_number(dry),
                        format_number(mass_kg)
                    ))
                    .expected(format!(
                        "a dry mass of at most `mass` = {} kg",
                        format_number(mass_kg)
                    )));
            }
            dry
        }
        None => mass_kg,
    };
    let mut places = Places::new(table, KEYS);
    places.add("mass_kg", &mass_node);
    if let Some(node) = &dry_node {
        places.add("dry_mass_kg", node);
    }
    let separation_nodes = match table.get("separations") {
        Some(node) => node
            .array()
            .map_err(|e| e.expected("an array of tables: `[[particle.separations]]` headers"))?,
        None => Vec::new(),
    };
    let started = started_streams(&separation_nodes)?;
    let streams = read_streams(
        table.get("streams"),
        context,
        &namespace,
        dimension,
        &started,
        (mass_kg, dry_mass_kg),
        &mut places,
    )?;
    let mut particle = motion.particle(mass_kg).dry_mass(dry_mass_kg);
    particle.streams = streams;
    let forces_node = table.get("forces");
    let specs = laws::read_forces(forces_node.clone(), context, &namespace, dimension)?;
    if motion.planet.is_some() {
        planet::refuse_flat_gravity(forces_node.as_ref(), &specs)?;
    }
    particle.forces = specs.into_iter().map(|f| f.into_force(dimension)).collect();
    planet::add_gravity(&mut particle.forces, motion.planet.as_ref());
    places.add_items("forces", forces_node.as_ref());
    let (force_names, forces_off) = laws::forces::read_force_labels(forces_node.as_ref())?;
    particle.force_names = force_names;
    particle.forces_off = forces_off;
    planet::add_places(table, &mut places);
    particle.separations = read_separations(&separation_nodes, context, &particle, &mut places)?;
    particle.track_impulse = match table.get("impulse") {
        Some(node) => node.boolean()?,
        None => false,
    };
    let outcomes = read_outcomes(table, context)?;
    let end_time_s = read_time_limit(table, context, particle.start_time_s)?;
    let system = outcomes.build(context, &places, |stop_on| {
        let mut p = particle.clone();
        outcomes.add_watches(&mut p, stop_on);
        p.build()
    })?;
    Ok(Box::new(ParticleSimulation::new(
        "particle", system, end_time_s, table,
    )?))
}

/// For each stream name listed in some separation's `start_streams`, the
/// node where it is listed.
fn started_streams<'a>(separations: &[Node<'a>]) -> Result<Vec<(String, Node<'a>)>> {
    let mut started = Vec::new();
    for node in separations {
        let table = node.table(SEPARATION_KEYS)?;
        if let Some(list) = table.get("start_streams") {
            for item in list.array()? {
                started.push((item.string()?.to_string(), item));
            }
        }
    }
    Ok(started)
}

/// `[[particle.streams]]`. `started` are the streams some separation
/// starts (they default to `starts_active = false`); expulsion may take
/// the mass down to the dry mass of `(mass_kg, dry_mass_kg)`.
fn read_streams(
    node: Option<Node<'_>>,
    context: &Context<'_>,
    namespace: &Namespace,
    dimension: Dimension,
    started: &[(String, Node<'_>)],
    (mass_kg, dry_mass_kg): (f64, f64),
    places: &mut Places,
) -> Result<Vec<MassStream>> {
    let Some(node) = node else {
        return Ok(Vec::new());
    };
    let items = node.array().map_err(|e| {
        e.expected("an array of tables: `[[particle.streams]]` headers, each with `name`, `kind`, `rate` and `velocity`")
    })?;
    if items.len() > MAX_STREAMS {
        return Err(node.error(format!(
            "{} streams; at most {MAX_STREAMS} are allowed",
            items.len()
        )));
    }
    let above_dry_kg = mass_kg - dry_mass_kg;
    let mut streams: Vec<MassStream> = Vec::new();
    let mut expelled_kg = 0.0;
    for (k, item) in items.iter().enumerate() {
        let table = item.table(STREAM_KEYS)?;
        places.add(&format!("streams[{k}]"), item);
        let name_node = table.required("name", "\"engine\"")?;
        let name = name_node.string()?;
        if let Err(why) = check_name(name) {
            return Err(name_node
                .error(why)
                .expected("a stream name of letters, digits and `_` (it names the state `transferred_<name>`)"));
        }
        if streams.iter().any(|s| s.name == name) {
            return Err(name_node
                .error(format!("there is already a stream named \"{name}\""))
                .expected("a name of its own for each stream"));
        }
        let kind = match table
            .required("kind", "\"expel\" or \"absorb\"")?
            .choice(&["expel", "absorb"])?
        {
            "expel" => StreamKind::Expel,
            _ => StreamKind::Absorb,
        };
        let reservoir_node = table.get("reservoir");
        let reservoir_kg = match &reservoir_node {
            Some(n) => {
                let r = context.constant(n)?;
                if r < 0.0 {
                    return Err(n
                        .error(format!(
                            "`{}` must not be negative, got {}",
                            n.path,
                            format_number(r)
                        ))
                        .expected("a mass in kg >= 0"));
                }
                Some(r)
            }
            None => None,
        };
        let rate_node = table.required(
            "rate",
            "{ law = \"constant\", rate = 1.0, duration = 10.0 }",
        )?;
        let spec = laws::read_rate(&rate_node, context, namespace, reservoir_kg)?;
        let law_total = match &spec {
            RateSpec::Law(law) => law.total_mass_kg(),
            RateSpec::Formula(_) => None,
        };
        if let (Some(total), Some(r)) = (law_total, reservoir_kg) {
            if total > r * (1.0 + 1e-12) {
                let moved = if total.is_finite() {
                    format!("{} kg", format_number(total))
                } else {
                    "an amount too large to represent (its rate times its duration overflows)"
                        .to_string()
                };
                let error = rate_node
                    .error(format!(
                        "the rate law moves {moved}, more than the stream's reservoir of {} kg",
                        format_number(r)
                    ))
                    .expected("a law that moves at most `reservoir` kg (or a larger reservoir)");
                return Err(match &spec {
                    RateSpec::Law(RateLaw::Thrust { thrust_n, .. }) if r > 0.0 => {
                        error.help(laws::matching_exhaust_speed(thrust_n.integral(), r))
                    }
                    _ => error,
                });
            }
        }
        if kind == StreamKind::Expel {
            let moved = match (reservoir_kg, law_total) {
                (Some(r), Some(total)) => r.min(total),
                (Some(r), None) => r,
                (None, Some(total)) => total,
                (None, None) => {
                    return Err(table
                        .error(format!(
                            "the expelled stream \"{name}\" has no `reservoir`, and its law does not end by itself"
                        ))
                        .expected("`reservoir = <kg>` (the mass it can expel)"));
                }
            };
            expelled_kg += moved;
            if expelled_kg - above_dry_kg > mass_round_off_kg(mass_kg + expelled_kg) {
                let at = reservoir_node.as_ref().unwrap_or(&rate_node);
                return Err(at
                    .error(format!(
                        "the expelled streams take {} kg, but only {} kg lies above the dry mass: the mass would end {} kg below the dry mass",
                        format_number(expelled_kg),
                        format_number(above_dry_kg),
                        format_number(expelled_kg - above_dry_kg)
                    ))
                    .expected("expelled masses that add up to at most `mass - dry_mass`"));
            }
        }
        let velocity_node = table.required("velocity", "{ relative = -2000.0 }")?;
        let velocity = laws::read_velocity(&velocity_node, context, namespace, dimension)?;
        if let RateSpec::Law(law) = &spec {
            laws::check_thrust_velocity(law, &velocity, &velocity_node)?;
        }
        let velocity = velocity.into_stream_velocity(dimension);
        let is_started = started.iter().any(|(s, _)| s == name);
        let starts_active = match table.get("starts_active") {
            Some(n) => {
                let active = n.boolean()?;
                if active && is_started {
                    return Err(n
                        .error(format!(
                            "the stream \"{name}\" is started by a separation, so it cannot run from the start"
                        ))
                        .expected("`starts_active = false`, or leave it out"));
                }
                active
            }
            None => !is_started,
        };
        let empty_event_name = match table.get("empty_event") {
            Some(n) => Some(n.label()?.to_string()),
            None => None,
        };
        streams.push(MassStream {
            name: name.to_string(),
            kind,
            rate: spec.into_law(dimension),
            velocity,
            reservoir_kg,
            starts_active,
            empty_event_name,
        });
    }
    Ok(streams)
}

/// `[[particle.separations]]`: `name`, `when_empty` (a stream) or `at` (s),
/// `drop_mass` (kg), `start_streams`.
fn read_separations(
    items: &[Node<'_>],
    context: &Context<'_>,
    particle: &Particle,
    places: &mut Places,
) -> Result<Vec<Separation>> {
    let names: Vec<&str> = particle.streams.iter().map(|s| s.name.as_str()).collect();
    let mut separations = Vec::new();
    let mut left_kg = particle.mass_kg
        - particle
            .streams
            .iter()
            .filter(|s| s.kind == StreamKind::Expel)
            .map(|s| match (s.reservoir_kg, s.rate.total_mass_kg()) {
                (Some(r), Some(total)) => r.min(total),
                (Some(r), None) => r,
                (None, total) => total.unwrap_or(0.0),
            })
            .sum::<f64>();
    for (j, item) in items.iter().enumerate() {
        let table = item.table(SEPARATION_KEYS)?;
        places.add(&format!("separations[{j}]"), item);
        let name = table.required("name", "\"staging\"")?.label()?.to_string();
        let trigger =
            match (table.get("when_empty"), table.get("at")) {
                (Some(_), Some(at)) => return Err(at.error(
                    "a separation has either `when_empty` (a stream) or `at` (a time), not both",
                )),
                (None, None) => {
                    return Err(table
                        .error(format!(
                            "the separation \"{name}\" says neither `when_empty` nor `at`"
                        ))
                        .expected("`when_empty = \"<stream>\"` or `at = <time in s>`"))
                }
                (Some(stream), None) => {
                    let stream_name = laws::name_list_item(&stream, &names, "stream")?;
                    Trigger::StreamEmpty(stream_name.to_string())
                }
                (None, Some(at)) => Trigger::Time(context.constant(&at)?),
            };
        let drop_node = table.required("drop_mass", "100.0")?;
        let drop_mass_kg = context.constant(&drop_node)?;
        if drop_mass_kg < 0.0 {
            return Err(drop_node
                .error(format!(
                    "`{}` must not be negative, got {}",
                    drop_node.path,
                    format_number(drop_mass_kg)
                ))
                .expected("a mass in kg >= 0"));
        }
        left_kg -= drop_mass_kg;
        // The mass, plus what the streams and separations take from it.
        let budget_kg = particle.mass_kg + (particle.mass_kg - left_kg);
        if particle.dry_mass_kg - left_kg > mass_round_off_kg(budget_kg) {
            return Err(drop_node
                .error(format!(
                    "after the expelled streams and the separations up to this one, {} kg would be left, {} kg below the dry mass {} kg",
                    format_number(left_kg),
                    format_number(particle.dry_mass_kg - left_kg),
                    format_number(particle.dry_mass_kg)
                ))
                .expected("streams and separations that leave at least `dry_mass`"));
        }
        let start_streams = match table.get("start_streams") {
            Some(list) => laws::name_list(&list, &names, "stream")?
                .into_iter()
                .map(str::to_string)
                .collect(),
            None => Vec::new(),
        };
        separations.push(Separation {
            name,
            trigger,
            drop_mass_kg,
            start_streams,
        });
    }
    Ok(separations)
}
