//! The particle of variable mass as a system to integrate: the right-hand
//! side of (8.16)/(8.18), its events, and its diagnostics.
//!
//! State layout (SI): 1-D `[x, v, m, transferred_1..n, (impulse)]`, 3-D
//! `[x, y, z, vx, vy, vz, m, transferred_1..n, (impulse_x, impulse_y,
//! impulse_z)]`, where transferred_k >= 0 is the mass stream k has moved so
//! far (kg) and the impulse ∫ (F + Σ momentum fluxes) dt (N s) is present
//! only when tracked.
//!
//! About a round planet (a 3-D particle with [`Particle::planet`]), the
//! position and velocity are in the planet-centred inertial frame of
//! [`super::planet`]; the forces are evaluated by
//! [`Force::force_about_planet_n`](super::Force::force_about_planet_n), and
//! the system offers the altitude, the downrange distance, the flight-path
//! angle and the osculating orbit of a state (`particle_system/planet.rs`:
//! [`ParticleSystem::altitude_m`] and the methods after it) and publishes
//! them as quantities.

use super::chain::Heap;
use super::kinematics::Kinematics;
use super::particle::{Condition, Particle, Trigger};
use super::planet::Planet;
use super::simulation::EventAction;
use super::stream::{MassStream, RateLaw, StreamKind};
use crate::integrate::{Crossing, DynState, EventSpec, OdeSystem, State};
use crate::math::Vec3;

mod actions;
mod build;
mod heap;
mod impulse;
mod invariants;
mod model;
mod planet;
pub use heap::HEAP_QUANTITIES;
pub use planet::PLANET_QUANTITIES;
mod quantities;

/// What one of the system's events stands for.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Role {
    /// Stream k runs dry (with any separations it triggers).
    StreamEmpty(usize),
    /// Separation j, at its time.
    SeparationAtTime(usize),
    /// Watch w.
    Watch(usize),
    /// Watch w, an `Apogee` or `Impact` about a round planet (r·v, or the
    /// altitude above the sphere): a role of its own, so that the flat
    /// watches' event function is as it was.
    RoundWatch(usize),
}

#[derive(Debug, Clone)]
struct EventEntry {
    name: String,
    role: Role,
    action: EventAction,
}

/// A particle of variable mass ready to integrate (build it with
/// [`Particle::build`]), by [`simulate`](super::simulate), or by
/// [`Solver::solve`](crate::integrate::Solver::solve) between its events
/// after [`Model::prepare`](super::Model::prepare) at the starting (t, y): the end of an
/// exponential burn is a time event predicted from that state.
#[derive(Debug, Clone)]
pub struct ParticleSystem {
    config: Particle,
    /// Number of position components (1 or 3).
    d: usize,
    /// Index of the mass in the state.
    mass: usize,
    /// Index of the first transferred-mass component.
    transferred: usize,
    /// Index of the first impulse component, if tracked.
    impulse: Option<usize>,
    len: usize,
    /// Whether each stream runs now.
    active: Vec<bool>,
    /// When each stream started, s (its law's clock runs from there).
    started_at_s: Vec<f64>,
    events: Vec<EventEntry>,
    /// For each stream, the separations its emptying triggers.
    triggered: Vec<Vec<usize>>,
    /// Separation j starts these streams.
    starts: Vec<Vec<usize>>,
    /// Whether each event has fired in this run (time events fire once).
    fired: Vec<bool>,
    /// For each stream, when its reservoir runs dry if that time is known
    /// in closed form though its law has no end (see
    /// `ParticleSystem::refresh`). s.
    predicted_end_s: Vec<Option<f64>>,
    /// The events' specifications, kept up to date by `refresh` (the
    /// integrator reads them at every step).
    specs: Vec<EventSpec>,
    /// The forces' names ([`Particle::force_labels`]).
    force_labels: Vec<String>,
    /// The factor each force is multiplied by now (1 unless an action
    /// changed it; 0 when off).
    force_factor: Vec<f64>,
    /// Whether some factor is not 1 (the right-hand side then applies them).
    forces_scaled: bool,
    /// The round planet, if any (a copy of the configuration's).
    planet: Option<Planet>,
    /// The starting position in the planet-fixed frame (the launch point
    /// downrange is measured from), m; zero without a planet.
    start_fixed_m: Vec3,
    /// The heap of chain a stream lifts from, if any, with that stream's
    /// index (`particle_system/heap.rs`).
    heap: Option<(Heap, usize)>,
    /// The streams as built, kept once an action has switched one (and put
    /// back at [`Model::start`](crate::model::Model::start)).
    built_streams: Option<Vec<MassStream>>,
    /// For each stream, whether its law (switched to by an action) would
    /// move more than its reservoir holds: it then ends when the reservoir
    /// is empty rather than at the law's own end.
    law_outlasts_reservoir: Vec<bool>,
    /// The mass dropped by actions ([`super::ModelAction::DropMass`]) in
    /// this run, kg: the mass may fall that far below the dry mass
    /// (`particle_system/invariants.rs`).
    action_dropped_kg: f64,
    /// Why a burn shorter than round-off of t could not be applied in
    /// closed form (`particle_system/impulse.rs`), reported by
    /// [`Model::check`] at that event.
    impulse_failure: Option<String>,
    /// The chain's density λ, kg/m, when the system is a chain lifted off
    /// a heap until its first apogee ([`super::ChainHeap`]): the lifted
    /// mass is then λ times the height gained
    /// (`particle_system/invariants.rs`).
    lifted_chain_density_kg_m: Option<f64>,
}

