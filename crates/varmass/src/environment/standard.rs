//! The two standard atmospheres, layer by layer in geopotential height
//! (theory §9.2, (V.40)–(V.43)): the ISA of ISO 2533 (RocketPy's layers) and
//! the US Standard Atmosphere 1976 to 86 km.
//!
//! Each layer has a base geopotential height H_b, a base (molecular)
//! temperature T_b and a lapse rate L; the base pressures are those that
//! make the pressure continuous, computed once from p = 101325 Pa at sea
//! level with the model's own constants and written here to full precision
//! (the test `standard_atmospheres` recomputes them). They agree with the
//! published tables to their printed digits (US 1976: 22632.06, 5474.889,
//! 868.0187, 110.9063, 66.93887, 3.956420, 0.3733836 Pa); RocketPy's ISA
//! table rounds them (22632, 5474.87, 868.0164, ...).

use super::AirState;

/// Standard gravity g0, m/s², of both standards' geopotential.
pub const STANDARD_GRAVITY_M_S2: f64 = 9.80665;
/// The ISA's specific gas constant of air, J/(kg K) (ISO 2533, RocketPy).
pub const AIR_GAS_CONSTANT_J_KG_K: f64 = 287.05287;
/// The US 1976 universal gas constant R*, J/(mol K) (its value, not CODATA's).
pub const UNIVERSAL_GAS_CONSTANT_J_MOL_K: f64 = 8.31432;
/// The US 1976 sea-level molar mass of air M0, kg/mol.
pub const MOLAR_MASS_AIR_KG_MOL: f64 = 28.9644e-3;
/// The ratio of specific heats γ of air.
pub const HEAT_CAPACITY_RATIO: f64 = 1.4;
/// Sutherland's β, kg/(m s K^½) (V.43).
pub const SUTHERLAND_BETA_KG_M_S_K05: f64 = 1.458e-6;
/// Sutherland's constant S, K (V.43).
pub const SUTHERLAND_TEMPERATURE_K: f64 = 110.4;
/// The radius r0 of both standards' geopotential height H = r0 z / (r0 + z), m.
pub const GEOPOTENTIAL_RADIUS_M: f64 = 6_356_766.0;

/// The geopotential height H (m') of the geometric altitude z (V.40).
#[inline]
pub fn geopotential_altitude_m(altitude_m: f64) -> f64 {
    GEOPOTENTIAL_RADIUS_M * altitude_m / (GEOPOTENTIAL_RADIUS_M + altitude_m)
}

/// The geometric altitude z of the geopotential height H (V.40).
#[inline]
pub fn geometric_altitude_m(geopotential_m: f64) -> f64 {
    GEOPOTENTIAL_RADIUS_M * geopotential_m / (GEOPOTENTIAL_RADIUS_M - geopotential_m)
}

/// One layer: base geopotential height, m'; base (molecular) temperature,
/// K; lapse rate dT/dH, K/m'; base pressure, Pa.
#[derive(Debug, Clone, Copy)]
struct Layer {
    base_geopotential_m: f64,
    base_temperature_k: f64,
    lapse_rate_k_m: f64,
    base_pressure_pa: f64,
}

const fn layer(base_m: f64, temperature_k: f64, lapse_k_m: f64, pressure_pa: f64) -> Layer {
    Layer {
        base_geopotential_m: base_m,
        base_temperature_k: temperature_k,
        lapse_rate_k_m: lapse_k_m,
        base_pressure_pa: pressure_pa,
    }
}

/// A layered standard atmosphere.
struct Standard {
    layers: &'static [Layer],
    /// Specific gas constant R, J/(kg K).
    gas_constant_j_kg_k: f64,
    /// Geopotential top, m'.
    top_geopotential_m: f64,
    /// Geometric bottom and top, m.
    range_m: (f64, f64),
}

