//! The rigid body of variable mass as a system to integrate: the right-hand
//! side of the balance laws of the module docs ((8.50)–(8.59)), its events,
//! and its diagnostics.
//!
//! State layouts (SI): fixed point `[qw, qx, qy, qz, omega_x, omega_y,
//! omega_z, m_<element>...]`; fixed axis `[phi, omega, m_<element>...]`;
//! free flight `[x, y, z, vx, vy, vz, qw, ..., omega_z, m_<element>...]`
//! with (x, y, z), (vx, vy, vz) the inertial position and velocity of the
//! origin B of body axes, q the attitude (body to inertial, not renormalised
//! in the state) and ω in body axes. With non-rolling axes about a body
//! axis ([`RigidBody::non_rolling`], (V.84)) the attitude and ω are those
//! of the non-rolling axes and in them, and the roll angle `roll` follows
//! ω: `[x, ..., vz, qw_n, qx_n, qy_n, qz_n, omega_n_x, omega_n_y,
//! omega_n_z, roll, m_<element>...]` (likewise on a fixed point).

use std::sync::Arc;

use nalgebra::Unit;

use super::body::{BodyCondition, RigidBody, Support};
use super::inertia::{Assembly, KnownInertia, MassProperties};
use super::kinematics::BodyKinematics;

mod actions;
mod diagnostics;
mod evaluate;
mod held;
mod model;
mod ode;
mod quantities;
mod rolling;
use crate::integrate::DYN_CAPACITY;
use crate::math::{Mat3, Quat, UnitQuat, Vec3};
use crate::model::{EventAction, Model, ModelError, StreamKind};
use rolling::Roll;

/// An extra load on a fixed axis, for bodies coupled to others through it
/// (the hanging rope of [`crate::model::DrumRope`]): the axial equation
/// becomes (aᵀ I a + `added_inertia_kg_m2`) ω' = a · (moments) + `moment_n_m`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxisLoad {
    /// Inertia added about the axis, kg m².
    pub added_inertia_kg_m2: f64,
    /// Moment added about the axis, N m.
    pub moment_n_m: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Role {
    ElementEmpty(usize),
    ElementFull(usize),
    StreamEnd(usize),
    Watch(usize),
    /// The body leaves its launch rail.
    RailExit,
    /// The body, held at rest on its rail, starts to move up it.
    LiftOff,
}

#[derive(Debug, Clone)]
struct EventEntry {
    name: String,
    role: Role,
    action: EventAction,
}

/// Where things are in the state.
#[derive(Debug, Clone, Copy)]
struct Layout {
    /// First of x, y, z, vx, vy, vz (free flight).
    translation: Option<usize>,
    /// First of qw, qx, qy, qz (not on a fixed axis).
    attitude: Option<usize>,
    /// phi (fixed axis).
    angle: Option<usize>,
    /// First component of ω (the only one on a fixed axis).
    omega: usize,
    /// The roll angle about the non-rolling axis (V.84).
    roll: Option<usize>,
    /// First element mass.
    masses: usize,
    len: usize,
}

/// The attitude and motion read from a state.
struct Frame {
    attitude: UnitQuat,
    rotation: Mat3,
    omega: Vec3,
    angle: Option<f64>,
    position: Vec3,
    velocity: Vec3,
    /// The roll of body axes in the non-rolling axes of the state (V.84).
    roll: Option<Roll>,
}

/// An element is empty when its mass falls below −`EMPTY_SLACK` × its
/// capacity (round-off of the integrated mass), not at the first round-off
/// below zero.
const EMPTY_SLACK: f64 = 1e-13;

/// The event of a body leaving its launch rail.
pub const RAIL_EXIT: &str = "rail_exit";

/// The event of a body held at rest on its launch rail starting to move up
/// it: the free acceleration's part along the rail rising through zero
/// (V.28).
pub const LIFT_OFF: &str = "lift_off";

