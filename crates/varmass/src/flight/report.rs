//! What a flight publishes beyond the rigid body's own quantities
//! (theory §9.5, (V.71)–(V.74)): the height and speed of the centre of dry
//! mass, the air data at the centre of mass (Mach number, dynamic pressure,
//! angle of attack), the margins and the centre of pressure, the rocket's
//! aerodynamic load split into drag and normal force, and the attitude as
//! RocketPy reports it (attitude and path angles, 3-1-3 Euler angles).
//!
//! They are a [`BodyReport`] of the flight's rigid body, so they appear in
//! [`Model::quantities`](crate::model::Model::quantities) after the body's
//! own and are evaluated only when quantities are (samples, events,
//! formulas), never in the right-hand side.

use std::sync::Arc;

use super::air::RocketAir;
use crate::math::Vec3;
use crate::model::rigid::{BodyKinematics, BodyReport};
use crate::model::QuantitySpec;

/// The flight's own quantities, in order, with their units (module docs,
/// (V.71)–(V.74)).
pub const FLIGHT_QUANTITIES: &[(&str, &str)] = &[
    ("height", "m"),
    ("altitude", "m"),
    ("speed", "m/s"),
    ("vertical_speed", "m/s"),
    ("mach", ""),
    ("dynamic_pressure", "Pa"),
    ("angle_of_attack", "deg"),
    ("static_margin", "cal"),
    ("stability_margin", "cal"),
    ("centre_of_pressure", "m"),
    ("drag_force", "N"),
    ("normal_force", "N"),
    ("aerodynamic_moment", "N m"),
    ("attitude_angle", "deg"),
    ("path_angle", "deg"),
    ("precession", "deg"),
    ("nutation", "deg"),
    ("spin", "deg"),
];

/// The index of `name` in [`FLIGHT_QUANTITIES`].
pub(super) fn flight_quantity(name: &str) -> usize {
    FLIGHT_QUANTITIES
        .iter()
        .position(|(n, _)| *n == name)
        .expect("a flight quantity")
}

/// What the report needs of the flight.
pub(super) struct ReportInputs {
    /// The rocket's aerodynamics in its environment, as its load sees them.
    pub air: Arc<RocketAir>,
    /// The centre of dry mass, body axes, m.
    pub dry_centre_m: Vec3,
}

/// RocketPy's Euler angles (precession ψ, nutation θ, spin φ) of the
/// attitude quaternion (e0, e1, e2, e3), degrees (V.74):
/// ψ = atan2(e3, e0) + atan2(−e2, −e1), φ = atan2(e3, e0) − atan2(−e2, −e1)
/// and θ = 2 asin(−√(e1² + e2²)), as RocketPy's `tools.quaternions_to_*`
/// (which give θ ≤ 0).
pub fn euler_angles_deg(e: [f64; 4]) -> [f64; 3] {
    let [e0, e1, e2, e3] = e;
    let (a, b) = (e3.atan2(e0), (-e2).atan2(-e1));
    [
        (a + b).to_degrees(),
        (2.0 * (-(e1 * e1 + e2 * e2).sqrt()).clamp(-1.0, 1.0).asin()).to_degrees(),
        (a - b).to_degrees(),
    ]
}