/// The ISA's layers (RocketPy's table, ISO 2533), −2 km to 80 km geopotential.
const ISA_LAYERS: [Layer; 8] = [
    layer(-2000.0, 301.15, -0.0065, 127_773.730_122_932_55),
    layer(0.0, 288.15, -0.0065, 101_325.0),
    layer(11_000.0, 216.65, 0.0, 22_632.040_095_007_793),
    layer(20_000.0, 216.65, 0.001, 5_474.877_424_281_046),
    layer(32_000.0, 228.65, 0.0028, 868.015_776_620_215),
    layer(47_000.0, 270.65, 0.0, 110.905_773_367_310_26),
    layer(51_000.0, 270.65, -0.0028, 66.938_528_121_179_87),
    layer(71_000.0, 214.65, -0.002, 3.956_392_160_396_611_2),
];

/// The ISA's top, geopotential m'.
const ISA_TOP_GEOPOTENTIAL_M: f64 = 80_000.0;

/// The ISA's geometric range, m.
pub(super) const ISA_RANGE_M: (f64, f64) = (
    GEOPOTENTIAL_RADIUS_M * -2000.0 / (GEOPOTENTIAL_RADIUS_M + 2000.0),
    GEOPOTENTIAL_RADIUS_M * ISA_TOP_GEOPOTENTIAL_M
        / (GEOPOTENTIAL_RADIUS_M - ISA_TOP_GEOPOTENTIAL_M),
);

const ISA: Standard = Standard {
    layers: &ISA_LAYERS,
    gas_constant_j_kg_k: AIR_GAS_CONSTANT_J_KG_K,
    top_geopotential_m: ISA_TOP_GEOPOTENTIAL_M,
    range_m: ISA_RANGE_M,
};

/// The US 1976 layers to 84.852 km geopotential (its table 4), the lowest
/// extended down to −5 km geometric as its tables are.
const US1976_LAYERS: [Layer; 7] = [
    layer(0.0, 288.15, -0.0065, 101_325.0),
    layer(11_000.0, 216.65, 0.0, 22_632.063_973_462_926),
    layer(20_000.0, 216.65, 0.001, 5_474.888_669_677_781),
    layer(32_000.0, 228.65, 0.0028, 868.018_684_755_229_3),
    layer(47_000.0, 270.65, 0.0, 110.906_305_554_966_31),
    layer(51_000.0, 270.65, -0.0028, 66.938_873_118_687_52),
    layer(71_000.0, 214.65, -0.002, 3.956_420_428_040_742),
];

/// 86 km geometric, the top of the US 1976's lower atmosphere, m.
const US1976_TOP_M: f64 = 86_000.0;

/// The US 1976's geometric range, m.
pub(super) const US1976_RANGE_M: (f64, f64) = (-5000.0, US1976_TOP_M);

const US1976: Standard = Standard {
    layers: &US1976_LAYERS,
    gas_constant_j_kg_k: UNIVERSAL_GAS_CONSTANT_J_MOL_K / MOLAR_MASS_AIR_KG_MOL,
    top_geopotential_m: GEOPOTENTIAL_RADIUS_M * US1976_TOP_M
        / (GEOPOTENTIAL_RADIUS_M + US1976_TOP_M),
    range_m: US1976_RANGE_M,
};

/// The US 1976's M/M0 from 80 km to 86 km geometric every 0.5 km (its
/// table 8); the kinetic temperature is T = T_M M/M0 (V.42).
const US1976_MOLAR_MASS_RATIO: [f64; 13] = [
    1.0, 0.999996, 0.999989, 0.999971, 0.999941, 0.999909, 0.999870, 0.999829, 0.999786, 0.999741,
    0.999694, 0.999641, 0.999579,
];

