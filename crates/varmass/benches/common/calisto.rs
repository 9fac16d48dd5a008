//! Calisto (RocketPy's "First Simulation", issue 10): the Cesaroni M1670
//! motor, the aerodynamics with RocketPy's drag curves
//! (`data/rocketpy/*.csv`), the ISA site at Spaceport America without
//! wind, the rail and the two parachutes. Shared by the `calisto_flight`
//! bench and the test suite (`tests/suite/main.rs` includes this file with
//! `#[path]`), so the benchmarked flight is the tested one.

#![allow(dead_code)]

use varmass::aero::{Aerodynamics, DragCurve, NoseCone, NoseShape, Sweep, Tail, TrapezoidalFins};
use varmass::environment::{Atmosphere, Environment, EnvironmentSpec, GravityModel, Wind};
use varmass::flight::{LaunchRail, Parachute, ParachuteTrigger, RocketBody, RocketFlight};
use varmass::motor::{BatesGrains, DryParts, Nozzle, SolidMotor, ThrustCurve};

/// Cesaroni M1670 (data/motors/Cesaroni_M1670.eng), with RocketPy's (0, 0) first.
pub const M1670: [(f64, f64); 16] = [
    (0.0, 0.0),
    (0.055, 100.0),
    (0.092, 1500.0),
    (0.1, 2000.0),
    (0.15, 2200.0),
    (0.2, 1800.0),
    (0.5, 1950.0),
    (1.0, 2034.0),
    (1.5, 2000.0),
    (2.0, 1900.0),
    (2.5, 1760.0),
    (2.9, 1700.0),
    (3.0, 1650.0),
    (3.3, 530.0),
    (3.4, 350.0),
    (3.9, 0.0),
];

/// A thrust curve from (t, F) pairs.
pub fn curve(points: &[(f64, f64)]) -> ThrustCurve {
    ThrustCurve::new(
        points.iter().map(|p| p.0).collect(),
        points.iter().map(|p| p.1).collect(),
    )
    .unwrap()
}

/// A drag curve C_d(Mach) from one of `data/rocketpy/*.csv`.
pub fn drag_curve(file: &str) -> DragCurve {
    let path = format!("{}/../../data/rocketpy/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let points = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let (mach, cd) = l.split_once(',').unwrap();
            (mach.trim().parse().unwrap(), cd.trim().parse().unwrap())
        })
        .collect();
    DragCurve::table(points).unwrap()
}

/// The M1670 with its BATES grains (`SolidMotor::new` tabulates the grains'
/// regression on the thrust curve's points).
pub fn motor() -> SolidMotor {
    motor_of(curve(&M1670))
}

/// Calisto's motor (grains, dry parts, nozzle) with the thrust curve
/// `thrust` (the M1670's, however it was read).
pub fn motor_of(thrust: ThrustCurve) -> SolidMotor {
    SolidMotor::new(
        thrust,
        BatesGrains {
            count: 5,
            density_kg_m3: 1815.0,
            outer_radius_m: 33.0 / 1000.0,
            initial_inner_radius_m: 15.0 / 1000.0,
            initial_height_m: 120.0 / 1000.0,
            separation_m: 5.0 / 1000.0,
            position_m: 0.397,
        },
        DryParts {
            mass_kg: 1.815,
            inertia_kg_m2: [0.125, 0.125, 0.002],
            center_of_mass_m: 0.317,
        },
        Nozzle {
            position_m: 0.0,
            exit_radius_m: 33.0 / 1000.0,
            throat_radius_m: 11.0 / 1000.0,
        },
    )
    .unwrap()
}

