//! The configuration of a rigid body of variable mass, its builder, and the
//! checks made when it is built into a [`RigidBodySystem`] (`body/validate.rs`).

use std::fmt;
use std::sync::Arc;

use super::inertia::{DryPart, MassElement};
use super::kinematics::BodyKinematics;
use super::load::BodyLoad;
use super::rail::Rail;
use super::report::BodyReport;
use super::stream::{BodyRate, BodyStream};
use super::system::RigidBodySystem;
use crate::integrate::Crossing;
use crate::math::{UnitQuat, Vec3};
use crate::model::error::ModelError;
use crate::model::force::unique_labels;
use crate::model::Force;

mod instant_burn;
mod validate;

/// How the body is held (module docs, "Supports").
#[derive(Debug, Clone, PartialEq)]
pub enum Support {
    /// About a fixed point O, the origin of body axes: (8.50)–(8.57).
    /// State `qw qx qy qz omega_x omega_y omega_z m_<element>...`.
    FixedPoint,
    /// About a fixed axis through the origin of body axes along the body axis
    /// `axis`, in bearings: (8.59). The inertial frame is the body frame at
    /// angle 0. State `phi omega m_<element>...` (angle and rate about the axis).
    FixedAxis {
        /// Axis direction in body axes (normalised when built).
        axis: Vec3,
    },
    /// Free flight: the origin B of body axes moves. State `x y z vx vy vz`
    /// (B's inertial position and velocity), then as [`Support::FixedPoint`].
    Free {
        /// Initial inertial position of B, m.
        position_m: Vec3,
        /// Initial inertial velocity of B, m/s.
        velocity_m_s: Vec3,
    },
}

/// Where the mass that changes is taken to leave or enter (theory §5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MassModel {
    /// The chapter's model: each stream's mass leaves (enters) where it is
    /// lost (gained), so the (dI/dt) ω terms cancel and (8.57) holds exactly,
    /// with M^W = Σ s q p × w (8.56).
    #[default]
    Chapter,
    /// Mass is lost from an element but leaves at the stream's point p (a
    /// nozzle exit), flowing steadily through the body in between: the
    /// balance gains −(dI/dt) ω, the flux term −mdot_out p × (ω × p)
    /// (Thomson's jet damping) and the internal flow's Coriolis terms (module
    /// docs).
    ExitPoint,
}

/// A couple on the body as a closure of its kinematics; body axes, N m.
pub type MomentFunction = Arc<dyn Fn(&BodyKinematics<'_>) -> Vec3 + Send + Sync>;

/// An external couple (a moment that is the same about every point).
#[derive(Clone)]
#[non_exhaustive]
pub enum Moment {
    /// Constant in body axes, N m.
    Body(Vec3),
    /// Constant in the inertial frame, N m.
    Inertial(Vec3),
    /// Any couple of the kinematics, body axes, N m.
    Custom(MomentFunction),
}

impl fmt::Debug for Moment {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Body(m) => write!(f, "Body({m:?})"),
            Self::Inertial(m) => write!(f, "Inertial({m:?})"),
            Self::Custom(_) => write!(f, "Custom(..)"),
        }
    }
}

impl Moment {
    /// The couple in body axes, N m.
    #[inline]
    pub fn body_n_m(&self, k: &BodyKinematics<'_>) -> Vec3 {
        match self {
            Self::Body(m) => *m,
            Self::Inertial(m) => k.rotation.transpose() * m,
            Self::Custom(f) => f(k),
        }
    }
}

/// A condition to watch for.
#[derive(Clone)]
#[non_exhaustive]
pub enum BodyCondition {
    /// A time, s.
    Time {
        /// The time, s.
        time_s: f64,
    },
    /// A zero of a function of the kinematics, crossed in the given direction.
    Function {
        /// The function.
        function: Arc<dyn Fn(&BodyKinematics<'_>) -> f64 + Send + Sync>,
        /// The direction.
        crossing: Crossing,
    },
    /// A zero of a function of the time and the body's own state vector
    /// (in [`state_names`](crate::model::Model::state_names) order),
    /// crossed in the given direction: the same as
    /// [`Function`](Self::Function) when the kinematics are not needed, and
    /// cheaper (no frame, masses or centre of mass are built to check it
    /// after each step).
    State {
        /// The function of (t, s; the state).
        function: StateFunction,
        /// The direction.
        crossing: Crossing,
    },
}

impl fmt::Debug for BodyCondition {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Time { time_s } => write!(f, "Time({time_s} s)"),
            Self::Function { crossing, .. } => write!(f, "Function({crossing:?})"),
            Self::State { crossing, .. } => write!(f, "State({crossing:?})"),
        }
    }
}

/// A function of the time (s) and a body's state vector.
pub type StateFunction = Arc<dyn Fn(f64, &[f64]) -> f64 + Send + Sync>;