impl ParticleSystem {
    /// The initial time (s) and state as configured.
    pub fn initial(&self) -> (f64, DynState) {
        let c = &self.config;
        let mut y = DynState::zeros(self.len).expect("length checked when built");
        if self.d == 1 {
            y[0] = c.position_m.z;
            y[1] = c.velocity_m_s.z;
        } else {
            for i in 0..3 {
                y[i] = c.position_m[i];
                y[3 + i] = c.velocity_m_s[i];
            }
        }
        y[self.mass] = c.mass_kg;
        (c.start_time_s, y)
    }

    /// The configuration it was built from.
    pub fn config(&self) -> &Particle {
        &self.config
    }

    /// Whether stream `k` runs now.
    pub fn stream_active(&self, k: usize) -> bool {
        self.active[k]
    }

    /// Index of the mass in the state vector.
    pub fn mass_index(&self) -> usize {
        self.mass
    }

    /// Index of the first impulse component in the state, when tracked.
    pub fn impulse_index(&self) -> Option<usize> {
        self.impulse
    }

    /// Time, position, velocity and mass at (t, y).
    #[inline(always)]
    pub fn kinematics(&self, t: f64, y: &DynState) -> Kinematics {
        if self.d == 1 {
            Self::kinematics_in::<1>(t, y)
        } else {
            Self::kinematics_in::<3>(t, y)
        }
    }

    /// [`Self::kinematics`] for D position components (1: on the z axis).
    #[inline(always)]
    fn kinematics_in<const D: usize>(t: f64, y: &DynState) -> Kinematics {
        let s = y.as_slice();
        let (position_m, velocity_m_s) = if D == 1 {
            (Vec3::new(0.0, 0.0, s[0]), Vec3::new(0.0, 0.0, s[1]))
        } else {
            (Vec3::new(s[0], s[1], s[2]), Vec3::new(s[3], s[4], s[5]))
        };
        Kinematics {
            t_s: t,
            position_m,
            velocity_m_s,
            mass_kg: s[2 * D],
        }
    }

    /// Rate q >= 0 of stream `k` at (t, y), kg/s (zero when inactive).
    #[inline]
    pub fn stream_rate_kg_s(&self, k: usize, kin: &Kinematics) -> f64 {
        if !self.active[k] {
            return 0.0;
        }
        self.config.streams[k]
            .rate
            .rate_kg_s(kin.t_s - self.started_at_s[k], kin)
    }

    /// The reactive force of stream `k` in the equation of motion (8.18),
    /// N: −q w for an expelled stream (the thrust, against w), +q w for an
    /// absorbed one.
    pub fn stream_thrust_n(&self, k: usize, kin: &Kinematics) -> Vec3 {
        let s = &self.config.streams[k];
        let qw = s.velocity.relative_m_s(kin) * self.stream_rate_kg_s(k, kin);
        match s.kind {
            StreamKind::Expel => -qw,
            StreamKind::Absorb => qw,
        }
    }

