//! Issue 9 item 5: a round planet. Central gravity and J2 (V.1) against
//! Kepler's closed forms and the secular nodal regression, the launch-site
//! conversion (V.2) round trip, altitude, downrange and flight-path angle
//! (V.3), the osculating orbit (V.4), the pole launch against the 1-D
//! inverse-square rocket, and invariances.

use std::f64::consts::{PI, TAU};

use varmass::integrate::{Crossing, DynState, Options, Recorder, Solver};
use varmass::math::{Mat3, Vec3};
use varmass::model::planet::{
    central_gravity_m_s2, central_potential_j_kg, flight_path_angle_rad, EARTH_J2, EARTH_MU_M3_S2,
};
use varmass::model::{
    simulate, Burn, Condition, Density, Exhaust, Force, Launch, LaunchSite, Model, ModelError,
    OsculatingOrbit, Particle, ParticleSystem, Planet, Rocket, RunOutcome, Stage, ThrustDirection,
    Watch, PLANET_QUANTITIES,
};

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

fn tight() -> Solver<DynState> {
    Solver::new(Options::new(Default::default(), 1e-12, 1e-12)).unwrap()
}

fn position(y: &DynState) -> Vec3 {
    Vec3::new(y[0], y[1], y[2])
}

fn velocity(y: &DynState) -> Vec3 {
    Vec3::new(y[3], y[4], y[5])
}

/// The state on `grid`, and the run.
fn on_grid<M: Model>(
    system: &mut M,
    grid: Vec<f64>,
    t_end: f64,
) -> (Vec<(f64, DynState)>, RunOutcome) {
    let mut rec = Recorder::on_grid(grid);
    let run = simulate(system, &mut tight(), t_end, &mut rec).unwrap();
    (rec.samples, run)
}

/// A watch on a zero of a function of the kinematics.
fn watch(name: &str, crossing: Crossing, f: fn(&varmass::model::Kinematics) -> f64) -> Watch {
    Watch {
        name: name.into(),
        condition: Condition::Function {
            function: std::sync::Arc::new(f),
            crossing,
        },
        stop: false,
    }
}

/// A central field at rest: the Earth's μ and equatorial radius, no J2, no
/// rotation.
fn kepler_earth() -> Planet {
    Planet::spherical(EARTH_MU_M3_S2, 6_378_137.0)
}

/// A body put on orbit at altitude `h` over the equator at longitude 0,
/// heading east at `speed` with flight-path angle `gamma_deg`.
fn orbiter(planet: Planet, h: f64, speed: f64, gamma_deg: f64) -> Particle {
    let site = LaunchSite {
        latitude_deg: 0.0,
        longitude_deg: 0.0,
        altitude_m: h,
    };
    Particle::around(
        planet,
        &site,
        &Launch::new(speed, 90.0, gamma_deg).inertial(),
        100.0,
    )
    .unwrap()
}

fn energy_per_kg(system: &ParticleSystem, t: f64, y: &DynState) -> f64 {
    let kin = system.kinematics(t, y);
    (system.kinetic_energy_j(&kin) + system.potential_energy_j(&kin).unwrap()) / kin.mass_kg
}

