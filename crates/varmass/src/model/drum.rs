//! Example 8.1 of the chapter, a rope unwinding from a drum (theory §6.1), as
//! a configuration of the general models: the drum plus the rope still wound
//! on it is a [`RigidBody`] on a fixed axis (8.59), and the hanging rope is a
//! particle of variable mass (8.16) tied to its rim.
//!
//! # The configuration
//!
//! - The drum: a dry part of moment of inertia I0 about its axis (body z).
//! - The wound rope: a mass element, a thin hoop of radius r about z
//!   ([`InertiaLaw::Ring`]) holding m_w = m (1 − r phi / S), so the body's
//!   inertia is I(phi) = I0 + m r² (1 − r phi / S).
//! - The rope leaves the drum by the stream `rope`: expelled from the wound
//!   rope at the rim, at the rate q = (m / S) r omega ([`BodyRate::Spin`]),
//!   with the rim's own velocity (w = 0, so M^W = 0 of (8.56)). Where on the
//!   rim it leaves does not matter: the drum is symmetric about its axis.
//! - The hanging rope: a particle of mass m_h that absorbs the rope at the
//!   same rate q with its own velocity (w2 = 0 in (8.18)), hangs straight
//!   down and moves with the rim, at r omega downward. Its Meshcherskiy
//!   balance (downward positive) is m_h r omega' = m_h g − T + q w2, with T
//!   the tension at the rim.
//!
//! # The two variants ([`DrumVariant`])
//!
//! - `Exact`: the rope pulls the drum with its tension, I(phi) omega' = r T.
//!   Eliminating T, (I(phi) + m_h r²) omega' = r (m_h g + q w2), that is
//!   (I0 + m r²) omega' = m g r² phi / S (w2 = 0): the erratum of §6.1, which
//!   conserves the mechanical energy (no impact where the rope leaves).
//! - `Chapter`: the chapter's model, in which the moment on the drum is the
//!   hanging rope's **weight** times r: I(phi) omega' = m_h g r.
//!
//! Both run from (phi0, omega0) until the event `unwound` (phi = S / r, the
//! wound rope runs out), which ends the run. State:
//! `phi omega m_wound_rope m_hanging_rope` (rad, rad/s, kg, kg).
//! Assumptions: a thin, inextensible, perfectly flexible rope; the hanging
//! part stays straight and taut; omega >= 0 (the rope does not wind back).
//!
//! # Published quantities ([`DRUM_QUANTITIES`])
//!
//! Computed from the state only when asked ([`Model::evaluate_quantities`],
//! no allocation), SI units, theory (V.25)/(V.26):
//! `kinetic_energy`, `potential_energy`, `energy` (J), `tension` (N, at the
//! rim), `hanging_length` (m), `angular_acceleration` (rad/s2) and
//! `support_force` (N, the axle's vertical reaction without the bare drum's
//! weight, which the model does not know; the wound rope is taken to keep
//! its centre of mass on the axis).

use crate::integrate::{DynState, EventSpec, OdeSystem, State, DYN_CAPACITY};
use crate::math::{Mat3, Vec3};
use crate::model::error::{finite, non_negative, positive};
use crate::model::rigid::{
    AxisLoad, BodyRate, BodyStream, DryPart, InertiaLaw, JetVelocity, MassElement, RigidBody,
    RigidBodySystem, Support,
};
use crate::model::simulation::at_least;
use crate::model::{InvariantViolation, Model, ModelError, ModelEvent, QuantitySpec};

/// Which model of Example 8.1 to run (theory §6.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DrumVariant {
    /// As printed: the moment on the drum is the hanging rope's weight times r.
    Chapter,
    /// The erratum: the moment is the rope's tension times r.
    Exact,
}

