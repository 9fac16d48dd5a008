//! # varmass
//!
//! Dynamics of systems of variable mass: particles and rigid bodies that shed
//! or gain mass (rockets, chains, ropes, raindrops, conveyor belts).
//!
//! The crate is split so that numerics and physics stay apart:
//! - [`integrate`]: adaptive Runge–Kutta integrators (DOP853, DOPRI5, fixed-step
//!   RK4) with dense output and event location. It knows nothing of mass.
//! - [`math`]: the concrete `f64` vector, matrix and quaternion types.
//! - [`model`]: the physics: bodies with mass streams and forces (the
//!   Meshcherskiy particle, rockets, the rigid body of variable mass), the
//!   textbook problems as configurations of them, and the phase driver.
//! - [`motor`]: rocket motors: thrust curves, solid motors of BATES grains,
//!   generic motors from tables (theory §9.1).
//! - [`environment`]: standard atmospheres, weather profiles, gravity
//!   against height and wind (theory §9.2).
//! - [`analytic`]: the closed forms of the theory, as test oracles and for users.
//! - [`aero`]: rocket aerodynamics by Barrowman's method as RocketPy computes
//!   it (surfaces, centre of pressure, static margin, drag; theory §9.3).
//! - [`dispersion`]: Monte Carlo dispersion: distributions of inputs, a
//!   random stream per sample (ChaCha20), statistics of outputs.
//!
//! Equation numbers such as (8.16)
//! cite chapter 8 of J. Awrejcewicz, *Classical Mechanics: Dynamics* (Springer,
//! 2012), as restated in the project's `theory.md`. Units are SI throughout.
//!
//! # Example: the second problem of Tsiolkovsky
//!
//! ```
//! use varmass::integrate::{NoObserver, Options, Solver};
//! use varmass::model::{simulate, Force, MassStream, Particle, RateLaw, StreamVelocity};
//!
//! let mut rocket = Particle::one_dimensional(0.0, 0.0, 1000.0) // x = 0 m, v = 0, m = 1000 kg
//!     .dry_mass(250.0)
//!     .stream(MassStream::expel(
//!         "engine",
//!         RateLaw::Exponential { alpha_per_s: 0.05 }, // m = m00 e^(-alpha t), (8.37)
//!         StreamVelocity::exhaust_1d(2000.0),         // exhaust 2000 m/s downwards
//!         750.0,                                      // propellant, kg
//!     ))
//!     .force(Force::UniformGravity { gravity_m_s2: 9.81 })
//!     .stop_on("apogee") // watch the top, and stop there
//!     .build()?;
//! let mut solver = Solver::new(Options::dop853().rtol(1e-10).atol(1e-10))?;
//! let run = simulate(&mut rocket, &mut solver, 1e4, &mut NoObserver)?;
//! assert_eq!(run.events[0].name, "burnout");
//! assert!((run.events[0].t - 27.725887222397812).abs() < 1e-9);
//! assert!((run.y[0] - 353370.498066).abs() < 1e-5); // the apogee of (8.47), m
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

pub mod aero;
pub mod analytic;
pub mod dispersion;
pub mod environment;
pub mod flight;
pub mod integrate;
pub mod math;
pub mod model;
pub mod motor;
