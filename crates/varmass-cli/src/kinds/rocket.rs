//! The `rocket` kind: stages fired in order, each with its dry mass,
//! propellant, exhaust speed (or specific impulse) and burn law, a payload,
//! a thrust direction, forces and watches: the library's [`Rocket`], a
//! particle with one expelled stream per stage (theory §4).
//!
//! ```toml
//! [rocket]
//! dimension = 1                  # 1 (vertical line) or 3 (z up)
//! payload = 0.0                  # kg above the last stage
//! thrust_direction = 1.0         # 1-D: 1 up, -1 down; 3-D: [x, y, z] or "along_velocity"
//! t_end = 1000.0              # s
//! stop_on = ["apogee"]           # built-in events: burnout, staging, apogee, impact
//!
//! [[rocket.stages]]
//! dry_mass = 250.0               # kg, dropped at staging (the last stage's stays)
//! propellant = 750.0             # kg
//! exhaust_speed = 2000.0         # m/s (or isp = <s>, c = Isp g0)
//! burn = { law = "exponential", alpha = 0.05 }
//!
//! [[rocket.forces]]
//! type = "gravity"
//! g = 9.81
//! ```
//!
//! When a stage runs dry (event `staging`) its dry mass (and any propellant
//! its thrust curve left) is dropped with the rocket's velocity and the
//! next stage's engine starts; the last stage's emptying is `burnout`. The
//! state is that of the particle (`x, v, m` or `x, y, z, vx, vy, vz, m`),
//! then `transferred_<stage>` for each stage.

use varmass::math::Vec3;
use varmass::model::{Burn, Dimension, Exhaust, Rocket, Stage, ThrustDirection};

use crate::formula::check_name;
use crate::kinds::laws;
use crate::kinds::particle::{
    planet, read_motion, read_outcomes, read_time_limit, ParticleSimulation, Places,
};
use crate::number::format_number;
use crate::scenario::reader::{quoted_list, Node, Result, Table};
use crate::scenario::Context;
use crate::simulation::Simulation;

/// Keys of `[rocket]`.
pub const KEYS: &[&str] = &[
    "dimension",
    "position",
    "velocity",
    "start_time",
    "t_end",
    "payload",
    "thrust_direction",
    "fallback",
    "stages",
    "forces",
    "watch",
    "stop_on",
    "ground",
    "impulse",
    "planet",
    "launch_site",
];

/// Keys of one `[[rocket.stages]]` entry.
pub const STAGE_KEYS: &[&str] = &[
    "name",
    "dry_mass",
    "propellant",
    "exhaust_speed",
    "isp",
    "burn",
];

/// The laws of a stage's `burn = { law = ... }` and their keys.
pub const BURN_LAWS: &[(&str, &[&str])] = &[
    ("constant", &["duration"]),
    ("exponential", &["alpha"]),
    ("thrust", &["times", "thrust"]),
];

/// Most stages (each adds a state component).
pub const MAX_STAGES: usize = 16;

/// Reads `[rocket]`.
pub fn read(table: &Table<'_>, context: &Context<'_>) -> Result<Box<dyn Simulation>> {
    let motion = read_motion(table, context)?;
    let dimension = motion.dimension;
    let namespace = laws::kinematics_namespace(context, dimension, table.span.clone())?;
    let mut places = Places::new(table, KEYS);
    let payload_mass_kg = match table.get("payload") {
        Some(node) => {
            places.add("payload_mass_kg", &node);
            laws::non_negative_constant(&node, context)?
        }
        None => 0.0,
    };
    let thrust_direction = read_direction(table, context, dimension, &mut places)?;
    let stages_node = table.required("stages", "[[rocket.stages]] tables")?;
    let stages = read_stages(&stages_node, context, payload_mass_kg, &mut places)?;
    let mut body = motion.particle(1.0);
    let forces_node = table.get("forces");
    let specs = laws::read_forces(forces_node.clone(), context, &namespace, dimension)?;
    if motion.planet.is_some() {
        planet::refuse_flat_gravity(forces_node.as_ref(), &specs)?;
    }
    body.forces = specs.into_iter().map(|f| f.into_force(dimension)).collect();
    planet::add_gravity(&mut body.forces, motion.planet.as_ref());
    places.add_items("forces", forces_node.as_ref());
    let (force_names, forces_off) = laws::forces::read_force_labels(forces_node.as_ref())?;
    body.force_names = force_names;
    body.forces_off = forces_off;
    planet::add_places(table, &mut places);
    body.track_impulse = match table.get("impulse") {
        Some(node) => node.boolean()?,
        None => false,
    };
    let rocket = Rocket {
        stages,
        payload_mass_kg,
        thrust_direction,
        body,
    };
    let outcomes = read_outcomes(table, context)?;
    let end_time_s = read_time_limit(table, context, motion.start_time_s)?;
    let system = outcomes.build(context, &places, |stop_on| {
        let mut r = rocket.clone();
        outcomes.add_watches(&mut r.body, stop_on);
        r.build()
    })?;
    Ok(Box::new(ParticleSimulation::new(
        "rocket", system, end_time_s, table,
    )?))
}

