//! The ISA and the US Standard Atmosphere 1976 (theory §9.2, (V.40)–(V.43)):
//! the US 1976 against its published table, continuity at the layer
//! boundaries, hydrostatic balance by finite differences, the ISA against
//! RocketPy's check value, the clamping and refusal beyond the range, and
//! no allocation per evaluation.
//!
//! The US 1976 values are those of *U.S. Standard Atmosphere, 1976*
//! (NOAA/NASA/USAF, NOAA-S/T 76-1562), table 4 (base pressures and
//! temperatures at the layer bases) and the density and speed-of-sound
//! columns of its tables at those heights, as recalled from the document;
//! the base pressures were cross-checked by recomputing them from the
//! standard's defining constants (R* = 8.31432, M0 = 28.9644e-3, g0 =
//! 9.80665), which reproduce every printed digit.

use crate::counting;
use varmass::environment::{
    geometric_altitude_m, geopotential_altitude_m, Atmosphere, EnvironmentError,
    GEOPOTENTIAL_RADIUS_M, STANDARD_GRAVITY_M_S2,
};

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// (geopotential height m', p Pa, molecular temperature K, ρ kg/m³) of the
/// US 1976 layer bases.
const US1976_TABLE: [(f64, f64, f64, f64); 8] = [
    (0.0, 101_325.0, 288.15, 1.2250),
    (11_000.0, 22_632.06, 216.65, 0.36392),
    (20_000.0, 5_474.889, 216.65, 0.088035),
    (32_000.0, 868.0187, 228.65, 0.013225),
    (47_000.0, 110.9063, 270.65, 0.0014275),
    (51_000.0, 66.93887, 270.65, 8.6160e-4),
    (71_000.0, 3.956420, 214.65, 6.4211e-5),
    (84_852.0, 0.3733836, 186.946, 6.958e-6),
];

#[test]
fn us1976_matches_its_published_table() {
    for (geopotential_m, pressure_pa, molecular_k, density_kg_m3) in US1976_TABLE {
        let z = geometric_altitude_m(geopotential_m);
        let air = Atmosphere::Us1976.air_state(z);
        // Pressures are printed to 7 digits.
        assert!(
            relative(air.pressure_pa, pressure_pa) < 1e-6,
            "p at {geopotential_m}: {} vs {pressure_pa}",
            air.pressure_pa
        );
        // Densities to 5 digits.
        assert!(
            relative(air.density_kg_m3, density_kg_m3) < 6e-5,
            "rho at {geopotential_m}: {} vs {density_kg_m3}",
            air.density_kg_m3
        );
        // The speed of sound uses the molecular temperature: a = sqrt(γ R* T_M / M0).
        let a = (1.4 * 8.31432 / 28.9644e-3 * molecular_k).sqrt();
        assert!(
            relative(air.speed_of_sound_m_s, a) < 1e-6,
            "a at {geopotential_m}"
        );
        if geopotential_m < 80_000.0 {
            assert!(
                (air.temperature_k - molecular_k).abs() < 1e-6,
                "T at {geopotential_m}"
            );
        }
    }
    // At 86 km geometric the kinetic temperature is T_M M/M0 = 186.946 x
    // 0.999579 = 186.8673 K (the table prints 186.87 K), a = 274.10 m/s.
    let top = Atmosphere::Us1976.air_state(86_000.0);
    assert!((top.temperature_k - 186.8673).abs() < 2e-3, "{top:?}");
    assert!((top.speed_of_sound_m_s - 274.10).abs() < 0.01, "{top:?}");
    // Sea level: a = 340.294 m/s, μ = 1.7894e-5 Pa s.
    let sea = Atmosphere::Us1976.air_state(0.0);
    assert!((sea.speed_of_sound_m_s - 340.294).abs() < 1e-3);
    assert!(relative(sea.dynamic_viscosity_pa_s, 1.7894e-5) < 1e-4);
}

#[test]
fn geopotential_and_geometric_altitude_are_inverse() {
    for z in [-5000.0, 0.0, 11_019.0, 86_000.0] {
        assert!((geometric_altitude_m(geopotential_altitude_m(z)) - z).abs() < 1e-8);
    }
    // 86 km geometric is 84.852 km geopotential.
    assert!((geopotential_altitude_m(86_000.0) - 84_852.05).abs() < 0.01);
}

/// The geopotential bases of both models' layers.
const BASES_M: [f64; 7] = [
    11_000.0, 20_000.0, 32_000.0, 47_000.0, 51_000.0, 71_000.0, 0.0,
];

