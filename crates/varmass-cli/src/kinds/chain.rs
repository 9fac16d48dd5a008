//! The `chain` kind: Example 8.2, a body thrown up pulling a chain off a
//! heap (theory §6.2), the library's [`ChainHeap`]: the body absorbs the
//! chain's links from rest at the rate lambda v, and the run stops at the
//! height of rest (the event `apogee`).
//!
//! ```toml
//! [chain]
//! body_mass = 1.0        # kg
//! launch_speed = 10.0    # m/s, upwards
//! chain_density = 0.5    # kg/m
//! gravity = 9.81         # m/s^2
//! variant = "exact"      # "exact": the lifted chain's weight too; "chapter": the body's only
//! chain_length = 5.0     # m, optional: the whole chain, heaped at the start (default: a heap that does not run out)
//! t_end = 5.0         # s, optional (default 2 launch_speed / gravity, after the rest)
//! ```
//!
//! The state is `x, v, m, transferred_chain` (the height, the upward
//! velocity, the moving mass m + lambda x, the chain lifted so far). The
//! library publishes the particle's quantities and the heap's, `tension`
//! (N, just above the heap) and `support_force` (N, the floor's reaction on
//! the heap, theory (V.27); without `chain_length`, beyond the heap's own
//! weight).

use varmass::model::{ChainHeap, ChainVariant};

use crate::kinds::laws;
use crate::kinds::particle::{ParticleSimulation, Places};
use crate::number::format_number;
use crate::scenario::reader::{Result, Table};
use crate::scenario::Context;
use crate::simulation::Simulation;

/// Keys of `[chain]`.
pub const KEYS: &[&str] = &[
    "body_mass",
    "launch_speed",
    "chain_density",
    "gravity",
    "variant",
    "chain_length",
    "t_end",
];

/// The variants, as written in the file.
pub const VARIANTS: &[&str] = &["exact", "chapter"];

/// Reads `[chain]`.
pub fn read(table: &Table<'_>, context: &Context<'_>) -> Result<Box<dyn Simulation>> {
    let mut places = Places::new(table, KEYS);
    let mut positive = |key: &str, example: &str, parameter: &str| -> Result<f64> {
        let node = table.required(key, example)?;
        places.add(parameter, &node);
        laws::positive_constant(&node, context)
    };
    let body_mass_kg = positive("body_mass", "1.0", "body_mass_kg")?;
    let launch_speed_m_s = positive("launch_speed", "10.0", "launch_speed_m_s")?;
    let chain_density_kg_m = positive("chain_density", "0.5", "chain_density_kg_m")?;
    let gravity_m_s2 = positive("gravity", "9.81", "gravity_m_s2")?;
    let variant = match table
        .required("variant", "\"exact\" or \"chapter\"")?
        .choice(VARIANTS)?
    {
        "chapter" => ChainVariant::Chapter,
        _ => ChainVariant::Exact,
    };
    // The climb stops before v0 / g: the momentum falls at least at m g.
    let end_time_s = match table.get("t_end") {
        Some(node) => {
            let end = laws::positive_constant(&node, context)?;
            if !end.is_finite() {
                return Err(node.error(format!("`t_end` is {}", format_number(end))));
            }
            end
        }
        None => {
            let end = 2.0 * launch_speed_m_s / gravity_m_s2;
            if !end.is_finite() {
                let at = table
                    .get("gravity")
                    .unwrap_or_else(|| unreachable!("required above"));
                return Err(at
                    .error(format!(
                        "the run's default end, 2 launch_speed / gravity = 2 × {} / {} s, is {} s",
                        format_number(launch_speed_m_s),
                        format_number(gravity_m_s2),
                        format_number(end)
                    ))
                    .expected(
                        "a gravity for which 2 launch_speed / gravity is finite, or `t_end = <s>`",
                    ));
            }
            end
        }
    };
    // The body absorbs its own mass of chain in tau = m / (lambda v0): a
    // transient that short beside the run is below the resolution of its
    // times (ε t_end), and the answer below any tolerance (the body stops
    // within tau, at x ~ sqrt(m v0² / (lambda g)), theory §6.2).
    let absorption_s = body_mass_kg / (chain_density_kg_m * launch_speed_m_s);
    if absorption_s.is_nan() || absorption_s < f64::EPSILON * end_time_s {
        let at = table
            .get("body_mass")
            .unwrap_or_else(|| unreachable!("required above"));
        return Err(at
            .error(format!(
                "the body absorbs its own mass of chain in body_mass / (chain_density × launch_speed) = {} s, below the resolution ε × t_end = {} s of the run's times",
                format_number(absorption_s),
                format_number(f64::EPSILON * end_time_s)
            ))
            .expected(format!(
                "a body_mass of at least {} kg (ε t_end chain_density launch_speed)",
                format_number(f64::EPSILON * end_time_s * chain_density_kg_m * launch_speed_m_s)
            )));
    }
    let chain_length_m = match table.get("chain_length") {
        Some(node) => {
            places.add("chain_length_m", &node);
            Some(laws::positive_constant(&node, context)?)
        }
        None => None,
    };
    let chain = ChainHeap {
        body_mass_kg,
        launch_speed_m_s,
        chain_density_kg_m,
        gravity_m_s2,
        variant,
        chain_length_m,
    };
    let system = chain
        .build()
        .map_err(|e| places.error(context.source, &e))?;
    Ok(Box::new(ParticleSimulation::new(
        "chain", system, end_time_s, table,
    )?))
}