/// A rigid body of variable mass ready to integrate (build it with
/// [`RigidBody::build`]).
#[derive(Debug, Clone)]
pub struct RigidBodySystem {
    /// The configuration, the mass distribution and the events: fixed once
    /// built, so shared by every copy of the system (the phase driver's
    /// snapshot copies it at each phase).
    config: Arc<RigidBody>,
    assembly: Arc<Assembly>,
    layout: Layout,
    axis: Option<Vec3>,
    /// Element of each stream.
    stream_element: Vec<usize>,
    active: Vec<bool>,
    /// When each stream's law's clock started, s (the start time, or the
    /// time an action started it).
    started_at_s: Vec<f64>,
    /// Whether each element has been dropped (a separation): its streams
    /// stay stopped.
    dropped: Vec<bool>,
    /// The forces' and couples' names ([`RigidBody::force_labels`],
    /// [`RigidBody::moment_labels`]).
    /// (Shared by every copy of the system: they never change.)
    force_labels: Arc<[String]>,
    moment_labels: Arc<[String]>,
    load_labels: Arc<[String]>,
    /// The factor of each force, then of each couple, then of each load (1 unless an action
    /// scaled it).
    factor: Vec<f64>,
    events: Arc<[EventEntry]>,
    /// Whether each event has been reported in this run (time watches fire once).
    fired: Vec<bool>,
    /// Whether the body is still held by its launch rail (V.28).
    on_rail: bool,
    /// Whether it is held at rest on the rail until [`LIFT_OFF`] (V.28):
    /// its state then does not move but for the masses.
    held_on_rail: bool,
    /// Whether an action stopped the rotation and holds the attitude (V.29).
    attitude_held: bool,
    /// Each element's inertia term at the masses the current phase started
    /// with ([`Model::prepare`](crate::model::Model::prepare)), taken by
    /// the right-hand side for the elements that keep that mass.
    known_inertia: Vec<KnownInertia>,
    /// The mass properties of a phase in which nothing flows, fixed through
    /// it ([`Model::prepare`](crate::model::Model::prepare)).
    still: Option<StillMass>,
}

/// A body's mass properties while no stream runs: the same at every
/// right-hand side of the phase, with the Cholesky factor of the inertia
/// about the centre of mass that the rotation's balance solves with.
#[derive(Debug, Clone)]
pub(crate) struct StillMass {
    /// The element masses they hold for, kg.
    masses_kg: Vec<f64>,
    /// Mass, first moment and inertia about B (zero rates).
    properties: MassProperties,
    /// The factor of the inertia about the centre of mass (`None` when it
    /// is not positive definite: the balance gives NaN, as it would).
    inertia_factor: Option<nalgebra::Cholesky<f64, nalgebra::U3>>,
}

impl StillMass {
    /// The properties for element masses `masses_kg`, when these are the
    /// masses they were computed at (bit for bit) and no stream runs.
    #[inline]
    pub(crate) fn at(&self, masses_kg: &[f64], flowing: bool) -> Option<&Self> {
        let same = self.masses_kg.len() == masses_kg.len()
            && self
                .masses_kg
                .iter()
                .zip(masses_kg)
                .all(|(a, b)| a.to_bits() == b.to_bits());
        (same && !flowing).then_some(self)
    }

    /// Mass, first moment and inertia about B.
    pub(crate) fn properties(&self) -> &MassProperties {
        &self.properties
    }

    /// ω′ from the balance's right side `b` (I_G ω′ = b).
    #[inline]
    pub(crate) fn solve(&self, b: Vec3) -> Vec3 {
        self.inertia_factor
            .as_ref()
            .map(|c| c.solve(&b))
            .unwrap_or_else(|| Vec3::repeat(f64::NAN))
    }
}