#[test]
fn both_models_are_continuous_at_their_layer_boundaries() {
    for model in [Atmosphere::Isa, Atmosphere::Us1976] {
        for base in BASES_M {
            let z = geometric_altitude_m(base);
            let (below, above) = (model.air_state(z - 1e-7), model.air_state(z + 1e-7));
            for (what, a, b) in [
                ("T", below.temperature_k, above.temperature_k),
                ("p", below.pressure_pa, above.pressure_pa),
                ("rho", below.density_kg_m3, above.density_kg_m3),
            ] {
                assert!(relative(a, b) < 1e-9, "{model:?} {what} at {base}: {a} {b}");
            }
        }
    }
}

#[test]
fn pressure_is_in_hydrostatic_balance_with_gravity_falling_with_height() {
    // dp/dz = −ρ g(z), g(z) = g0 (r0 / (r0 + z))²: the geopotential's gravity.
    let dz = 0.5;
    for model in [Atmosphere::Isa, Atmosphere::Us1976] {
        let mut z = -1500.0;
        while z < 79_000.0 {
            let near_base = BASES_M
                .iter()
                .any(|b| (geometric_altitude_m(*b) - z).abs() < 2.0 * dz);
            if !near_base {
                let slope = (model.air_state(z + dz).pressure_pa
                    - model.air_state(z - dz).pressure_pa)
                    / (2.0 * dz);
                let ratio = GEOPOTENTIAL_RADIUS_M / (GEOPOTENTIAL_RADIUS_M + z);
                let expected =
                    -model.air_state(z).density_kg_m3 * STANDARD_GRAVITY_M_S2 * ratio * ratio;
                assert!(
                    relative(slope, expected) < 1e-6,
                    "{model:?} at {z} m: {slope} vs {expected}"
                );
            }
            z += 977.0;
        }
    }
}

#[test]
fn isa_is_exact_in_geopotential_and_close_to_rocketpys_samples() {
    // Exact ISA at 668 m geometric (667.93 m'), computed independently.
    let air = Atmosphere::Isa.air_state(668.0);
    assert!(relative(air.pressure_pa, 93_554.150_405) < 1e-9, "{air:?}");
    assert!(
        relative(air.temperature_k, 283.808_456_23) < 1e-10,
        "{air:?}"
    );
    assert!(relative(air.density_kg_m3, 1.148_354_124) < 1e-9, "{air:?}");
    assert!(
        relative(air.speed_of_sound_m_s, 337.720_660_68) < 1e-9,
        "{air:?}"
    );
    // RocketPy's print (Valetudo): 935.66 hPa, 283.815 K, 1.1485 kg/m³; its
    // spline of 100 samples and its temperature linear in geometric height
    // put it 1.3e-4, 2.3e-5 and 1.3e-4 away.
    assert!(relative(air.pressure_pa, 93_566.0) < 2e-4);
    assert!(
        relative(air.pressure_pa, 93_566.0) > 1e-4,
        "not RocketPy's samples"
    );
    assert!(relative(air.temperature_k, 283.815) < 3e-5);
    assert!(relative(air.density_kg_m3, 1.1485) < 2e-4);
    // Sea level.
    let sea = Atmosphere::Isa.air_state(0.0);
    assert_eq!(sea.pressure_pa, 101_325.0);
    assert!(relative(sea.density_kg_m3, 1.225) < 1e-6);
    assert!(relative(sea.speed_of_sound_m_s, 340.294) < 2e-6);
}

#[test]
fn isa_and_us1976_differ_only_by_their_gas_constants_below_80_km() {
    // R = 287.05287 (ISA) against R*/M0 = 287.05307 (US 1976).
    let mut largest: f64 = 0.0;
    for i in 0..=80 {
        let z = 1000.0 * f64::from(i);
        let (isa, us) = (
            Atmosphere::Isa.air_state(z),
            Atmosphere::Us1976.air_state(z),
        );
        largest = largest.max(relative(isa.pressure_pa, us.pressure_pa));
        assert!(relative(isa.density_kg_m3, us.density_kg_m3) < 2e-5, "{z}");
    }
    assert!(largest > 1e-6 && largest < 2e-5, "{largest}");
}