impl Standard {
    /// The molecular temperature T_M (K) and pressure (Pa) at the
    /// geopotential height `geopotential_m` (inside the range), (V.41).
    #[inline(always)]
    fn temperature_pressure(&self, geopotential_m: f64) -> (f64, f64) {
        // The highest layer whose base is at or below H (the lowest layer
        // below its base, or for a NaN), searched from the ground up: the
        // bases increase.
        let layers = self.layers;
        let mut index = 0;
        while index + 1 < layers.len() && layers[index + 1].base_geopotential_m <= geopotential_m {
            index += 1;
        }
        let layer = &layers[index];
        let rise_m = geopotential_m - layer.base_geopotential_m;
        let temperature_k = layer.base_temperature_k + layer.lapse_rate_k_m * rise_m;
        let g_over_r = STANDARD_GRAVITY_M_S2 / self.gas_constant_j_kg_k;
        let pressure_pa = if layer.lapse_rate_k_m == 0.0 {
            layer.base_pressure_pa * (-g_over_r * rise_m / layer.base_temperature_k).exp()
        } else {
            // p_b (T_b/T)^{g0/(R L)} (V.41) as p_b exp(g0/(R L) · ln(T_b/T)):
            // a logarithm and an exponential cost about half of `powf`. With
            // |g0/(R L) · ln(T_b/T)| ≤ 1.6 in every layer of both standards,
            // the rounding of the product and of ln moves p by at most
            // ≈ 1.6 · 2 ε + ε ≈ 1e-15 relative (tested against `powf`
            // to 2e-15 below).
            layer.base_pressure_pa
                * ((g_over_r / layer.lapse_rate_k_m)
                    * (layer.base_temperature_k / temperature_k).ln())
                .exp()
        };
        (temperature_k, pressure_pa)
    }

    /// The air at geometric `altitude_m` (clamped to the range), with
    /// `kinetic` turning the molecular temperature into the kinetic one.
    fn air_state(&self, altitude_m: f64, kinetic: impl Fn(f64, f64) -> f64) -> AirState {
        let (altitude_m, molecular_k, pressure_pa) = self.molecular_state(altitude_m);
        let temperature_k = kinetic(altitude_m, molecular_k);
        let (density_kg_m3, speed_of_sound_m_s) =
            self.density_and_speed_of_sound(molecular_k, pressure_pa);
        AirState {
            temperature_k,
            pressure_pa,
            density_kg_m3,
            speed_of_sound_m_s,
            dynamic_viscosity_pa_s: sutherland_viscosity_pa_s(temperature_k),
        }
    }

    /// The clamped geometric altitude, m, the molecular temperature T_M, K,
    /// and the pressure, Pa, at geometric `altitude_m` (V.40), (V.41).
    #[inline(always)]
    fn molecular_state(&self, altitude_m: f64) -> (f64, f64, f64) {
        let (bottom_m, top_m) = self.range_m;
        let altitude_m = altitude_m.clamp(bottom_m, top_m);
        let geopotential_m = geopotential_altitude_m(altitude_m).min(self.top_geopotential_m);
        let (molecular_k, pressure_pa) = self.temperature_pressure(geopotential_m);
        (altitude_m, molecular_k, pressure_pa)
    }

    /// ρ = p / (R T_M) and a = √(γ R T_M) (V.41), (V.42).
    #[inline(always)]
    fn density_and_speed_of_sound(&self, molecular_k: f64, pressure_pa: f64) -> (f64, f64) {
        (
            pressure_pa / (self.gas_constant_j_kg_k * molecular_k),
            (HEAT_CAPACITY_RATIO * self.gas_constant_j_kg_k * molecular_k).sqrt(),
        )
    }

    /// (ρ, a) at geometric `altitude_m`, the same numbers as
    /// [`Standard::air_state`]'s, without the kinetic temperature and
    /// Sutherland's viscosity.
    #[inline(always)]
    fn density_speed(&self, altitude_m: f64) -> (f64, f64) {
        let (_, molecular_k, pressure_pa) = self.molecular_state(altitude_m);
        self.density_and_speed_of_sound(molecular_k, pressure_pa)
    }
}

/// Sutherland's law μ = β T^{3/2} / (T + S), Pa s (V.43).
#[inline]
pub(super) fn sutherland_viscosity_pa_s(temperature_k: f64) -> f64 {
    SUTHERLAND_BETA_KG_M_S_K05 * temperature_k * temperature_k.sqrt()
        / (temperature_k + SUTHERLAND_TEMPERATURE_K)
}