/// `thrust_direction` (default up) and `fallback` (with `"along_velocity"`,
/// the direction at rest; default up). Any non-zero vector; normalized.
fn read_direction(
    table: &Table<'_>,
    context: &Context<'_>,
    dimension: Dimension,
    places: &mut Places,
) -> Result<ThrustDirection> {
    let fallback = table.get("fallback");
    let node = match table.get("thrust_direction") {
        None => {
            if let Some(f) = fallback {
                return Err(
                    f.error("`fallback` applies only to `thrust_direction = \"along_velocity\"`")
                );
            }
            return Ok(ThrustDirection::Fixed(Vec3::z()));
        }
        Some(node) => node,
    };
    places.add("thrust_direction", &node);
    if let toml::de::DeValue::String(text) = node.value {
        if text.as_ref() == "along_velocity" {
            let fallback = match fallback {
                Some(f) => {
                    places.add("thrust_direction", &f);
                    laws::unit_vector(&f, context, dimension)?
                }
                None => Vec3::z(),
            };
            return Ok(ThrustDirection::AlongVelocity { fallback });
        }
        if dimension == Dimension::Three {
            return Err(node
                .error(format!("`thrust_direction` cannot be \"{text}\""))
                .expected("[x, y, z] (any non-zero vector) or \"along_velocity\""));
        }
    }
    if let Some(f) = fallback {
        return Err(f.error("`fallback` applies only to `thrust_direction = \"along_velocity\"`"));
    }
    Ok(ThrustDirection::Fixed(laws::unit_vector(
        &node, context, dimension,
    )?))
}