#[test]
fn beyond_the_range_the_state_is_clamped_or_refused() {
    let top = Atmosphere::Us1976.air_state(86_000.0);
    assert_eq!(Atmosphere::Us1976.air_state(120_000.0), top);
    assert_eq!(Atmosphere::Us1976.altitude_range_m(), (-5000.0, 86_000.0));
    assert!(matches!(
        Atmosphere::Us1976.try_air_state(86_000.5),
        Err(EnvironmentError::AltitudeOutOfRange { .. })
    ));
    assert!(Atmosphere::Us1976.try_air_state(f64::NAN).is_err());
    assert_eq!(
        Atmosphere::Us1976
            .try_air_state(-5000.0)
            .unwrap()
            .temperature_k,
        Atmosphere::Us1976.air_state(-6000.0).temperature_k
    );
    // The ISA's top is 80 km geopotential, 81.0196 km geometric.
    let (bottom, isa_top) = Atmosphere::Isa.altitude_range_m();
    assert!((isa_top - 81_019.633).abs() < 1e-3, "{isa_top}");
    assert!((bottom - geometric_altitude_m(-2000.0)).abs() < 1e-9);
    assert_eq!(
        Atmosphere::Isa.air_state(1e6),
        Atmosphere::Isa.air_state(isa_top)
    );
    // -2 km geopotential: 301.15 K, 127774 Pa (RocketPy's table).
    let low = Atmosphere::Isa.air_state(bottom);
    assert!((low.temperature_k - 301.15).abs() < 1e-9);
    assert!(relative(low.pressure_pa, 127_774.0) < 3e-6);
}

#[test]
fn an_evaluation_does_not_allocate() {
    let profile = varmass::environment::AtmosphereProfile::new(vec![
        varmass::environment::ProfileNode {
            height_m: 0.0,
            pressure_pa: 1e5,
            temperature_k: 288.0,
            wind_east_m_s: 0.0,
            wind_north_m_s: 0.0,
        },
        varmass::environment::ProfileNode {
            height_m: 1000.0,
            pressure_pa: 9e4,
            temperature_k: 280.0,
            wind_east_m_s: 1.0,
            wind_north_m_s: 0.0,
        },
    ])
    .unwrap();
    let models = [
        Atmosphere::Isa,
        Atmosphere::Us1976,
        Atmosphere::Profile(std::sync::Arc::new(profile)),
    ];
    let (allocations, sum) = counting::allocations_during(|| {
        let mut sum = 0.0;
        for model in &models {
            for i in 0..100 {
                sum += model.air_state(f64::from(i) * 900.0).density_kg_m3;
            }
        }
        sum
    });
    assert_eq!(allocations, 0);
    assert!(sum > 0.0);
}

/// The density and speed of sound alone (no kinetic temperature, no
/// Sutherland viscosity) are `air_state`'s fields bit for bit, in every
/// model, in and beyond its range, and through an `Environment` over a site.
#[test]
fn density_and_speed_of_sound_equal_the_air_states_bit_for_bit() {
    use varmass::environment::{Environment, EnvironmentSpec, ProfileNode};
    let profile = varmass::environment::AtmosphereProfile::new(vec![
        ProfileNode {
            height_m: -100.0,
            pressure_pa: 102_000.0,
            temperature_k: 290.0,
            wind_east_m_s: 0.0,
            wind_north_m_s: 0.0,
        },
        ProfileNode {
            height_m: 30_000.0,
            pressure_pa: 1_200.0,
            temperature_k: 226.0,
            wind_east_m_s: 0.0,
            wind_north_m_s: 0.0,
        },
    ])
    .unwrap();
    let models = [
        Atmosphere::Isa,
        Atmosphere::Us1976,
        Atmosphere::Profile(std::sync::Arc::new(profile)),
    ];
    for model in models {
        let env = Environment::new(EnvironmentSpec {
            atmosphere: model.clone(),
            elevation_m: 1_401.0,
            ..EnvironmentSpec::default()
        })
        .unwrap();
        for i in 0..=4_000 {
            let altitude_m = -6_000.0 + 25.0 * f64::from(i) + 0.37;
            let air = model.air_state(altitude_m);
            let (density, speed) = model.density_and_speed_of_sound(altitude_m);
            assert_eq!(
                density.to_bits(),
                air.density_kg_m3.to_bits(),
                "{altitude_m}"
            );
            assert_eq!(
                speed.to_bits(),
                air.speed_of_sound_m_s.to_bits(),
                "{altitude_m}"
            );
            assert_eq!(model.density_kg_m3(altitude_m).to_bits(), density.to_bits());
            let air = env.air_state(altitude_m);
            let (density, speed) = env.density_and_speed_of_sound(altitude_m);
            assert_eq!(
                density.to_bits(),
                air.density_kg_m3.to_bits(),
                "{altitude_m}"
            );
            assert_eq!(
                speed.to_bits(),
                air.speed_of_sound_m_s.to_bits(),
                "{altitude_m}"
            );
            assert_eq!(env.density_kg_m3(altitude_m).to_bits(), density.to_bits());
        }
    }
}