/// The rope-off-a-drum problem (all SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrumRope {
    /// Mass m of the whole rope, kg (> 0).
    pub rope_mass_kg: f64,
    /// Length S of the whole rope, m (> 0).
    pub rope_length_m: f64,
    /// Radius r at which the rope is wound, m (> 0).
    pub drum_radius_m: f64,
    /// Moment of inertia I0 of the bare drum about its axis, kg m² (> 0).
    pub drum_inertia_kg_m2: f64,
    /// Initial angle phi0, rad, in [0, S / r): the hanging length is r phi0.
    pub initial_angle_rad: f64,
    /// Initial angular speed omega0, rad/s (>= 0).
    pub initial_rate_rad_s: f64,
    /// Uniform gravity g, m/s² (>= 0).
    pub gravity_m_s2: f64,
    /// Which model.
    pub variant: DrumVariant,
}

impl DrumRope {
    /// The bundled example: a 2 kg, 10 m rope on a drum of radius 0.1 m with
    /// I0 = 3 m r² = 0.06 kg m², from rest with 0.1 m hanging (phi0 = 1 rad),
    /// g = 9.81 m/s².
    pub fn example(variant: DrumVariant) -> Self {
        Self {
            rope_mass_kg: 2.0,
            rope_length_m: 10.0,
            drum_radius_m: 0.1,
            drum_inertia_kg_m2: 0.06,
            initial_angle_rad: 1.0,
            initial_rate_rad_s: 0.0,
            gravity_m_s2: 9.81,
            variant,
        }
    }

    /// The angle S / r at which the rope has unwound, rad.
    pub fn unwound_angle_rad(&self) -> f64 {
        self.rope_length_m / self.drum_radius_m
    }

    fn validate(&self) -> Result<(), ModelError> {
        positive("rope_mass_kg", self.rope_mass_kg)?;
        positive("rope_length_m", self.rope_length_m)?;
        positive("drum_radius_m", self.drum_radius_m)?;
        positive("drum_inertia_kg_m2", self.drum_inertia_kg_m2)?;
        non_negative("initial_rate_rad_s", self.initial_rate_rad_s)?;
        non_negative("gravity_m_s2", self.gravity_m_s2)?;
        finite("initial_angle_rad", self.initial_angle_rad)?;
        let end = self.unwound_angle_rad();
        if !(self.initial_angle_rad >= 0.0 && self.initial_angle_rad < end) {
            return Err(ModelError::OutOfRange {
                parameter: "initial_angle_rad".into(),
                value: self.initial_angle_rad,
                expected: "in [0, rope_length_m / drum_radius_m)",
            });
        }
        Ok(())
    }

    /// The drum and the wound rope as a rigid body on a fixed axis (module
    /// docs), stopping when the wound rope runs out.
    pub fn body(&self) -> RigidBody {
        let (m, s, r, i0) = (
            self.rope_mass_kg,
            self.rope_length_m,
            self.drum_radius_m,
            self.drum_inertia_kg_m2,
        );
        let z = Vec3::z();
        let drum = DryPart {
            mass_kg: 0.0,
            centre_of_mass_m: Vec3::zeros(),
            inertia_kg_m2: Mat3::from_diagonal(&Vec3::new(0.5 * i0, 0.5 * i0, i0)),
        };
        let wound = m * (1.0 - r * self.initial_angle_rad / s);
        RigidBody::new(Support::FixedAxis { axis: z }, drum)
            .angle(self.initial_angle_rad)
            .angular_velocity(z * self.initial_rate_rad_s)
            .element(
                MassElement::new(
                    WOUND,
                    Vec3::zeros(),
                    wound,
                    InertiaLaw::Ring {
                        radius_m: r,
                        axis: z,
                    },
                )
                .capacity(m),
            )
            .stream(BodyStream::expel(
                "rope",
                WOUND,
                BodyRate::Spin {
                    coefficient_kg_per_rad: m * r / s,
                    axis: z,
                },
                JetVelocity::Relative(Vec3::zeros()),
                Vec3::new(r, 0.0, 0.0),
            ))
            .stop_on(EMPTY)
    }

