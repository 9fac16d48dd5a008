//! A rigid body of variable mass (theory §5, (8.49)–(8.59)).
//!
//! # The body
//!
//! A body is a dry part (mass, centre of mass, inertia about its own centre)
//! plus any number of *mass elements* (a tank, a grain of propellant, the rope
//! wound on a drum): each sits at a fixed centre in body axes, holds a mass
//! that changes, and has an inertia about its own centre that is a function of
//! that mass ([`InertiaLaw`]). The inertia tensor I(t) about the body's
//! reference point B (the origin of body axes) is the sum of the parts moved
//! there by the parallel-axis theorem, I_B = I_own + m (|c|² 1 − c cᵀ).
//! Elements gain and lose mass through [`BodyStream`]s: a stream draws from
//! (or feeds) one named element at a rate (any [`crate::model::RateLaw`] or a
//! rigid-body law, [`BodyRate`]) and the mass leaves (enters) at a point p of
//! the body with a velocity ([`JetVelocity`]) relative to that point of the
//! body, w = u − (v_B + ω × p) in body axes, or absolute, u.
//!
//! # Frames and conventions
//!
//! Body axes are fixed in the body, with origin B. The attitude is the unit
//! quaternion q taking body axes to the inertial frame (x_inertial = q x_body
//! q*), integrated as q' = ½ q ⊗ (0, ω) with ω the angular velocity in body
//! axes; q is normalised only when read (rotation matrices, outputs), never
//! in the state. A stream's sign is s = −1 for expulsion, +1 for absorption,
//! and its rate q >= 0 (so mdot1 = q or mdot2 = q of (8.1)).
//!
//! # Equations
//!
//! With S = Σ m c the first moment about B (S = m c_G), v the velocity of B,
//! and F, M the external force (at the centre of mass) and couple, all in
//! body axes, the momentum and angular-momentum theorems (8.6), (8.9) with
//! the fluxes (8.14), (8.52) (erratum: + for absorption, theory §2) give,
//! for the chapter's model ([`MassModel::Chapter`]: each stream's mass leaves
//! or enters where it is lost or gained),
//!
//! ```text
//!   m v' + ω' × S = F + Σ s q w − ω × (m v + ω × S)
//!   I ω' + S × v' = M + (S/m) × F + M^W − v × (ω × S) − ω × (S × v + I ω),
//!   M^W = Σ s q p × w                                                  (8.56)
//! ```
//!
//! (v' the rate of the body-axes components of v; I, S, m about B at the
//! current masses). The momentum the streams carry with the body's own
//! motion, Σ s q (v + ω × p), cancels against d/dt of m, S and I exactly, and
//! about a fixed point (v = 0, S × v' taken up by the support) what is left is
//! (8.57): I ω' + ω × (I ω) = M_O + M_O^W.
//!
//! In the exit-point model ([`MassModel::ExitPoint`]) mass is lost from an
//! element (centre c_e, inertia law dI_e/dm) but leaves at the stream's point
//! p; between them it flows through the body, steadily (quasi-steady flow
//! along the straight path from c_e to p, of negligible mass, rate changes
//! neglected). Its momentum relative to the body J = Σ s q (c_e − p) and
//! angular momentum L = Σ s q p × c_e then enter the balance, and the
//! cancellation above leaves
//!
//! ```text
//!   m v' + ω' × S = F + Σ s q w − ω × (m v + ω × S) − 2 ω × J
//!   I ω' + S × v' = M + (S/m) × F + M^W + Σ s q p × (ω × p) − (dI/dt) ω − ω × L
//!                   − v × (ω × S) − ω × (S × v + I ω)
//! ```
//!
//! With B at the centre of mass and the mass lost there (S = 0, c_e = 0),
//! this is the extended form of theory §5 about the centre of mass,
//! I ω' + ω × I ω = M + M_thrust − (dI/dt) ω − mdot_out [r_e × (ω × r_e)]
//! (Thomson's jet damping), with the Coriolis force −2 ω × J on the centre
//! of mass. B need not be the centre of mass: its migration in the body
//! enters through S and dS/dt. For a point element whose stream leaves at its
//! own centre (p = c_e), J = L = 0 and Σ s q p × (ω × p) = (dI/dt) ω, so the
//! two models coincide.
//!
//! # Supports ([`Support`])
//!
//! - fixed point O = B, (8.50)–(8.57): the second equation with v = 0; the
//!   support's reaction force takes up the first;
//! - fixed axis through O along a body axis a, (8.59): the second equation
//!   along a, with ω = ω a; the bearing takes up the other components;
//! - free flight: both equations. With B the centre of mass and principal
//!   axes that stay principal, they reduce to the Meshcherskiy equation
//!   (8.18) for the centre of mass and to (8.58) for the rotation.
//!
//! The principal-axes form (8.58) and the fixed-axis form (8.59) are special
//! cases of the same code, not separate code.

mod body;
mod inertia;
mod kinematics;
mod load;
mod rail;
mod report;
mod stream;
mod system;

pub use body::{
    BodyCondition, BodyWatch, MassModel, Moment, MomentFunction, RigidBody, StateFunction, Support,
};
pub use inertia::{DryPart, InertiaFunction, InertiaLaw, MassElement, MassProperties};
pub use kinematics::BodyKinematics;
pub use load::{BodyLoad, LoadFunction};
pub use rail::Rail;
pub use report::{BodyReport, ReportFunction};
pub use stream::{BodyRate, BodyRateFunction, BodyStream, BodyVectorFunction, JetVelocity};
pub use system::{AxisLoad, RigidBodySystem, LIFT_OFF, RAIL_EXIT};