#[test]
fn round_planet_circular_orbit_stays_circular_with_kepler_period() {
    let planet = kepler_earth();
    let r0 = planet.radius_m + 400e3;
    let v0 = (planet.mu_m3_s2 / r0).sqrt();
    let period = TAU * (r0.powi(3) / planet.mu_m3_s2).sqrt();
    let mut system = orbiter(planet, 400e3, v0, 0.0).build().unwrap();
    let (t0, y0) = system.initial();
    let e0 = energy_per_kg(&system, t0, &y0);
    let orbit = system.osculating_orbit(t0, &y0).unwrap();
    assert!(orbit.eccentricity < 1e-15, "e = {}", orbit.eccentricity);
    assert!(rel(orbit.period_s(planet.mu_m3_s2).unwrap(), period) < 1e-14);
    let grid: Vec<f64> = (1..=500).map(|i| i as f64 * 5.0 * period / 500.0).collect();
    let (samples, _) = on_grid(&mut system, grid, 5.0 * period);
    assert_eq!(samples.len(), 500);
    for (t, y) in &samples {
        assert!(rel(position(y).norm(), r0) < 1e-10, "radius at {t}");
        assert!(rel(velocity(y).norm(), v0) < 1e-10, "speed at {t}");
        assert!(
            rel(energy_per_kg(&system, *t, y), e0) < 1e-10,
            "energy at {t}"
        );
        assert!(system.flight_path_angle_rad(*t, y).unwrap().abs() < 1e-10);
        assert!((system.altitude_m(*t, y) - 400e3).abs() < 1e-10 * r0);
    }
    // Back at the start after each period: every 100th sample.
    for k in 1..=5 {
        let (_, y) = &samples[100 * k - 1];
        let miss = (position(y) - position(&y0)).norm();
        assert!(
            miss < 1e-9 * r0,
            "after {k} periods, {miss} m from the start"
        );
    }
    // Half a period: on the far side, downrange π R.
    let (t, y) = &samples[49];
    assert!(rel(system.downrange_m(*t, y).unwrap(), PI * planet.radius_m) < 1e-9);
}

#[test]
fn round_planet_kepler_ellipse_extremes_match_the_osculating_perigee_and_apogee() {
    let planet = kepler_earth();
    // 300 km up, 7.9 km/s climbing at 4 degrees: an ellipse whose perigee
    // and apogee lie elsewhere than the start.
    let mut particle = orbiter(planet, 300e3, 7900.0, 4.0);
    particle.watches.push(Watch::apogee(false));
    particle
        .watches
        .push(watch("perigee", Crossing::Rising, |k| {
            k.position_m.dot(&k.velocity_m_s)
        }));
    let mut system = particle.build().unwrap();
    let (t0, y0) = system.initial();
    let orbit = system.osculating_orbit(t0, &y0).unwrap();
    assert!(orbit.eccentricity > 0.01 && orbit.eccentricity < 0.1);
    let r_a = orbit.apogee_radius_m.unwrap();
    let r_p = orbit.perigee_radius_m;
    let a = orbit.semi_major_axis_m;
    assert!(rel(r_p, a * (1.0 - orbit.eccentricity)) < 1e-12);
    assert!(rel(r_a + r_p, 2.0 * a) < 1e-14);
    let period = orbit.period_s(planet.mu_m3_s2).unwrap();
    let (_, run) = on_grid(&mut system, Vec::new(), 3.2 * period);
    let apogees: Vec<_> = run.events.iter().filter(|e| e.name == "apogee").collect();
    let perigees: Vec<_> = run.events.iter().filter(|e| e.name == "perigee").collect();
    assert_eq!((apogees.len(), perigees.len()), (3, 3));
    for e in &apogees {
        assert!(rel(position(&e.y).norm(), r_a) < 1e-10, "apogee at {}", e.t);
        let h = system
            .osculating_orbit(e.t, &e.y)
            .unwrap()
            .apogee_altitude_m()
            .unwrap();
        assert!(rel(h, r_a - planet.radius_m) < 1e-9);
    }
    for e in &perigees {
        assert!(
            rel(position(&e.y).norm(), r_p) < 1e-10,
            "perigee at {}",
            e.t
        );
    }
    for pair in apogees.windows(2).chain(perigees.windows(2)) {
        assert!(rel(pair[1].t - pair[0].t, period) < 1e-10);
    }
}