    /// Checks the parameters and builds the system to integrate.
    pub fn build(&self) -> Result<DrumSystem, ModelError> {
        self.validate()?;
        let rigid = self.body().build()?;
        let hanging = rigid.state_len();
        let unwound = (0..rigid.event_count())
            .find(|&i| rigid.event(i).name == EMPTY)
            .expect("the wound rope has an expelled stream");
        Ok(DrumSystem {
            config: *self,
            rigid,
            hanging,
            unwound,
        })
    }
}

const WOUND: &str = "wound_rope";
/// Index of the wound rope's mass in the state (`phi omega m_wound_rope`).
const WOUND_INDEX: usize = 2;

/// What a [`DrumSystem`] publishes ([`Model::quantities`]), in order, with
/// SI units: the mechanical energy and its parts (V.25), the tension at the
/// rim (V.25), the hanging length r phi, the drum's angular acceleration
/// omega' and the axle's support force without the drum's weight (V.26).
/// The rope's total mass is constant (m), so it is not published.
pub const DRUM_QUANTITIES: [(&str, &str); 7] = [
    ("kinetic_energy", "J"),
    ("potential_energy", "J"),
    ("energy", "J"),
    ("tension", "N"),
    ("hanging_length", "m"),
    ("angular_acceleration", "rad/s2"),
    ("support_force", "N"),
];
const EMPTY: &str = "wound_rope empty";

/// The rope-off-a-drum system ready to integrate (build it with
/// [`DrumRope::build`]).
#[derive(Debug, Clone)]
pub struct DrumSystem {
    config: DrumRope,
    rigid: RigidBodySystem,
    /// Index of the hanging rope's mass in the state (after the rigid body's).
    hanging: usize,
    /// The rigid body's event that is `unwound`.
    unwound: usize,
}

impl DrumSystem {
    /// The initial time (s) and state as configured.
    pub fn initial(&self) -> (f64, DynState) {
        let mut y = DynState::zeros(self.hanging + 1).expect("a few components");
        self.rigid
            .initial_slice(&mut y.as_mut_slice()[..self.hanging]);
        let c = &self.config;
        y[self.hanging] = c.rope_mass_kg * c.drum_radius_m * c.initial_angle_rad / c.rope_length_m;
        (0.0, y)
    }

    /// The configuration.
    pub fn config(&self) -> &DrumRope {
        &self.config
    }

    /// The drum and wound rope as a rigid body.
    pub fn body(&self) -> &RigidBodySystem {
        &self.rigid
    }

    /// The load of the hanging rope on the drum's axis, and the rate q at
    /// which it takes rope, kg/s.
    fn load(&self, t: f64, y: &[f64]) -> (AxisLoad, f64) {
        let c = &self.config;
        let r = c.drum_radius_m;
        let q = self.rigid.stream_rate_kg_s(0, t, y);
        let m_h = y[self.hanging];
        // The rope joins the hanging part with its own velocity: w2 = 0.
        let w2 = 0.0;
        let load = match c.variant {
            DrumVariant::Exact => AxisLoad {
                added_inertia_kg_m2: m_h * r * r,
                moment_n_m: r * (m_h * c.gravity_m_s2 + q * w2),
            },
            DrumVariant::Chapter => AxisLoad {
                added_inertia_kg_m2: 0.0,
                moment_n_m: r * m_h * c.gravity_m_s2,
            },
        };
        (load, q)
    }

    /// The angular acceleration omega', rad/s².
    pub fn angular_acceleration_rad_s2(&self, t: f64, y: &DynState) -> f64 {
        let mut out = [0.0; DYN_CAPACITY];
        let (load, _) = self.load(t, y.as_slice());
        self.rigid
            .evaluate(t, y.as_slice(), &mut out[..self.hanging], load);
        out[1]
    }

    /// The tension at the rim from the hanging rope's balance,
    /// T = m_h (g − r omega') + q w2, N, theory (V.25) (in the chapter's
    /// variant, the tension its motion implies, not the weight it applies).
    pub fn tension_n(&self, t: f64, y: &DynState) -> f64 {
        self.tension_at(y, self.angular_acceleration_rad_s2(t, y))
    }