/// A named condition; it ends the run if `stop`, else it is recorded.
#[derive(Debug, Clone)]
pub struct BodyWatch {
    /// Event name.
    pub name: String,
    /// The condition.
    pub condition: BodyCondition,
    /// Whether it ends the run.
    pub stop: bool,
}

/// The configuration of a rigid body of variable mass.
///
/// Events of the built system: `<element> empty` (an element that expelled
/// streams draw from runs dry: they stop), `<element> full` (an element that
/// absorbed streams feed reaches its capacity: they stop), `<stream> end` (a
/// law that ends by itself at a known time), and the watches. All but the
/// watches restart the integration; any of them ends the run if named in
/// `stop_on`.
#[derive(Debug, Clone)]
pub struct RigidBody {
    /// How it is held.
    pub support: Support,
    /// Where changing mass leaves and enters.
    pub mass_model: MassModel,
    /// Initial time, s.
    pub start_time_s: f64,
    /// Initial attitude, body axes to inertial (ignored on a fixed axis).
    pub attitude: UnitQuat,
    /// Initial angle about the axis, rad (fixed axis only).
    pub angle_rad: f64,
    /// Initial angular velocity in body axes, rad/s (on a fixed axis it must
    /// lie along the axis).
    pub angular_velocity_rad_s: Vec3,
    /// The part whose mass does not change.
    pub dry: DryPart,
    /// The parts whose mass changes.
    pub elements: Vec<MassElement>,
    /// The streams that change them.
    pub streams: Vec<BodyStream>,
    /// External forces, applied at the centre of mass (the particle's forces,
    /// seeing the centre of mass as a particle).
    pub forces: Vec<Force>,
    /// Names of the forces, in order (an empty or missing one: named by its
    /// kind, see [`force_labels`](Self::force_labels)); for the quantities
    /// `force_<name>` and the action [`ModelAction::SetForceFactor`](crate::model::ModelAction::SetForceFactor).
    pub force_names: Vec<String>,
    /// External couples.
    pub moments: Vec<Moment>,
    /// Names of the couples, in order (an empty or missing one: `moment`,
    /// `moment_2`, ...), for the quantities `moment_<name>` and
    /// [`ModelAction::SetForceFactor`](crate::model::ModelAction::SetForceFactor).
    pub moment_names: Vec<String>,
    /// Loads of the kinematics (a force at the centre of mass in body axes
    /// and a moment about it, [`BodyLoad`]), e.g. aerodynamics.
    pub loads: Vec<BodyLoad>,
    /// Names of the loads, in order (an empty or missing one: `load`,
    /// `load_2`, ...), for
    /// [`ModelAction::SetForceFactor`](crate::model::ModelAction::SetForceFactor).
    pub load_names: Vec<String>,
    /// Forces, couples and loads, by name, that start switched off (factor 0; an
    /// action turns them on).
    pub forces_off: Vec<String>,
    /// Conditions to record or stop at.
    pub watches: Vec<BodyWatch>,
    /// Events that end the run.
    pub stop_on: Vec<String>,
    /// A launch rail (free flight only).
    pub rail: Option<Rail>,
    /// Quantities of the kinematics published after the body's own.
    pub reports: Vec<BodyReport>,
    /// A body axis (unit once built) about which the attitude is integrated
    /// as non-rolling axes and a roll angle (theory (V.84)); `None`: the
    /// attitude of body axes. Free flight and a fixed point only.
    pub non_rolling_axis: Option<Vec3>,
}

impl RigidBody {
    /// A body with a dry part and nothing else, at rest, attitude identity.
    pub fn new(support: Support, dry: DryPart) -> Self {
        Self {
            support,
            mass_model: MassModel::Chapter,
            start_time_s: 0.0,
            attitude: UnitQuat::identity(),
            angle_rad: 0.0,
            angular_velocity_rad_s: Vec3::zeros(),
            dry,
            elements: Vec::new(),
            streams: Vec::new(),
            forces: Vec::new(),
            force_names: Vec::new(),
            moments: Vec::new(),
            moment_names: Vec::new(),
            loads: Vec::new(),
            load_names: Vec::new(),
            forces_off: Vec::new(),
            watches: Vec::new(),
            stop_on: Vec::new(),
            rail: None,
            reports: Vec::new(),
            non_rolling_axis: None,
        }
    }

    /// Sets the mass model.
    pub fn mass_model(mut self, model: MassModel) -> Self {
        self.mass_model = model;
        self
    }

    /// Sets the initial attitude.
    pub fn attitude(mut self, attitude: UnitQuat) -> Self {
        self.attitude = attitude;
        self
    }