#[test]
fn round_planet_energy_and_angular_momentum_conserved_and_with_j2_only_h_z() {
    let inclined = |planet: Planet| {
        let site = LaunchSite {
            latitude_deg: 20.0,
            longitude_deg: 30.0,
            altitude_m: 500e3,
        };
        let launch = Launch::new(7800.0, 40.0, 2.0).inertial();
        Particle::around(planet, &site, &launch, 10.0)
            .unwrap()
            .build()
            .unwrap()
    };
    let h = |y: &DynState| position(y).cross(&velocity(y));
    for j2 in [0.0, EARTH_J2] {
        let planet = Planet {
            j2,
            ..kepler_earth()
        };
        let mut system = inclined(planet);
        let (t0, y0) = system.initial();
        let (e0, h0) = (energy_per_kg(&system, t0, &y0), h(&y0));
        let grid: Vec<f64> = (1..=200).map(|i| i as f64 * 100.0).collect();
        let (samples, _) = on_grid(&mut system, grid, 20_000.0);
        let mut drift_xy: f64 = 0.0;
        for (t, y) in &samples {
            assert!(
                rel(energy_per_kg(&system, *t, y), e0) < 1e-10,
                "energy at {t}, J2 {j2}"
            );
            let hy = h(y);
            assert!(rel(hy.z, h0.z) < 1e-10, "h_z at {t}, J2 {j2}");
            drift_xy = drift_xy.max((hy - h0).norm() / h0.norm());
        }
        if j2 == 0.0 {
            assert!(drift_xy < 1e-10, "|h| drift {drift_xy}");
        } else {
            // The node regresses: h turns about z by a visible angle.
            assert!(drift_xy > 1e-3, "|h| drift {drift_xy} with J2");
        }
    }
}

#[test]
fn round_planet_j2_nodal_regression_matches_the_secular_rate() {
    let planet = Planet {
        j2: EARTH_J2,
        ..kepler_earth()
    };
    // A near-circular orbit at 7000 km, inclined 50 degrees: launched at the
    // ascending node heading at azimuth 40 (i = 90 − 40 at the equator).
    let r0 = 7_000e3;
    let mut particle = orbiter(
        planet,
        r0 - planet.radius_m,
        (planet.mu_m3_s2 / r0).sqrt(),
        0.0,
    );
    let launch = Launch::new((planet.mu_m3_s2 / r0).sqrt(), 40.0, 0.0).inertial();
    let site = LaunchSite {
        latitude_deg: 0.0,
        longitude_deg: 0.0,
        altitude_m: r0 - planet.radius_m,
    };
    particle = particle.launched_at(0.0, &site, &launch).unwrap();
    particle
        .watches
        .push(watch("node", Crossing::Rising, |k| k.position_m.z));
    let mut system = particle.build().unwrap();
    let (t0, y0) = system.initial();
    let orbit = system.osculating_orbit(t0, &y0).unwrap();
    assert!((orbit.inclination_rad.to_degrees() - 50.0).abs() < 1e-12);
    let period = orbit.period_s(planet.mu_m3_s2).unwrap();
    let grid: Vec<f64> = (1..=3050).map(|i| i as f64 * period / 100.0).collect();
    let (samples, run) = on_grid(&mut system, grid, 30.5 * period);
    let nodes: Vec<_> = run.events.iter().filter(|e| e.name == "node").collect();
    assert_eq!(nodes.len(), 30);
    let longitude = |y: &DynState| y[1].atan2(y[0]);
    let (first, last) = (nodes[0], nodes[nodes.len() - 1]);
    let measured = (longitude(&last.y) - longitude(&first.y)) / (last.t - first.t);
    // The secular rate of first-order theory, −(3/2) n J2 (R/p)² cos i, wants
    // the mean elements: the osculating ones averaged over the whole orbits
    // sampled (the first 3000 samples, 30 periods). The osculating elements
    // of the start differ from them by the short-period terms, O(J2 (R/a)²)
    // ~ 1e-3 relative, which would show as a 4e-3 error in the rate.
    let whole = &samples[..3000];
    let mean = |f: &dyn Fn(&OsculatingOrbit) -> f64| {
        whole
            .iter()
            .map(|(t, y)| f(&system.osculating_orbit(*t, y).unwrap()))
            .sum::<f64>()
            / whole.len() as f64
    };
    let a = mean(&|o| o.semi_major_axis_m);
    let p = mean(&|o| o.semi_latus_rectum_m);
    let i = mean(&|o| o.inclination_rad);
    let n = (planet.mu_m3_s2 / a.powi(3)).sqrt();
    let secular = -1.5 * n * EARTH_J2 * (planet.radius_m / p).powi(2) * i.cos();
    // Node to node, the short-period terms of the node itself repeat; what
    // is left is the first-order theory's error, the terms in J2², about
    // J2 (R/a)² ~ 1e-3 of the rate, and the averaging's own error, of the
    // same order: 2e-3 allows both.
    let error = rel(measured, secular);
    println!("nodal rate {measured:e} rad/s, secular {secular:e} rad/s, relative {error:e}");
    assert!(
        error < 2e-3,
        "nodal rate {measured} rad/s against {secular} rad/s: {error:e}"
    );
    assert!(measured < 0.0);
}