    /// [`tension_n`](Self::tension_n) for a known omega' (w2 = 0).
    fn tension_at(&self, y: &DynState, angular_acceleration_rad_s2: f64) -> f64 {
        let c = &self.config;
        y[self.hanging] * (c.gravity_m_s2 - c.drum_radius_m * angular_acceleration_rad_s2)
    }

    /// The vertical force of the axle's bearings on the drum, upward, N,
    /// **excluding the bare drum's own weight** (the model has no drum mass:
    /// add m_drum g for the whole reaction): theory (V.26),
    /// N = m_w g + T − q r omega, from the momentum balance (8.6) of the drum
    /// and the wound rope, whose centre of mass stays on the fixed axis (so
    /// their momentum is zero), under their weight, the rope's tension T
    /// pulling down at the rim and the thrust −q u1 = +q r omega of the rope
    /// leaving downward at the rim's speed r omega. Equivalently the whole
    /// system's balance: N − m g = dP/dt with P = −m_h r omega, the hanging
    /// rope's momentum (upward positive). The same expression in both
    /// variants, with T the tension the motion implies. Once `unwound` has
    /// stopped the stream, q = 0 and N = T.
    pub fn support_force_n(&self, t: f64, y: &DynState) -> f64 {
        let acceleration = self.angular_acceleration_rad_s2(t, y);
        self.support_force_at(t, y, self.tension_at(y, acceleration))
    }

    /// [`support_force_n`](Self::support_force_n) for a known tension.
    fn support_force_at(&self, t: f64, y: &DynState, tension_n: f64) -> f64 {
        let c = &self.config;
        let q = self.rigid.stream_rate_kg_s(0, t, y.as_slice());
        y[WOUND_INDEX] * c.gravity_m_s2 + tension_n - q * c.drum_radius_m * y[1]
    }

    /// The hanging length, m, from the hanging mass: l = m_h S / m (= r phi),
    /// theory (V.25).
    pub fn hanging_length_m(&self, y: &DynState) -> f64 {
        y[self.hanging] * self.config.rope_length_m / self.config.rope_mass_kg
    }

    /// Mechanical energy, J, theory (V.25): the drum and wound rope's
    /// ½ I(phi) omega², the hanging rope's ½ m_h (r omega)², and its
    /// potential −½ m_h g l (its centre hangs l/2 below the axis's level,
    /// where the potential is 0).
    pub fn energy_j(&self, y: &DynState) -> f64 {
        self.kinetic_energy_j(y) + self.potential_energy_j(y)
    }

    /// The kinetic part of [`energy_j`](Self::energy_j), J.
    pub fn kinetic_energy_j(&self, y: &DynState) -> f64 {
        let rim = self.config.drum_radius_m * y[1];
        self.rigid.rotational_kinetic_energy_j(y.as_slice()) + 0.5 * y[self.hanging] * rim * rim
    }

    /// The rope's invariants ([`Model::check`]), to 1e-6 of the rope's mass
    /// and length: the wound and the hanging rope are each in [0, m] and
    /// together m (q takes from one what it gives the other, which every
    /// Runge–Kutta step conserves to round-off), and the rope unwound, r
    /// phi, is no longer than the rope, S; while the rope still leaves the
    /// drum it is the hanging length l = m_h S / m (V.25), since m_h' =
    /// (m r / S) phi' with omega >= 0.
    fn check_rope(&self, y: &DynState) -> Result<(), InvariantViolation> {
        let c = &self.config;
        let (m, s) = (c.rope_mass_kg, c.rope_length_m);
        let (wound, hanging) = (y[WOUND_INDEX], y[self.hanging]);
        let tolerance_kg = 1e-6 * m;
        let in_rope = |x: f64| at_least(x, 0.0, tolerance_kg) && at_least(m, x, tolerance_kg);
        if !in_rope(wound) || !in_rope(hanging) || (wound + hanging - m).abs() > tolerance_kg {
            return Err(InvariantViolation::new(
                "0 <= m_wound_rope, m_hanging_rope <= rope_mass = their sum",
                format!(
                    "m_wound_rope = {wound} kg, m_hanging_rope = {hanging} kg, rope_mass {m} kg"
                ),
            ));
        }
        let unwound_m = c.drum_radius_m * y[0];
        let length_m = self.hanging_length_m(y);
        let running = self.rigid.stream_active(0);
        if !at_least(s, unwound_m, 1e-6 * s) || (running && (unwound_m - length_m).abs() > 1e-6 * s)
        {
            return Err(InvariantViolation::new(
                "drum_radius phi = hanging length <= rope_length",
                format!(
                    "drum_radius phi = {unwound_m} m, hanging length {length_m} m, rope_length {s} m"
                ),
            ));
        }
        Ok(())
    }