impl RigidBodySystem {
    pub(crate) fn new(config: RigidBody) -> Result<Self, ModelError> {
        let n = config.elements.len();
        // The roll angle (V.84) after ω, when the attitude is non-rolling.
        let rolls = usize::from(config.non_rolling_axis.is_some());
        let layout = match config.support {
            Support::FixedPoint => Layout {
                translation: None,
                attitude: Some(0),
                angle: None,
                omega: 4,
                roll: (rolls == 1).then_some(7),
                masses: 7 + rolls,
                len: 7 + rolls + n,
            },
            Support::FixedAxis { .. } => Layout {
                translation: None,
                attitude: None,
                angle: Some(0),
                omega: 1,
                roll: None,
                masses: 2,
                len: 2 + n,
            },
            Support::Free { .. } => Layout {
                translation: Some(0),
                attitude: Some(6),
                angle: None,
                omega: 10,
                roll: (rolls == 1).then_some(13),
                masses: 13 + rolls,
                len: 13 + rolls + n,
            },
        };
        if layout.len > DYN_CAPACITY {
            return Err(ModelError::TooLarge {
                needed: layout.len,
                capacity: DYN_CAPACITY,
            });
        }
        let stream_element: Vec<usize> = config
            .streams
            .iter()
            .map(|s| config.element_index(&s.element).expect("validated"))
            .collect();
        let action = |name: &str, default| {
            if config.stop_on.iter().any(|s| s == name) {
                EventAction::Stop
            } else {
                default
            }
        };
        let mut events = Vec::new();
        for (e, el) in config.elements.iter().enumerate() {
            for (kind, role, suffix) in [
                (StreamKind::Expel, Role::ElementEmpty(e), "empty"),
                (StreamKind::Absorb, Role::ElementFull(e), "full"),
            ] {
                let used = config
                    .streams
                    .iter()
                    .zip(&stream_element)
                    .any(|(s, &se)| se == e && s.kind == kind);
                if used {
                    let name = format!("{} {suffix}", el.name);
                    let action = action(&name, EventAction::Transition);
                    events.push(EventEntry { name, role, action });
                }
            }
        }
        for (k, s) in config.streams.iter().enumerate() {
            if s.rate.end_time_s().is_some() {
                let name = format!("{} end", s.name);
                let action = action(&name, EventAction::Transition);
                events.push(EventEntry {
                    name,
                    role: Role::StreamEnd(k),
                    action,
                });
            }
        }
        for (w, watch) in config.watches.iter().enumerate() {
            let default = if watch.stop {
                EventAction::Stop
            } else {
                EventAction::Record
            };
            events.push(EventEntry {
                name: watch.name.clone(),
                role: Role::Watch(w),
                action: action(&watch.name, default),
            });
        }
        if config.rail.is_some() {
            events.push(EventEntry {
                name: LIFT_OFF.into(),
                role: Role::LiftOff,
                action: action(LIFT_OFF, EventAction::Transition),
            });
            events.push(EventEntry {
                name: RAIL_EXIT.into(),
                role: Role::RailExit,
                action: action(RAIL_EXIT, EventAction::Transition),
            });
        }
        let mut system = Self {
            on_rail: config.rail.is_some(),
            held_on_rail: false,
            attitude_held: false,
            known_inertia: Vec::new(),
            still: None,
            assembly: Arc::new(Assembly::new(&config.dry, &config.elements)),
            axis: config.axis(),
            active: vec![false; config.streams.len()],
            started_at_s: vec![config.start_time_s; config.streams.len()],
            dropped: vec![false; n],
            force_labels: config.force_labels().into(),
            moment_labels: config.moment_labels().into(),
            load_labels: config.load_labels().into(),
            factor: vec![1.0; config.forces.len() + config.moments.len() + config.loads.len()],
            fired: Vec::new(),
            stream_element,
            layout,
            events: events.into(),
            config: Arc::new(config),
        };
        system.start();
        Ok(system)
    }

    /// The configuration it was built from (axes normalised).
    pub fn config(&self) -> &RigidBody {
        &self.config
    }

    /// Number of state components.
    pub fn state_len(&self) -> usize {
        self.layout.len
    }

    /// Index of the mass of element `e` in the state.
    pub fn element_mass_index(&self, e: usize) -> usize {
        self.layout.masses + e
    }

    /// Whether stream `k` runs now.
    pub fn stream_active(&self, k: usize) -> bool {
        self.active[k]
    }

    #[inline(always)]
    fn frame(&self, y: &[f64]) -> Frame {
        let l = &self.layout;
        let mut roll = None;
        let (attitude, omega, angle) = match (l.attitude, l.angle, self.axis) {
            (Some(a), _, _) => {
                let q = Quat::new(y[a], y[a + 1], y[a + 2], y[a + 3]);
                let o = l.omega;
                let omega = Vec3::new(y[o], y[o + 1], y[o + 2]);
                match (l.roll, self.config.non_rolling_axis) {
                    // Non-rolling axes (V.84): the body is N turned by φ.
                    (Some(r), Some(axis)) => {
                        let turn = Roll::new(axis, y[r], omega);
                        roll = Some(turn);
                        (
                            UnitQuat::new_normalize(turn.body_quaternion(q)),
                            turn.in_body_axes(omega),
                            None,
                        )
                    }
                    _ => (UnitQuat::new_normalize(q), omega, None),
                }
            }
            (None, Some(i), Some(axis)) => {
                let phi = y[i];
                (
                    UnitQuat::from_axis_angle(&Unit::new_unchecked(axis), phi),
                    axis * y[l.omega],
                    Some(phi),
                )
            }
            _ => unreachable!("every layout has an attitude or an angle"),
        };
        let (position, velocity) = match l.translation {
            Some(i) => (
                Vec3::new(y[i], y[i + 1], y[i + 2]),
                Vec3::new(y[i + 3], y[i + 4], y[i + 5]),
            ),
            None => (Vec3::zeros(), Vec3::zeros()),
        };
        Frame {
            rotation: *attitude.to_rotation_matrix().matrix(),
            attitude,
            omega,
            angle,
            position,
            velocity,
            roll,
        }
    }