#[test]
fn round_planet_launch_site_round_trips() {
    let planet = Planet::earth();
    let sites = [
        (28.5, -80.6, 0.0),
        (-35.2, 149.1, 1500.0),
        (5.2, -52.8, 10.0),
        (89.5, 10.0, 200.0),
        (-60.0, 179.9, 120e3),
    ];
    let launches = [
        (0.0, 0.0, 90.0),
        (300.0, 90.0, 45.0),
        (7500.0, 200.0, -5.0),
        (10.0, 359.0, 0.0),
    ];
    for &(lat, lon, alt) in &sites {
        let site = LaunchSite {
            latitude_deg: lat,
            longitude_deg: lon,
            altitude_m: alt,
        };
        for &(speed, azimuth, gamma) in &launches {
            for t0 in [0.0, 1234.5] {
                let launch = Launch::new(speed, azimuth, gamma);
                let (r, v) = planet.launch_state(&site, &launch, t0).unwrap();
                assert!(
                    (planet.altitude_m(&r) - alt).abs() < 1e-8,
                    "altitude at {site:?}"
                );
                let back = planet.site_at(t0, &r);
                assert!((back.latitude_deg - lat).abs() < 1e-10, "{back:?}");
                assert!((back.longitude_deg - lon).abs() < 1e-10, "{back:?}");
                assert!((back.altitude_m - alt).abs() < 1e-8);
                // Relative to the turning ground, the launch's own heading.
                let ground = v - planet.rotation_velocity_m_s(&r);
                assert!(rel(ground.norm() + 1.0, speed + 1.0) < 1e-13);
                if speed > 0.0 {
                    let (a, g) = planet.heading_deg(t0, &r, &ground);
                    assert!((g - gamma).abs() < 1e-10, "gamma {g} for {gamma}");
                    if gamma.abs() < 90.0 {
                        assert!((a - azimuth).abs() < 1e-9, "azimuth {a} for {azimuth}");
                    }
                    let fpa = flight_path_angle_rad(&r, &ground).to_degrees();
                    assert!((fpa - gamma).abs() < 1e-10);
                }
                // An inertial launch is the same without the ground's velocity.
                let (r2, v2) = planet.launch_state(&site, &launch.inertial(), t0).unwrap();
                assert_eq!(r2, r);
                assert!((v2 - ground).norm() < 1e-9 * (1.0 + speed));
            }
        }
    }
    // The ground's velocity at the equator: ω R eastward.
    let equator = LaunchSite {
        latitude_deg: 0.0,
        longitude_deg: 0.0,
        altitude_m: 0.0,
    };
    let (_, v) = planet
        .launch_state(&equator, &Launch::new(0.0, 0.0, 0.0), 0.0)
        .unwrap();
    assert!(rel(v.y, planet.rotation_rate_rad_s * planet.radius_m) < 1e-15);
    assert_eq!((v.x, v.z), (0.0, 0.0));
}

/// A one-stage rocket with exponential burn and an exponential atmosphere.
fn stage() -> Stage {
    Stage {
        name: "booster".into(),
        dry_mass_kg: 2000.0,
        propellant_mass_kg: 8000.0,
        exhaust: Exhaust::Speed {
            exhaust_speed_m_s: 2800.0,
        },
        burn: Burn::Exponential { alpha_per_s: 0.02 },
    }
}