    /// The potential part of [`energy_j`](Self::energy_j), J.
    pub fn potential_energy_j(&self, y: &DynState) -> f64 {
        -0.5 * y[self.hanging] * self.config.gravity_m_s2 * self.hanging_length_m(y)
    }
}

impl OdeSystem for DrumSystem {
    type State = DynState;

    fn rhs(&mut self, t: f64, y: &DynState, dydt: &mut DynState) {
        let (load, q) = self.load(t, y.as_slice());
        let out = dydt.as_mut_slice();
        self.rigid
            .evaluate(t, y.as_slice(), &mut out[..self.hanging], load);
        out[self.hanging] = q;
    }

    fn event_count(&self) -> usize {
        self.rigid.event_count()
    }

    fn event_spec(&self, index: usize) -> EventSpec {
        self.rigid.event_spec(index)
    }

    fn event_value(&mut self, index: usize, t: f64, y: &DynState) -> f64 {
        self.rigid.event_value_slice(index, t, y.as_slice())
    }
}

impl Model for DrumSystem {
    fn start(&mut self) -> (f64, DynState) {
        self.rigid.start();
        self.initial()
    }

    fn event(&self, index: usize) -> ModelEvent<'_> {
        let event = self.rigid.event(index);
        if index == self.unwound {
            ModelEvent {
                name: "unwound",
                ..event
            }
        } else {
            event
        }
    }

    fn fired(&mut self, index: usize, t: f64, y: &mut DynState) {
        // The rigid body's change touches only its own components (the
        // wound rope's mass), and notes the event as fired.
        self.rigid.fired(index, t, y);
    }

    /// The rigid body's: `unwound` is due at the start when the rope is
    /// all unwound there (an initial angle within round-off of S / r).
    fn pending(&self, t: f64, y: &DynState) -> Option<usize> {
        self.rigid.pending(t, y)
    }

    /// The rope's invariants (`DrumSystem::check_rope`).
    fn check(&self, _t: f64, y: &DynState) -> Result<(), InvariantViolation> {
        self.check_rope(y)
    }

    fn state_names(&self) -> Vec<String> {
        let mut names = self.rigid.state_names();
        names.push("m_hanging_rope".into());
        names
    }

    fn quantities(&self) -> Vec<QuantitySpec> {
        DRUM_QUANTITIES
            .iter()
            .map(|(name, unit)| QuantitySpec::new(*name, *unit))
            .collect()
    }

    /// [`DRUM_QUANTITIES`] at (t, y), without allocating: omega' once, the
    /// rest from it.
    fn evaluate_quantities(&mut self, t: f64, y: &DynState, out: &mut [f64]) {
        let kinetic = self.kinetic_energy_j(y);
        let potential = self.potential_energy_j(y);
        let acceleration = self.angular_acceleration_rad_s2(t, y);
        let tension = self.tension_at(y, acceleration);
        let values = [
            kinetic,
            potential,
            kinetic + potential,
            tension,
            self.hanging_length_m(y),
            acceleration,
            self.support_force_at(t, y, tension),
        ];
        for (slot, value) in out.iter_mut().zip(values) {
            *slot = value;
        }
    }
}