    /// The momentum flux of stream `k` in the momentum theorem (8.14), N:
    /// −q u1 (expelled) or +q u2 (absorbed), u the absolute velocity.
    pub fn stream_momentum_flux_n(&self, k: usize, kin: &Kinematics) -> Vec3 {
        let s = &self.config.streams[k];
        let qu = s.velocity.absolute_m_s(kin) * self.stream_rate_kg_s(k, kin);
        match s.kind {
            StreamKind::Expel => -qu,
            StreamKind::Absorb => qu,
        }
    }

    /// The sum of the external forces F, N.
    #[inline]
    pub fn external_force_n(&self, kin: &Kinematics) -> Vec3 {
        (0..self.config.forces.len()).fold(Vec3::zeros(), |acc, i| acc + self.force_n(i, kin))
    }

    /// Force `i` as it acts now (times its factor), N; about a round planet
    /// by [`Force::force_about_planet_n`](super::Force::force_about_planet_n).
    #[inline]
    pub fn force_n(&self, i: usize, kin: &Kinematics) -> Vec3 {
        let force = &self.config.forces[i];
        let value = || match &self.planet {
            None => force.force_n(kin),
            Some(planet) => force.force_about_planet_n(kin, planet),
        };
        match self.force_factor[i] {
            0.0 => Vec3::zeros(),
            1.0 => value(),
            k => value() * k,
        }
    }

    /// Momentum m v, kg m/s.
    pub fn momentum_kg_m_s(&self, kin: &Kinematics) -> Vec3 {
        kin.velocity_m_s * kin.mass_kg
    }

    /// Kinetic energy ½ m |v|², J.
    pub fn kinetic_energy_j(&self, kin: &Kinematics) -> f64 {
        0.5 * kin.mass_kg * kin.velocity_m_s.norm_squared()
    }

    /// Potential energy of the conservative forces, J; `None` if some force
    /// has no potential.
    pub fn potential_energy_j(&self, kin: &Kinematics) -> Option<f64> {
        self.config
            .forces
            .iter()
            .zip(&self.force_factor)
            .map(|(f, k)| match k {
                0.0 => Some(0.0),
                _ => f.potential_energy_j(kin).map(|u| u * k),
            })
            .sum()
    }

    /// The momentum-balance residual d(m v)/dt − (F + Σ fluxes) of (8.15),
    /// N, with d(m v)/dt = m dv/dt + (dm/dt) v from the right-hand side.
    /// Zero up to round-off when (8.16) holds: it checks the algebra of the
    /// right-hand side against (8.15), not the integration (the tracked
    /// impulse does that).
    pub fn momentum_balance_residual_n(&mut self, t: f64, y: &DynState) -> Vec3 {
        let mut dydt = *y;
        self.rhs(t, y, &mut dydt);
        let kin = self.kinematics(t, y);
        let d = dydt.as_slice();
        let accel = if self.d == 1 {
            Vec3::new(0.0, 0.0, d[1])
        } else {
            Vec3::new(d[3], d[4], d[5])
        };
        let dm = d[self.mass];
        let mut balance = self.external_force_n(&kin);
        for k in 0..self.config.streams.len() {
            balance += self.stream_momentum_flux_n(k, &kin);
        }
        accel * kin.mass_kg + kin.velocity_m_s * dm - balance
    }

    /// Separation j: drops its mass (the velocity is unchanged) and starts
    /// its streams' clocks at t (a stream whose reservoir is already used up
    /// stays stopped).
    fn separate(&mut self, j: usize, t: f64, y: &mut DynState) {
        y[self.mass] -= self.config.separations[j].drop_mass_kg;
        for i in 0..self.starts[j].len() {
            let k = self.starts[j][i];
            let dry = self.config.streams[k]
                .reservoir_kg
                .is_some_and(|r| y[self.transferred + k] >= r);
            if !dry {
                self.active[k] = true;
                self.started_at_s[k] = t;
            }
        }
    }

    /// [`Self::rhs_in`] over a flat Earth, one function per body: kept out
    /// of line so that each body has its own short prologue, rather than
    /// one `rhs` holding all five (measured with callgrind: 1.6
    /// instructions per evaluation fewer for scenario A in 1-D, 6.7 for B
    /// in 3-D with drag).
    #[inline(never)]
    fn rhs_flat<const D: usize, const SCALED: bool>(
        &self,
        t: f64,
        y: &DynState,
        dydt: &mut DynState,
    ) {
        self.rhs_in::<D, SCALED>(t, y, dydt, None);
    }