/// The report (V.71)–(V.74), at the kinematics `k`:
/// - `height` and `altitude`: the centre of dry mass above the ground and
///   above sea level, m; `speed` and `vertical_speed`: its inertial
///   velocity's magnitude and vertical component, m/s (what RocketPy's
///   state reports);
/// - at the centre of mass c: the air velocity v_a = Rᵀ v_B + ω × c − Rᵀ w
///   (body axes, w the wind at c's height), `mach` |v_a|/a,
///   `dynamic_pressure` ½ ρ |v_a|², `angle_of_attack` the angle between
///   the body axis and v_a, acos(v_a,z/|v_a|) in degrees (0 below
///   1e-6 m/s, as RocketPy) (V.71);
/// - `static_margin` and `stability_margin` (at the current Mach number),
///   calibres, and `centre_of_pressure` (axis coordinate, m) of (V.58)
///   with c's axis coordinate (V.72);
/// - the rocket's aerodynamic load (V.64) — computed whether or not it is
///   switched on (under a parachute it is off and these are what it would
///   be): `drag_force` −F_z (positive towards the tail), `normal_force`
///   √(F_x² + F_y²), and `aerodynamic_moment` |M| about c (V.73);
/// - `attitude_angle` the body axis's elevation above the horizontal,
///   `path_angle` the velocity's, and RocketPy's Euler angles (V.74),
///   degrees.
pub(super) fn flight_report(inputs: ReportInputs) -> BodyReport {
    let specs = FLIGHT_QUANTITIES
        .iter()
        .map(|(name, unit)| QuantitySpec::new(*name, *unit))
        .collect();
    BodyReport {
        specs,
        function: Arc::new(
            move |k: &BodyKinematics<'_>, out: &mut [f64], flags: Option<&[bool]>| {
                write_report(&inputs, k, out, flags)
            },
        ),
    }
}

/// The report into `out`, each value only when `flags` (one per name of
/// [`FLIGHT_QUANTITIES`]; `None`: all) wants it, and what it needs only
/// then: the air at the centre of mass for the air data and the margins at
/// the current Mach number, the aerodynamic load for its split, the Euler
/// angles.
fn write_report(
    inputs: &ReportInputs,
    k: &BodyKinematics<'_>,
    out: &mut [f64],
    flags: Option<&[bool]>,
) {
    let len = out.len();
    let wants = |i: usize| i < len && flags.is_none_or(|f| f.get(i) != Some(&false));
    let any = |range: std::ops::Range<usize>| range.into_iter().any(wants);
    let mut values = [f64::NAN; FLIGHT_QUANTITIES.len()];
    let dry = inputs.dry_centre_m;
    let horizontal = |v: Vec3| (v.x * v.x + v.y * v.y).sqrt();
    if any(0..2) {
        let dry_position = k.position_m + k.rotation * dry;
        values[0] = dry_position.z;
        values[1] = dry_position.z + inputs.air.environment.elevation_m();
    }
    if any(2..4) || wants(14) {
        let dry_velocity = k.point_velocity_m_s(&dry);
        values[2] = dry_velocity.norm();
        values[3] = dry_velocity.z;
        values[14] = dry_velocity.z.atan2(horizontal(dry_velocity)).to_degrees();
    }
    let c = k.centre_of_mass_m;
    let aero = &inputs.air.aerodynamics;
    values[7] = aero.static_margin_calibers(c.z).unwrap_or(f64::NAN);
    if any(4..7) || any(8..13) {
        let (motion, air, propulsion) = inputs.air.at(k);
        let air_velocity = motion.air_velocity_m_s;
        let air_speed = air_velocity.norm();
        let mach = air_speed / air.speed_of_sound_m_s;
        values[4] = mach;
        values[5] = 0.5 * air.density_kg_m3 * air_speed * air_speed;
        values[6] = if air_speed > 1e-6 {
            (air_velocity.z / air_speed)
                .clamp(-1.0, 1.0)
                .acos()
                .to_degrees()
        } else {
            0.0
        };
        if wants(8) {
            values[8] = aero
                .stability_margin_calibers(c.z, mach)
                .unwrap_or(f64::NAN);
        }
        if wants(9) {
            values[9] = aero.center_of_pressure_m(mach).unwrap_or(f64::NAN);
        }
        if any(10..13) {
            let load = aero.load(&motion, &air, propulsion);
            values[10] = -load.force_n.z;
            values[11] = horizontal(load.force_n);
            values[12] = load.moment_n_m.norm();
        }
    }
    if wants(13) {
        let axis = k.rotation * Vec3::new(0.0, 0.0, 1.0);
        values[13] = axis.z.atan2(horizontal(axis)).to_degrees();
    }
    if any(15..18) {
        let q = k.attitude.quaternion();
        let euler = euler_angles_deg([q.w, q.i, q.j, q.k]);
        values[15..18].copy_from_slice(&euler);
    }
    for (i, value) in values.into_iter().enumerate() {
        if wants(i) {
            out[i] = value;
        }
    }
}