/// Nose cone, four fins and tail, with the power-on and power-off drag.
pub fn aerodynamics() -> Aerodynamics {
    let r = 0.0635;
    Aerodynamics::builder(r)
        .surface(NoseCone {
            shape: NoseShape::VonKarman,
            length_m: 0.55829,
            base_radius_m: r,
            position_m: 1.278,
        })
        .surface(TrapezoidalFins {
            count: 4,
            root_chord_m: 0.120,
            tip_chord_m: 0.060,
            span_m: 0.110,
            sweep: Sweep::SquareTrailingEdge,
            cant_angle_rad: 0.5f64.to_radians(),
            body_radius_m: r,
            position_m: -1.04956,
            airfoil: None,
        })
        .surface(Tail {
            top_radius_m: 0.0635,
            bottom_radius_m: 0.0435,
            length_m: 0.060,
            position_m: -1.194656,
        })
        .drag(
            drag_curve("powerOnDragCurve.csv"),
            drag_curve("powerOffDragCurve.csv"),
        )
        .build()
        .unwrap()
}

/// The ISA at Spaceport America (1400 m, 32.99° N), no wind.
pub fn environment(gravity: GravityModel) -> Environment {
    Environment::new(EnvironmentSpec {
        atmosphere: Atmosphere::Isa,
        gravity,
        wind: Wind::calm(),
        elevation_m: 1400.0,
        latitude_deg: 32.990254,
    })
    .unwrap()
}

/// Calisto with its motor, without parachutes.
pub fn calisto(gravity: GravityModel, rail: LaunchRail) -> RocketFlight {
    calisto_with_motor(motor(), gravity, rail)
}

/// Calisto with the motor `motor`, without parachutes.
pub fn calisto_with_motor(
    motor: SolidMotor,
    gravity: GravityModel,
    rail: LaunchRail,
) -> RocketFlight {
    RocketFlight::new(
        RocketBody {
            mass_kg: 14.426,
            inertia_kg_m2: [6.321, 6.321, 0.034],
            center_of_mass_without_motor_m: 0.0,
            motor_position_m: -1.255,
            aerodynamics: aerodynamics(),
        },
        motor,
        environment(gravity),
        rail,
    )
}

/// The 5.2 m rail at 85°, heading north.
pub fn calisto_rail() -> LaunchRail {
    LaunchRail {
        length_m: 5.2,
        inclination_deg: 85.0,
        heading_deg: 0.0,
        upper_button_position_m: Some(0.0818),
        button_angle_deg: 45.0,
    }
}

/// RocketPy's "First Simulation" whole: Somigliana gravity, the rail, the
/// drogue at apogee and the main at 800 m on the way down, both 1.5 s late.
pub fn calisto_with_parachutes() -> RocketFlight {
    with_parachutes(calisto(GravityModel::Somigliana, calisto_rail()))
}

/// `flight` with Calisto's drogue (1 m², at apogee) and main (10 m², at
/// 800 m on the way down), both 1.5 s late.
pub fn with_parachutes(flight: RocketFlight) -> RocketFlight {
    flight
        .parachute(Parachute {
            name: "drogue".into(),
            drag_area_m2: 1.0,
            trigger: ParachuteTrigger::Apogee,
            lag_s: 1.5,
            added_mass: None,
        })
        .parachute(Parachute {
            name: "main".into(),
            drag_area_m2: 10.0,
            trigger: ParachuteTrigger::HeightOnDescent { height_m: 800.0 },
            lag_s: 1.5,
            added_mass: None,
        })
}

/// The bench's tolerance (rtol = atol): from it on, every tighter tolerance
/// gives the apogee within 1 cm of the 1e-12 run's (on a grid of ratio 1.1
/// down to 1e-8 the worst is 5.6 mm; above 5e-7 the scatter reaches
/// 9.5 mm at 6.2e-7 and 1.4 cm at 1.5e-6, so 1e-6 is not robust: the table
/// in BENCHMARKS.md, "6-DOF flight (Calisto)", and
/// `bench/results/tolerance_sweep/`).
pub const BENCH_TOLERANCE: f64 = 3e-7;

/// The flight's end time, s (it lands near 300 s).
pub const T_END_S: f64 = 600.0;