    /// The right-hand side for D position components (1 or 3): the state
    /// is [position (D), velocity (D), m, transferred (n), impulse (D)?].
    /// `planet` is the round planet (3-D only), or `None` over a flat
    /// Earth; the callers pass it as a constant of each body so that the
    /// flat body has no planet code in it.
    #[inline(always)]
    fn rhs_in<const D: usize, const SCALED: bool>(
        &self,
        t: f64,
        y: &DynState,
        dydt: &mut DynState,
        planet: Option<&Planet>,
    ) {
        let kin = Self::kinematics_in::<D>(t, y);
        let mut force = Vec3::zeros();
        match planet {
            None if SCALED => {
                for (f, &factor) in self.config.forces.iter().zip(&self.force_factor) {
                    if factor != 0.0 {
                        force += f.force_n(&kin) * factor;
                    }
                }
            }
            None => {
                for f in &self.config.forces {
                    force += f.force_n(&kin);
                }
            }
            // Over a round planet a drag sees the altitude above the sphere
            // and the turning air.
            Some(planet) => {
                for (f, &factor) in self.config.forces.iter().zip(&self.force_factor) {
                    if factor != 0.0 {
                        force += f.force_about_planet_n(&kin, planet) * factor;
                    }
                }
            }
        }
        let track = self.impulse.is_some();
        // Σ momentum fluxes (8.14) + F, integrated when the impulse is tracked.
        let mut flux = force;
        let mut dm = 0.0;
        let out = dydt.as_mut_slice();
        let n = self.config.streams.len();
        let rates = &mut out[2 * D + 1..2 * D + 1 + n];
        let streams = self.config.streams.iter().zip(&self.active);
        for ((stream, (&active, &started)), rate) in streams
            .zip(&self.started_at_s)
            .map(|((s, a), t0)| (s, (a, t0)))
            .zip(rates.iter_mut())
        {
            let q = if active {
                stream.rate.rate_kg_s(t - started, &kin)
            } else {
                0.0
            };
            *rate = q;
            if q == 0.0 {
                continue;
            }
            let w = stream.velocity.relative_m_s(&kin);
            let signed_q = match stream.kind {
                StreamKind::Expel => -q,
                StreamKind::Absorb => q,
            };
            force += w * signed_q;
            dm += signed_q;
            if track {
                flux += (kin.velocity_m_s + w) * signed_q;
            }
        }
        let (motion, rest) = out.split_at_mut(2 * D);
        if D == 1 {
            motion[0] = kin.velocity_m_s.z;
            motion[1] = force.z / kin.mass_kg;
        } else {
            for i in 0..3 {
                motion[i] = kin.velocity_m_s[i];
                motion[3 + i] = force[i] / kin.mass_kg;
            }
        }
        rest[0] = dm;
        if track {
            let impulse = &mut rest[1 + n..1 + n + D];
            if D == 1 {
                impulse[0] = flux.z;
            } else {
                impulse.copy_from_slice(flux.as_slice());
            }
        }
    }

    /// When stream `k` ends, if known as a time, s: its law's end on the
    /// stream's clock, or the predicted end of an exponential law.
    fn end_time_s(&self, k: usize) -> Option<f64> {
        if self.law_outlasts_reservoir[k] {
            return None;
        }
        match self.config.streams[k].rate.end_time_s() {
            Some(end) => Some(self.started_at_s[k] + end),
            None => self.predicted_end_s[k],
        }
    }

    /// Brings the predicted ends and the event specifications up to date
    /// with the streams that run now, at (t, y).
    ///
    /// An exponential law q = alpha m (8.37) that is the only stream running
    /// gives dm/dt = −alpha m, so from mass m with a remaining reservoir r it
    /// runs dry after τ = −ln(1 − r/m) / alpha. Its emptying is then a time
    /// event, landed on exactly, rather than a zero of the integrated mass
    /// to locate (which costs a dense output and carries the integration
    /// error into the burnout time). With another stream running, the mass
    /// law is not known in closed form and the emptying stays a state event,
    /// unless that end lies within round-off of t: the burn is then
    /// applied at once (`particle_system/impulse.rs`), the other streams
    /// moving nothing over it.
    fn refresh(&mut self, t: f64, y: &DynState) {
        let running = self.active.iter().filter(|a| **a).count();
        for (k, stream) in self.config.streams.iter().enumerate() {
            self.predicted_end_s[k] = match (&stream.rate, stream.reservoir_kg) {
                (RateLaw::Exponential { alpha_per_s }, Some(reservoir))
                    if self.active[k] && stream.kind == StreamKind::Expel =>
                {
                    let remaining = reservoir - y[self.transferred + k];
                    let m = y[self.mass];
                    (remaining > 0.0 && remaining < m && *alpha_per_s > 0.0)
                        .then(|| t - (-remaining / m).ln_1p() / alpha_per_s)
                        .filter(|&end| running == 1 || impulse::within_round_off(t, end))
                }
                _ => None,
            };
        }
        for i in 0..self.events.len() {
            self.specs[i] = self.entry_spec(&self.events[i]);
        }
    }