    fn kinematics<'a>(
        &self,
        t: f64,
        frame: &Frame,
        props: &MassProperties,
        masses: &'a [f64],
    ) -> BodyKinematics<'a> {
        self.kinematics_of(t, frame, props.mass_kg, props.first_moment_kg_m, masses)
    }

    /// The kinematics from the mass and the first moment S about B.
    #[inline]
    fn kinematics_of<'a>(
        &self,
        t: f64,
        frame: &Frame,
        mass_kg: f64,
        first_moment_kg_m: Vec3,
        masses: &'a [f64],
    ) -> BodyKinematics<'a> {
        BodyKinematics {
            t_s: t,
            attitude: frame.attitude,
            rotation: frame.rotation,
            angular_velocity_rad_s: frame.omega,
            angle_rad: frame.angle,
            position_m: frame.position,
            velocity_m_s: frame.velocity,
            mass_kg,
            centre_of_mass_m: if mass_kg > 0.0 {
                first_moment_kg_m / mass_kg
            } else {
                Vec3::zeros()
            },
            element_masses_kg: masses,
        }
    }

    fn masses<'a>(&self, y: &'a [f64]) -> &'a [f64] {
        &y[self.layout.masses..self.layout.len]
    }

    /// Rate q >= 0 of stream `k`, kg/s (zero when stopped).
    fn rate(&self, k: usize, kin: &BodyKinematics<'_>) -> f64 {
        if !self.active[k] {
            return 0.0;
        }
        let tau = kin.t_s - self.started_at_s[k];
        self.config.streams[k].rate.rate_kg_s(tau, kin)
    }

    /// Rate of stream `k` at (t, y), kg/s.
    pub fn stream_rate_kg_s(&self, k: usize, t: f64, y: &[f64]) -> f64 {
        let frame = self.frame(y);
        let masses = self.masses(y);
        let (mass, first_moment) = self.assembly.mass_and_first_moment(masses);
        self.rate(
            k,
            &self.kinematics_of(t, &frame, mass, first_moment, masses),
        )
    }

    fn any_active(&self, e: usize, kind: StreamKind) -> bool {
        self.config
            .streams
            .iter()
            .enumerate()
            .any(|(k, s)| self.active[k] && self.stream_element[k] == e && s.kind == kind)
    }

    fn stop_streams(&mut self, e: usize, kind: StreamKind) {
        for k in 0..self.active.len() {
            if self.stream_element[k] == e && self.config.streams[k].kind == kind {
                self.active[k] = false;
            }
        }
    }

    /// Where B starts, inertial, m (zero unless in free flight).
    fn start_position_m(&self) -> Vec3 {
        match &self.config.support {
            Support::Free { position_m, .. } => *position_m,
            _ => Vec3::zeros(),
        }
    }

    /// Whether the body is still on its launch rail.
    pub fn on_rail(&self) -> bool {
        self.on_rail
    }

    /// Initial state into a slice of length `state_len()`.
    pub(crate) fn initial_slice(&self, y: &mut [f64]) {
        let c = &self.config;
        let l = self.layout;
        if let (
            Some(i),
            Support::Free {
                position_m,
                velocity_m_s,
            },
        ) = (l.translation, &c.support)
        {
            for j in 0..3 {
                y[i + j] = position_m[j];
                y[i + 3 + j] = velocity_m_s[j];
            }
        }
        if let Some(a) = l.attitude {
            let q = c.attitude.quaternion();
            y[a] = q.w;
            y[a + 1] = q.i;
            y[a + 2] = q.j;
            y[a + 3] = q.k;
            // Non-rolling axes start as the body's (φ = 0).
            for j in 0..3 {
                y[l.omega + j] = c.angular_velocity_rad_s[j];
            }
            if let Some(r) = l.roll {
                y[r] = 0.0;
            }
        }
        if let (Some(i), Some(axis)) = (l.angle, self.axis) {
            y[i] = c.angle_rad;
            y[l.omega] = axis.dot(&c.angular_velocity_rad_s);
        }
        for (e, el) in c.elements.iter().enumerate() {
            y[l.masses + e] = el.mass_kg;
        }
    }
}

fn l_mass(layout: &Layout, e: usize) -> usize {
    layout.masses + e
}