/// `[[rocket.stages]]`, in firing order.
fn read_stages(
    node: &Node<'_>,
    context: &Context<'_>,
    payload_mass_kg: f64,
    places: &mut Places,
) -> Result<Vec<Stage>> {
    let items = node.array().map_err(|e| {
        e.expected("an array of tables: `[[rocket.stages]]` headers, each with `dry_mass`, `propellant`, `exhaust_speed` and `burn`")
    })?;
    if items.is_empty() || items.len() > MAX_STAGES {
        return Err(node
            .error(format!("{} stages", items.len()))
            .expected(format!("1 to {MAX_STAGES} `[[rocket.stages]]`")));
    }
    // The library's total and dry masses are sums of the stages' masses.
    places.add("mass_kg", node);
    places.add("dry_mass_kg", node);
    let mut total_kg = payload_mass_kg;
    let mut stages: Vec<Stage> = Vec::new();
    for (k, item) in items.iter().enumerate() {
        let table = item.table(STAGE_KEYS)?;
        places.add(&format!("stages[{k}]"), item);
        let name = match table.get("name") {
            Some(n) => {
                let name = n.string()?;
                if let Err(why) = check_name(name) {
                    return Err(n.error(why).expected(
                        "a stage name of letters, digits and `_` (it names the state `transferred_<name>`)",
                    ));
                }
                if stages.iter().any(|s| s.name == name) {
                    return Err(n
                        .error(format!("there is already a stage named \"{name}\""))
                        .expected("a name of its own for each stage"));
                }
                name.to_string()
            }
            None => format!("stage{}", k + 1),
        };
        let dry_node = table.required("dry_mass", "1000.0")?;
        places.add(&format!("stages[{k}].dry_mass_kg"), &dry_node);
        let dry_mass_kg = laws::non_negative_constant(&dry_node, context)?;
        if k + 1 == items.len() && dry_mass_kg + payload_mass_kg <= 0.0 {
            return Err(dry_node
                .error("the last stage's dry mass plus the payload is 0: nothing would be left at burnout")
                .expected("a positive dry mass for the last stage, or a payload"));
        }
        let propellant_node = table.required("propellant", "9000.0")?;
        places.add(&format!("stages[{k}].propellant_mass_kg"), &propellant_node);
        let propellant_mass_kg = laws::positive_constant(&propellant_node, context)?;
        for (mass_kg, at) in [
            (dry_mass_kg, &dry_node),
            (propellant_mass_kg, &propellant_node),
        ] {
            total_kg += mass_kg;
            if !total_kg.is_finite() {
                return Err(at
                    .error(format!(
                        "the rocket's mass, the payload and the stages' masses up to `{}` = {} kg, adds up to more than the largest number ({:e})",
                        at.path,
                        format_number(mass_kg),
                        f64::MAX
                    ))
                    .expected("masses in kg whose sum is finite"));
            }
        }
        // The library makes stage k's stream `streams[k]`: its reservoir
        // is the propellant, its velocity the exhaust, its rate law the burn.
        places.add_source(&format!("streams[{k}]"), item);
        places.add_source(&format!("streams[{k}].reservoir_kg"), &propellant_node);
        if let Some(node) = table.get("name") {
            places.add_source(&format!("streams[{k}].name"), &node);
        }
        if let Some(node) = table.get("isp").or_else(|| table.get("exhaust_speed")) {
            places.add_source(&format!("streams[{k}].velocity"), &node);
        }
        let exhaust_speed_m_s = laws::exhaust_speed(&table, context)?;
        let exhaust = match table.get("isp") {
            Some(isp) => Exhaust::SpecificImpulse {
                specific_impulse_s: laws::positive_constant(&isp, context)?,
            },
            None => Exhaust::Speed { exhaust_speed_m_s },
        };
        let burn_node = table.required(
            "burn",
            &format!(
                "{{ law = ... }} with law one of {}",
                quoted_list(&BURN_LAWS.iter().map(|(n, _)| *n).collect::<Vec<_>>())
            ),
        )?;
        places.add(&format!("stages[{k}].duration_s"), &burn_node);
        places.add(&format!("stages[{k}].burn"), &burn_node);
        places.add_source(&format!("streams[{k}]"), &burn_node);
        if let Ok(burn_table) = burn_node.open_table() {
            // The rate law's parameter: the one key of each law that sets it.
            for key in ["duration", "alpha", "thrust"] {
                if let Some(node) = burn_table.get(key) {
                    places.add_source(&format!("streams[{k}]"), &node);
                    if key == "duration" {
                        places.add_source(&format!("stages[{k}].duration_s"), &node);
                    }
                }
            }
        }
        let burn = read_burn(&burn_node, context)?;
        if let Burn::Thrust(curve) = &burn {
            let burnt_kg = curve.integral() / exhaust.speed_m_s();
            if burnt_kg > propellant_mass_kg * (1.0 + 1e-12) {
                return Err(burn_node
                    .error(format!(
                        "the thrust curve burns {} kg (its impulse / exhaust speed), more than the stage's {} kg of propellant: the mass would end below the dry mass",
                        format_number(burnt_kg),
                        format_number(propellant_mass_kg)
                    ))
                    .expected("a thrust curve whose impulse is at most propellant × exhaust speed")
                    .help(laws::matching_exhaust_speed(curve.integral(), propellant_mass_kg)));
            }
        }
        stages.push(Stage {
            name,
            dry_mass_kg,
            propellant_mass_kg,
            exhaust,
            burn,
        });
    }
    Ok(stages)
}

/// A stage's `burn`: `{ law = "constant", duration = <s> }` (all the
/// propellant at one rate), `{ law = "exponential", alpha = <1/s> }`
/// (q = alpha m until it is gone) or `{ law = "thrust", times = [...] (s),
/// thrust = [...] (N) }` (q = T / c; zero after the last time).
fn read_burn(node: &Node<'_>, context: &Context<'_>) -> Result<Burn> {
    let (law, table) = laws::tagged(node, "law", BURN_LAWS)?;
    Ok(match law {
        "constant" => Burn::ConstantRate {
            duration_s: laws::positive_constant(&table.required("duration", "100.0")?, context)?,
        },
        "exponential" => Burn::Exponential {
            alpha_per_s: laws::positive_constant(&table.required("alpha", "0.05")?, context)?,
        },
        _ => Burn::Thrust(laws::read_table(
            &table,
            context,
            ("times", "s"),
            ("thrust", "N"),
            true,
        )?),
    })
}