/// The ISA at geometric `altitude_m` above sea level (clamped to −2 km …
/// 80 km geopotential).
#[inline(never)]
pub(super) fn isa_air_state(altitude_m: f64) -> AirState {
    ISA.air_state(altitude_m, |_, molecular_k| molecular_k)
}

/// The ISA's (ρ, a) at geometric `altitude_m` above sea level: the
/// `density_kg_m3` and `speed_of_sound_m_s` of [`isa_air_state`], bit for bit.
#[inline(never)]
pub(super) fn isa_density_speed(altitude_m: f64) -> (f64, f64) {
    ISA.density_speed(altitude_m)
}

/// The US 1976's (ρ, a) at geometric `altitude_m` above sea level (both
/// from the molecular temperature): those of [`us1976_air_state`], bit for bit.
#[inline(never)]
pub(super) fn us1976_density_speed(altitude_m: f64) -> (f64, f64) {
    US1976.density_speed(altitude_m)
}

/// The US 1976 at geometric `altitude_m` above sea level (clamped to
/// −5 km … 86 km).
#[inline(never)]
pub(super) fn us1976_air_state(altitude_m: f64) -> AirState {
    US1976.air_state(altitude_m, |z, molecular_k| {
        molecular_k * us1976_molar_mass_ratio(z)
    })
}

/// M/M0 of the US 1976 at geometric `altitude_m`: 1 below 80 km, linear in
/// its table 8 from 80 km to 86 km.
fn us1976_molar_mass_ratio(altitude_m: f64) -> f64 {
    let steps = (altitude_m - 80_000.0) / 500.0;
    if steps <= 0.0 {
        return 1.0;
    }
    let last = US1976_MOLAR_MASS_RATIO.len() - 1;
    let index = (steps.floor() as usize).min(last - 1);
    let fraction = (steps - index as f64).min(1.0);
    let (low, high) = (
        US1976_MOLAR_MASS_RATIO[index],
        US1976_MOLAR_MASS_RATIO[index + 1],
    );
    low + (high - low) * fraction
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The pressure by exp and ln is `powf`'s to 2e-15 relative, through
    /// every layer of both standards.
    #[test]
    fn pressure_by_exp_ln_matches_powf() {
        let mut worst: f64 = 0.0;
        for model in [&ISA, &US1976] {
            for i in 0..=200_000 {
                let geopotential_m =
                    -2000.0 + f64::from(i) * (model.top_geopotential_m + 2000.0) / 200_000.0;
                let (t, p) = model.temperature_pressure(geopotential_m);
                let layer = model
                    .layers
                    .iter()
                    .rev()
                    .find(|l| l.base_geopotential_m <= geopotential_m)
                    .unwrap_or(&model.layers[0]);
                if layer.lapse_rate_k_m == 0.0 {
                    continue;
                }
                let g_over_r = STANDARD_GRAVITY_M_S2 / model.gas_constant_j_kg_k;
                let reference = layer.base_pressure_pa
                    * (layer.base_temperature_k / t).powf(g_over_r / layer.lapse_rate_k_m);
                worst = worst.max(((p - reference) / reference).abs());
            }
        }
        assert!(worst < 2e-15, "worst relative difference {worst:e}");
    }

    /// The written base pressures are the continuous ones, to round-off.
    #[test]
    fn base_pressures_are_continuous() {
        for model in [&ISA, &US1976] {
            for pair in model.layers.windows(2) {
                let (t, p) = model.temperature_pressure(pair[1].base_geopotential_m - 1e-9);
                assert!((t - pair[1].base_temperature_k).abs() < 1e-9);
                assert!(
                    ((p - pair[1].base_pressure_pa) / p).abs() < 1e-12,
                    "{p} {}",
                    pair[1].base_pressure_pa
                );
            }
        }
    }
}