    /// Integrates the attitude in non-rolling axes about the body axis
    /// `axis` (theory (V.84)): the state holds the attitude of axes that
    /// share the body's `axis` but do not turn about it, the angular
    /// velocity in them, and the roll angle of the body about `axis`. The
    /// same motion as with body axes (an exact change of variables, for
    /// any body); for a body whose mass, streams and loads are symmetric
    /// about `axis` (a finned rocket spinning on its axis) the spin no
    /// longer turns the state's components, and the integrator takes
    /// longer steps. Free flight and a fixed point only.
    pub fn non_rolling(mut self, axis: Vec3) -> Self {
        self.non_rolling_axis = Some(axis);
        self
    }

    /// Sets the initial angle about a fixed axis, rad.
    pub fn angle(mut self, rad: f64) -> Self {
        self.angle_rad = rad;
        self
    }

    /// Sets the initial angular velocity, body axes, rad/s.
    pub fn angular_velocity(mut self, rad_s: Vec3) -> Self {
        self.angular_velocity_rad_s = rad_s;
        self
    }

    /// Adds a mass element.
    pub fn element(mut self, element: MassElement) -> Self {
        self.elements.push(element);
        self
    }

    /// Adds a stream.
    pub fn stream(mut self, stream: BodyStream) -> Self {
        self.streams.push(stream);
        self
    }

    /// Adds a force.
    pub fn force(mut self, force: Force) -> Self {
        self.forces.push(force);
        self
    }

    /// Adds a force under a name (for its quantity and for actions).
    pub fn named_force(mut self, name: &str, force: Force) -> Self {
        self.force_names.resize(self.forces.len(), String::new());
        self.force_names.push(name.to_string());
        self.forces.push(force);
        self
    }

    /// Adds a couple.
    pub fn moment(mut self, moment: Moment) -> Self {
        self.moments.push(moment);
        self
    }

    /// Adds a couple under a name (for its quantity and for actions).
    pub fn named_moment(mut self, name: &str, moment: Moment) -> Self {
        self.moment_names.resize(self.moments.len(), String::new());
        self.moment_names.push(name.to_string());
        self.moments.push(moment);
        self
    }

    /// Publishes a report's quantities after the body's own.
    pub fn report(mut self, report: BodyReport) -> Self {
        self.reports.push(report);
        self
    }

    /// Adds a load under a name (for actions; see [`BodyLoad`]).
    pub fn named_load(mut self, name: &str, load: BodyLoad) -> Self {
        self.load_names.resize(self.loads.len(), String::new());
        self.load_names.push(name.to_string());
        self.loads.push(load);
        self
    }

    /// Starts the force or couple of that name switched off (an action
    /// turns it on).
    pub fn force_off(mut self, name: &str) -> Self {
        self.forces_off.push(name.to_string());
        self
    }

    /// The forces' names: given ones, else by kind (`gravity`, `drag`,
    /// `force`), numbered from the second of a name on (`drag_2`).
    pub fn force_labels(&self) -> Vec<String> {
        unique_labels(&self.force_names, self.forces.iter().map(|f| f.kind_name()))
    }

    /// The couples' names: given ones, else `moment`, `moment_2`, ...
    pub fn moment_labels(&self) -> Vec<String> {
        unique_labels(&self.moment_names, self.moments.iter().map(|_| "moment"))
    }

    /// The loads' names: given ones, else `load`, `load_2`, ...
    pub fn load_labels(&self) -> Vec<String> {
        unique_labels(&self.load_names, self.loads.iter().map(|_| "load"))
    }

    /// Adds a watched condition.
    pub fn watch(mut self, watch: BodyWatch) -> Self {
        self.watches.push(watch);
        self
    }

    /// Ends the run at the event of that name.
    pub fn stop_on(mut self, event: &str) -> Self {
        self.stop_on.push(event.to_string());
        self
    }

    /// Starts the body on a launch rail (free flight only; see [`Rail`]).
    pub fn rail(mut self, rail: Rail) -> Self {
        self.rail = Some(rail);
        self
    }

    /// Checks the configuration and builds the system to integrate.
    pub fn build(mut self) -> Result<RigidBodySystem, ModelError> {
        self.validate()?;
        self.normalise();
        RigidBodySystem::new(self)
    }

    /// The index of the element called `name`.
    pub(crate) fn element_index(&self, name: &str) -> Option<usize> {
        self.elements.iter().position(|e| e.name == name)
    }

    /// Unit axis of a fixed-axis support.
    pub(crate) fn axis(&self) -> Option<Vec3> {
        match &self.support {
            Support::FixedAxis { axis } => Some(*axis),
            _ => None,
        }
    }

    fn normalise(&mut self) {
        if let Support::FixedAxis { axis } = &mut self.support {
            *axis /= axis.norm();
        }
        if let Some(axis) = &mut self.non_rolling_axis {
            *axis /= axis.norm();
        }
        if let Some(rail) = &mut self.rail {
            rail.direction /= rail.direction.norm();
        }
        for s in &mut self.streams {
            if let BodyRate::Spin { axis, .. } = &mut s.rate {
                *axis /= axis.norm();
            }
        }
    }
}