fn air() -> Force {
    Force::Drag {
        drag_coefficient: 0.4,
        reference_area_m2: 1.5,
        density: Density::Exponential {
            sea_level_kg_m3: 1.225,
            scale_height_m: 8500.0,
        },
        wind_m_s: Vec3::zeros(),
    }
}

#[test]
fn round_planet_vertical_launch_from_the_pole_matches_the_1d_inverse_square_rocket() {
    let planet = kepler_earth();
    let g0 = planet.mu_m3_s2 / (planet.radius_m * planet.radius_m);
    let mut flat = Rocket::vertical(vec![stage()])
        .force(Force::InverseSquareGravity {
            surface_gravity_m_s2: g0,
            radius_m: planet.radius_m,
        })
        .force(air())
        .watch(Watch::apogee(false))
        .watch(Watch::impact(true))
        .build()
        .unwrap();
    let pole = LaunchSite {
        latitude_deg: 90.0,
        longitude_deg: 0.0,
        altitude_m: 0.0,
    };
    let mut rocket = Rocket::three_dimensional(vec![stage()], ThrustDirection::Fixed(Vec3::z()));
    rocket.body = Particle::around(planet, &pole, &Launch::new(0.0, 0.0, 90.0), 1.0)
        .unwrap()
        .force(air())
        .watch(Watch::apogee(false))
        .watch(Watch::impact(true));
    let mut round = rocket.build().unwrap();
    let grid: Vec<f64> = (1..=60).map(|i| i as f64 * 20.0).collect();
    let (a, run_a) = on_grid(&mut flat, grid.clone(), 5000.0);
    let (b, run_b) = on_grid(&mut round, grid, 5000.0);
    assert_eq!(a.len(), b.len());
    assert!(a.len() > 30);
    for ((t, ya), (_, yb)) in a.iter().zip(&b) {
        let h = round.altitude_m(*t, yb);
        assert!(
            rel(h, ya[0]) < 1e-9,
            "altitude at {t}: {h} against {}",
            ya[0]
        );
        assert!(rel(yb[5], ya[1]) < 1e-9, "velocity at {t}");
        assert!(rel(yb[6], ya[2]) < 1e-12, "mass at {t}");
        assert!(yb[0].abs() + yb[1].abs() < 1e-6, "off the axis at {t}");
        assert!(round.downrange_m(*t, yb).unwrap() < 1e-6);
    }
    let names = |run: &RunOutcome| {
        run.events
            .iter()
            .map(|e| e.name.clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(names(&run_a), ["burnout", "apogee", "impact"]);
    assert_eq!(names(&run_a), names(&run_b));
    for (ea, eb) in run_a.events.iter().zip(&run_b.events) {
        assert!(
            rel(eb.t, ea.t) < 1e-9,
            "{}: {} against {}",
            ea.name,
            eb.t,
            ea.t
        );
    }
}

#[test]
fn round_planet_rotated_start_gives_the_rotated_trajectory() {
    // Isotropy of a central field: a rotated start gives the rotated
    // trajectory; with J2, the same for a turn about the axis, also with a
    // rotating planet's air (a drag) and a later start, where the launch
    // site has turned with the planet.
    let planet = kepler_earth();
    let base = orbiter(planet, 250e3, 7700.0, 1.5).force(air());
    let q = Mat3::new(0.36, 0.48, -0.8, -0.8, 0.6, 0.0, 0.48, 0.64, 0.6);
    assert!((q * q.transpose() - Mat3::identity()).norm() < 1e-15);
    let mut turned = base.clone();
    turned.position_m = q * base.position_m;
    turned.velocity_m_s = q * base.velocity_m_s;
    let grid: Vec<f64> = (1..=40).map(|i| i as f64 * 50.0).collect();
    let (a, _) = on_grid(&mut base.build().unwrap(), grid.clone(), 2000.0);
    let (b, _) = on_grid(&mut turned.build().unwrap(), grid, 2000.0);
    for ((t, ya), (_, yb)) in a.iter().zip(&b) {
        let miss = (q * position(ya) - position(yb)).norm();
        assert!(miss < 1e-9 * position(ya).norm(), "{miss} m at {t}");
    }

    let earth = Planet::earth();
    let site = LaunchSite {
        latitude_deg: 28.5,
        longitude_deg: -80.6,
        altitude_m: 0.0,
    };
    let launch = Launch::new(7000.0, 95.0, 10.0);
    let shift = 777.0;
    let later_site = LaunchSite {
        longitude_deg: site.longitude_deg - (earth.rotation_rate_rad_s * shift).to_degrees(),
        ..site
    };
    let now = Particle::around(earth, &site, &launch, 50.0)
        .unwrap()
        .force(air());
    let later = now
        .clone()
        .launched_at(shift, &later_site, &launch)
        .unwrap();
    assert!((later.position_m - now.position_m).norm() < 1e-8);
    let mut now = now.build().unwrap();
    let mut later = later.build().unwrap();
    let grid: Vec<f64> = (1..=20).map(|i| i as f64 * 30.0).collect();
    let shifted: Vec<f64> = grid.iter().map(|t| t + shift).collect();
    let (a, _) = on_grid(&mut now, grid, 600.0);
    let (b, _) = on_grid(&mut later, shifted, 600.0 + shift);
    assert_eq!(a.len(), 20);
    for ((ta, ya), (tb, yb)) in a.iter().zip(&b) {
        let miss = (position(ya) - position(yb)).norm();
        assert!(miss < 1e-8 * position(ya).norm(), "{miss} m at {ta}");
        let (da, db) = (
            now.downrange_m(*ta, ya).unwrap(),
            later.downrange_m(*tb, yb).unwrap(),
        );
        assert!(
            (da - db).abs() < 1e-6 * da.max(1.0),
            "downrange {da} against {db}"
        );
    }
}

#[test]
fn round_planet_drag_depends_on_the_velocity_relative_to_the_turning_air() {
    let earth = Planet::earth();
    let r = Vec3::new(3.0e6, 4.0e6, 3.2e6);
    let kin = |v: Vec3| varmass::model::Kinematics {
        t_s: 0.0,
        position_m: r,
        velocity_m_s: v,
        mass_kg: 1.0,
    };
    let ground = earth.rotation_velocity_m_s(&r);
    assert_eq!(
        air().force_about_planet_n(&kin(ground), &earth),
        Vec3::zeros()
    );
    // The same velocity relative to the air, the same drag: over the
    // turning planet, and over one at rest at the same altitude.
    let still = Planet {
        rotation_rate_rad_s: 0.0,
        ..earth
    };
    let relative = Vec3::new(100.0, -250.0, 40.0);
    let turning = air().force_about_planet_n(&kin(ground + relative), &earth);
    let resting = air().force_about_planet_n(&kin(relative), &still);
    assert!((turning - resting).norm() < 1e-15 * resting.norm());
    let h = earth.altitude_m(&r);
    let expected = 0.5 * 1.225 * (-h / 8500.0).exp() * 0.4 * 1.5 * relative.norm_squared();
    assert!(rel(resting.norm(), expected) < 1e-14);
}

#[test]
fn round_planet_j2_gravity_is_the_gradient_of_its_potential() {
    let (mu, r_e, j2) = (EARTH_MU_M3_S2, 6_378_137.0, EARTH_J2);
    for r in [
        Vec3::new(7.0e6, 0.0, 0.0),
        Vec3::new(3.0e6, -4.0e6, 5.0e6),
        Vec3::new(0.0, 0.0, -6.5e6),
    ] {
        let g = central_gravity_m_s2(mu, r_e, j2, &r);
        let step = 1.0;
        for i in 0..3 {
            let mut e = Vec3::zeros();
            e[i] = step;
            let derivative = (central_potential_j_kg(mu, r_e, j2, &(r + e))
                - central_potential_j_kg(mu, r_e, j2, &(r - e)))
                / (2.0 * step);
            assert!(
                (g[i] + derivative).abs() < 1e-7 * g.norm(),
                "component {i} at {r:?}"
            );
        }
        // Without J2: exactly −μ r/r³.
        let kepler = central_gravity_m_s2(mu, r_e, 0.0, &r);
        assert!((kepler + r * (mu / r.norm().powi(3))).norm() < 1e-15 * kepler.norm());
        // J2 is a correction of at most 3 J2 (R/r)^2 (along the axis).
        assert!((g - kepler).norm() <= 3.000_001 * j2 * (r_e / r.norm()).powi(2) * kepler.norm());
    }
}

#[test]
fn round_planet_escape_has_no_apogee_and_suborbital_perigee_is_underground() {
    let planet = kepler_earth();
    let r = planet.radius_m + 200e3;
    let escape = (2.0 * planet.mu_m3_s2 / r).sqrt() * 1.01;
    let p = orbiter(planet, 200e3, escape, 10.0).build().unwrap();
    let (t, y) = p.initial();
    let orbit = p.osculating_orbit(t, &y).unwrap();
    assert!(orbit.specific_energy_j_kg > 0.0 && orbit.eccentricity > 1.0);
    assert_eq!(orbit.apogee_altitude_m(), None);
    assert!(orbit.semi_major_axis_m < 0.0);
    assert!(
        rel(
            orbit.perigee_radius_m,
            orbit.semi_major_axis_m * (1.0 - orbit.eccentricity)
        ) < 1e-12
    );
    let lob = orbiter(planet, 0.0, 3000.0, 45.0).build().unwrap();
    let (t, y) = lob.initial();
    let orbit = lob.osculating_orbit(t, &y).unwrap();
    assert!(orbit.perigee_altitude_m() < -5e6);
    assert!(orbit.apogee_altitude_m().unwrap() > 0.0);
}

#[test]
fn round_planet_refuses_what_does_not_fit() {
    let planet = Planet::earth();
    let site = LaunchSite {
        latitude_deg: 91.0,
        longitude_deg: 0.0,
        altitude_m: 0.0,
    };
    let err = Particle::around(planet, &site, &Launch::new(0.0, 0.0, 90.0), 1.0).unwrap_err();
    assert!(
        matches!(err, ModelError::OutOfRange { ref parameter, .. } if parameter == "launch_site.latitude_deg"),
        "{err}"
    );
    let site = LaunchSite {
        latitude_deg: 0.0,
        ..site
    };
    let err = Particle::around(planet, &site, &Launch::new(0.0, 0.0, 95.0), 1.0).unwrap_err();
    assert!(err.to_string().contains("flight_path_angle_deg"), "{err}");
    let good = Particle::around(planet, &site, &Launch::new(0.0, 0.0, 90.0), 1.0).unwrap();
    let err = good
        .clone()
        .force(Force::UniformGravity { gravity_m_s2: 9.81 })
        .build()
        .unwrap_err();
    assert!(
        err.to_string().contains("forces[1]") && err.to_string().contains("flat-Earth"),
        "{err}"
    );
    let mut line = Particle::one_dimensional(0.0, 0.0, 1.0);
    line.planet = Some(planet);
    let err = line.build().unwrap_err();
    assert!(err.to_string().contains("3-D"), "{err}");
    let bad = Planet {
        radius_m: -1.0,
        ..planet
    };
    let mut p = good;
    p.planet = Some(bad);
    assert!(p
        .build()
        .unwrap_err()
        .to_string()
        .contains("planet.radius_m"));
    // A flat particle has none of the planet's quantities.
    let flat = Particle::three_dimensional(Vec3::new(0.0, 0.0, 5.0), Vec3::zeros(), 1.0)
        .build()
        .unwrap();
    let (t, y) = flat.initial();
    assert_eq!(flat.altitude_m(t, &y), 5.0);
    assert!(flat.downrange_m(t, &y).is_none() && flat.osculating_orbit(t, &y).is_none());
}

#[test]
fn round_planet_impact_is_at_the_altitude_above_the_sphere() {
    // A ball thrown at 45 degrees from a mountain 2 km high, landing at sea
    // level on the sphere: the impact's altitude is 0, not its z.
    let planet = Planet::earth();
    let site = LaunchSite {
        latitude_deg: 45.0,
        longitude_deg: 7.0,
        altitude_m: 2000.0,
    };
    let mut p = Particle::around(planet, &site, &Launch::new(300.0, 60.0, 45.0), 1.0)
        .unwrap()
        .watch(Watch::apogee(false))
        .watch(Watch::impact(true));
    p.stop_on.clear();
    let mut system = p.build().unwrap();
    let (_, run) = on_grid(&mut system, Vec::new(), 1000.0);
    assert_eq!(run.events.len(), 2);
    let (apogee, impact) = (&run.events[0], &run.events[1]);
    assert_eq!(impact.name, "impact");
    assert!(system.altitude_m(impact.t, &impact.y).abs() < 1e-6);
    let rv = position(&apogee.y).dot(&velocity(&apogee.y));
    assert!(rv.abs() < 1e-6 * position(&apogee.y).norm());
    let fpa = system.flight_path_angle_rad(apogee.t, &apogee.y).unwrap();
    assert!(fpa.abs() < 1e-12);
    // Roughly a flat-Earth throw: range v² sin 2γ / g plus the drop of 2 km.
    let range = system.downrange_m(impact.t, &impact.y).unwrap();
    assert!(range > 9000.0 && range < 11_500.0, "range {range} m");
}

#[test]
fn round_planet_quantities_are_published_through_the_model() {
    let planet = Planet::earth();
    let site = LaunchSite {
        latitude_deg: 5.2,
        longitude_deg: -52.8,
        altitude_m: 0.0,
    };
    let mut p = Particle::around(planet, &site, &Launch::new(900.0, 80.0, 60.0), 50_000.0)
        .unwrap()
        .force(air());
    p.stop_on.clear();
    let mut system = p.build().unwrap();
    let specs = system.quantities();
    let names: Vec<&str> = specs.iter().map(|s| s.name.as_str()).collect();
    let at = |name: &str| names.iter().position(|n| *n == name).unwrap();
    for (name, unit) in PLANET_QUANTITIES {
        assert_eq!(specs[at(name)].unit, unit, "{name}");
    }
    let (_, run) = on_grid(&mut system, Vec::new(), 60.0);
    let (t, y) = (run.t, run.y);
    let mut values = vec![0.0; specs.len()];
    system.evaluate_quantities(t, &y, &mut values);
    let orbit = system.osculating_orbit(t, &y).unwrap();
    assert_eq!(values[at("altitude")], system.altitude_m(t, &y));
    assert_eq!(values[at("downrange")], system.downrange_m(t, &y).unwrap());
    let gamma = system.flight_path_angle_rad(t, &y).unwrap().to_degrees();
    assert_eq!(values[at("flight_path_angle")], gamma);
    assert_eq!(values[at("perigee_altitude")], orbit.perigee_altitude_m());
    assert_eq!(
        values[at("apogee_altitude")],
        orbit.apogee_altitude_m().unwrap()
    );
    assert!(
        values[at("altitude")] > 1e3 && values[at("downrange")] > 1e3,
        "{values:?}"
    );
    // The dynamic pressure in the turning air at the altitude above the sphere.
    let kin = system.kinematics(t, &y);
    let air_speed = (kin.velocity_m_s - planet.rotation_velocity_m_s(&kin.position_m)).norm();
    let h = planet.altitude_m(&kin.position_m);
    let q = 0.5 * 1.225 * (-h / 8500.0).exp() * air_speed * air_speed;
    assert!(rel(values[at("dynamic_pressure")], q) < 1e-14);
    // A flat particle publishes none of them.
    let flat = Particle::three_dimensional(Vec3::zeros(), Vec3::zeros(), 1.0)
        .build()
        .unwrap();
    assert!(flat.quantities().iter().all(|s| s.name != "altitude"));
}