    fn entry_spec(&self, entry: &EventEntry) -> EventSpec {
        let terminal = entry.action != EventAction::Record;
        match entry.role {
            // A law that ends by itself ends no later than its reservoir
            // (checked when built): a time event. Otherwise the reservoir
            // running dry is a zero of reservoir - transferred.
            // A stopped stream's end is no stop: its law's end, still ahead
            // when the stream stopped early (an action, or a burn applied
            // at its start, `particle_system/impulse.rs`), would fire its
            // emptying (and a stage's separation) a second time.
            Role::StreamEmpty(k) if !self.active[k] => EventSpec::time(f64::INFINITY, terminal),
            Role::StreamEmpty(k) => match self.end_time_s(k) {
                Some(end) => EventSpec::time(end, terminal),
                None => EventSpec::state(Crossing::Falling, terminal),
            },
            Role::SeparationAtTime(j) => match self.config.separations[j].trigger {
                Trigger::Time(t) => EventSpec::time(t, terminal),
                Trigger::StreamEmpty(_) => unreachable!("time separations only"),
            },
            Role::Watch(w) => match &self.config.watches[w].condition {
                Condition::Time { time_s } => EventSpec::time(*time_s, terminal),
                Condition::Function { crossing, .. } => EventSpec::state(*crossing, terminal),
                Condition::Apogee | Condition::Impact { .. } => {
                    EventSpec::state(Crossing::Falling, terminal)
                }
            },
            Role::RoundWatch(_) => EventSpec::state(Crossing::Falling, terminal),
        }
    }
}

impl OdeSystem for ParticleSystem {
    type State = DynState;

    /// (8.16)/(8.18): m dv/dt = F − Σ_out q w + Σ_in q w; dm/dt = Σ_in q − Σ_out q.
    fn rhs(&mut self, t: f64, y: &DynState, dydt: &mut DynState) {
        // One body per dimension, so that the state's indices are constants,
        // and one for a round planet.
        if self.d == 1 {
            if self.forces_scaled {
                self.rhs_flat::<1, true>(t, y, dydt);
            } else {
                self.rhs_flat::<1, false>(t, y, dydt);
            }
        } else if self.planet.is_some() {
            self.rhs_about_planet(t, y, dydt);
        } else if self.forces_scaled {
            self.rhs_flat::<3, true>(t, y, dydt);
        } else {
            self.rhs_flat::<3, false>(t, y, dydt);
        }
    }

    #[inline]
    fn event_count(&self) -> usize {
        self.events.len()
    }

    #[inline]
    fn event_spec(&self, index: usize) -> EventSpec {
        self.specs[index]
    }

    #[inline]
    fn event_value(&mut self, index: usize, t: f64, y: &DynState) -> f64 {
        let s = y.as_slice();
        match self.events[index].role {
            Role::StreamEmpty(k) => {
                if !self.active[k] {
                    return 1.0;
                }
                let reservoir = self.config.streams[k].reservoir_kg.unwrap_or(f64::INFINITY);
                reservoir - s[self.transferred + k]
            }
            Role::SeparationAtTime(_) => 1.0,
            Role::RoundWatch(w) => self.round_watch_value(w, s),
            Role::Watch(w) => {
                let vertical = if self.d == 1 { 0 } else { 2 };
                match &self.config.watches[w].condition {
                    Condition::Apogee => s[self.d + vertical],
                    Condition::Impact { ground_altitude_m } => s[vertical] - ground_altitude_m,
                    Condition::Time { .. } => 1.0,
                    Condition::Function { function, .. } => function(&self.kinematics(t, y)),
                }
            }
        }
    }
}
