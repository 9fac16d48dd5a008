//! Physics of systems of variable mass: bodies with mass streams and forces.
//!
//! The general system is a body that carries any number of [`MassStream`]s
//! (each expelling or absorbing mass with its own rate law and velocity) and
//! feels external [`Force`]s. The textbook problems are configurations of it:
//! a rocket is a particle with one expelled stream per stage and separations
//! that drop the stages' dry masses; a chain lifted off a heap is a particle
//! absorbing mass at rest.
//!
//! - [`Particle`] / [`ParticleSystem`]: the generalized Meshcherskiy
//!   equation (8.16)/(8.18), in 1-D or 3-D.
//! - [`Planet`] ([`planet`]): a round planet (central gravity and J2,
//!   altitude above a sphere, launch sites, osculating orbits) for a 3-D
//!   particle; without one a particle flies over a flat Earth, z up.
//! - [`simulate`]: runs a [`Model`] through its events (burnout, staging,
//!   apogee, impact).
//!
//! This module knows nothing of step sizes: it hands right-hand sides and
//! event functions to [`crate::integrate`].

mod augmented;
mod chain;
mod drum;
mod error;
mod force;
mod kinematics;
mod particle;
mod particle_system;
pub mod planet;
pub mod rigid;
mod rocket;
mod simulation;
mod stream;

pub use augmented::{
    Action, ActionRecord, Augmented, Extremum, Function, Integral, ScalarFunction, ScenarioEvent,
    Trigger as EventTrigger,
};
pub use chain::{ChainHeap, ChainVariant, Heap};
pub use drum::{DrumRope, DrumSystem, DrumVariant, DRUM_QUANTITIES};
pub use error::{mass_round_off_kg, ModelError};
pub use force::{Density, DragCoefficient, DragCoefficientFunction, Force, ForceFunction};
pub use kinematics::Kinematics;
pub use particle::{Condition, Dimension, EventFunction, Particle, Separation, Trigger, Watch};
pub use particle_system::{ParticleSystem, HEAP_QUANTITIES, PLANET_QUANTITIES};
pub use planet::{Launch, LaunchSite, OsculatingOrbit, Planet};
pub use rigid::{RigidBody, RigidBodySystem};
pub use rocket::{Burn, Exhaust, Rocket, Stage, ThrustDirection, STANDARD_GRAVITY_M_S2};
pub use simulation::{
    simulate, simulate_observed, EventAction, EventHit, InvariantViolation, Model, ModelAction,
    ModelEvent, ModelObserver, QuantitySpec, RunOutcome, RunStop, MAX_PHASES,
};
pub use stream::{
    MassStream, RateFunction, RateLaw, StateQuantity, StreamKind, StreamVelocity, Table,
    VelocityFunction,
};
