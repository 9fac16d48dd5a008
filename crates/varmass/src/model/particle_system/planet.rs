//! A [`ParticleSystem`] about a round planet: the altitude, downrange
//! distance and flight-path angle (theory (V.3)) and the osculating orbit
//! (V.4) of a state, and the quantities it publishes from them.

use super::ParticleSystem;
use crate::integrate::DynState;
use crate::math::Vec3;
use crate::model::planet::{angle_between_rad, flight_path_angle_rad, OsculatingOrbit, Planet};
use crate::model::{Condition, Density, Kinematics, QuantitySpec};

/// The planet's quantities, in order, with their units: `altitude` (m,
/// |r| − R), `downrange` (m, the great-circle distance over the ground from
/// the start), `flight_path_angle` (deg, of the inertial velocity above the
/// local horizontal; 0 at rest), `perigee_altitude` and `apogee_altitude`
/// (m, of the osculating orbit; the apogee is NaN on an escape trajectory,
/// ε >= 0). The angle is in degrees, as a launch site's is given.
pub const PLANET_QUANTITIES: [(&str, &str); 5] = [
    ("altitude", "m"),
    ("downrange", "m"),
    ("flight_path_angle", "deg"),
    ("perigee_altitude", "m"),
    ("apogee_altitude", "m"),
];

impl ParticleSystem {
    /// The round planet, if the particle has one.
    pub fn planet(&self) -> Option<&Planet> {
        self.planet.as_ref()
    }

    /// The altitude at (t, y), m: above the planet's sphere, |r| − R (V.3),
    /// or the height z over a flat Earth (`x` in 1-D).
    pub fn altitude_m(&self, t: f64, y: &DynState) -> f64 {
        let kin = self.kinematics(t, y);
        match &self.planet {
            Some(planet) => planet.altitude_m(&kin.position_m),
            None => kin.position_m.z,
        }
    }

    /// The downrange distance at (t, y) from the starting point, m: the
    /// great-circle distance R θ over the planet's sphere between the
    /// points under the start and under the particle, both in the
    /// planet-fixed frame (V.3). `None` without a planet.
    pub fn downrange_m(&self, t: f64, y: &DynState) -> Option<f64> {
        let planet = self.planet.as_ref()?;
        let here = planet.to_planet_fixed(t, &self.kinematics(t, y).position_m);
        Some(planet.radius_m * angle_between_rad(&self.start_fixed_m, &here))
    }

    /// The flight-path angle γ = asin(r·v/(|r| |v|)) at (t, y) (V.3), rad,
    /// of the inertial velocity above the local horizontal; `None` without
    /// a planet.
    pub fn flight_path_angle_rad(&self, t: f64, y: &DynState) -> Option<f64> {
        self.planet?;
        let kin = self.kinematics(t, y);
        Some(flight_path_angle_rad(&kin.position_m, &kin.velocity_m_s))
    }

    /// The osculating orbit of the state at (t, y) about the planet's μ
    /// (V.4); `None` without a planet.
    pub fn osculating_orbit(&self, t: f64, y: &DynState) -> Option<OsculatingOrbit> {
        let planet = self.planet.as_ref()?;
        let kin = self.kinematics(t, y);
        Some(planet.osculating_orbit(&kin.position_m, &kin.velocity_m_s))
    }

    /// The right-hand side about the round planet (3-D), out of line so
    /// that the flat bodies of `rhs` are as they were.
    #[inline(never)]
    pub(super) fn rhs_about_planet(&self, t: f64, y: &DynState, dydt: &mut DynState) {
        if let Some(planet) = self.planet {
            self.rhs_in::<3, true>(t, y, dydt, Some(&planet));
        }
    }

    /// The event function of watch `w` about the planet: r·v (m²/s, the
    /// sign of the radial velocity) for `Apogee`, the altitude above the
    /// sphere minus the ground for `Impact` (V.3).
    pub(super) fn round_watch_value(&self, w: usize, s: &[f64]) -> f64 {
        let r = Vec3::new(s[0], s[1], s[2]);
        match (&self.planet, &self.config.watches[w].condition) {
            (_, Condition::Apogee) => r.dot(&Vec3::new(s[3], s[4], s[5])),
            (Some(planet), Condition::Impact { ground_altitude_m }) => {
                planet.altitude_m(&r) - ground_altitude_m
            }
            _ => 1.0,
        }
    }

    /// The specifications of [`PLANET_QUANTITIES`] (none without a planet).
    pub(super) fn planet_quantity_specs(&self) -> Vec<QuantitySpec> {
        if self.planet.is_none() {
            return Vec::new();
        }
        PLANET_QUANTITIES
            .iter()
            .map(|&(name, unit)| QuantitySpec::new(name, unit))
            .collect()
    }

    /// The values of [`PLANET_QUANTITIES`] at (t, y) through `put` (nothing
    /// without a planet). No allocation.
    pub(super) fn planet_quantity_values(&self, t: f64, y: &DynState, put: &mut impl FnMut(f64)) {
        let Some(planet) = &self.planet else {
            return;
        };
        let kin = self.kinematics(t, y);
        let orbit = planet.osculating_orbit(&kin.position_m, &kin.velocity_m_s);
        put(planet.altitude_m(&kin.position_m));
        put(self.downrange_m(t, y).unwrap_or(f64::NAN));
        put(flight_path_angle_rad(&kin.position_m, &kin.velocity_m_s).to_degrees());
        put(orbit.perigee_altitude_m());
        put(orbit.apogee_altitude_m().unwrap_or(f64::NAN));
    }

    /// The dynamic pressure ½ ρ |v_air|² (theory (V.8)) in the air of a
    /// drag of `density` and `wind_m_s`, Pa: over a flat Earth ρ at the
    /// altitude z and v_air = v − wind; about a round planet ρ at |r| − R
    /// and v_air = v − ω × r − wind (the air turns with the planet).
    pub(super) fn dynamic_pressure_pa(
        &self,
        density: &Density,
        wind_m_s: &Vec3,
        kin: &Kinematics,
    ) -> f64 {
        let (altitude, air) = match &self.planet {
            None => (kin.altitude_m(), kin.velocity_m_s - wind_m_s),
            Some(planet) => (
                planet.altitude_m(&kin.position_m),
                kin.velocity_m_s - planet.rotation_velocity_m_s(&kin.position_m) - wind_m_s,
            ),
        };
        0.5 * density.at_altitude(altitude) * air.norm_squared()
    }
}
