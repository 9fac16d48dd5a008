//! The right-hand side of the rigid body of variable mass: the balance laws
//! of the module docs of [`super`] ((8.50)–(8.59)), with the exit-point
//! model's jet damping and internal flow, the launch rail (V.28) and the
//! held attitude (V.29).
//!
//! The inertia about B and its rate are assembled only where the equations
//! use them (the rotation about a free, fixed-point or fixed-axis support):
//! on the rail and with the attitude held ω' = 0, and the translation needs
//! the mass and the first moment alone. Each element's inertia law is
//! evaluated once per right-hand side, for its value and its derivative.
//! An element whose mass the phase does not change takes its inertia term
//! from the phase's start (`Assembly::known_inertia`), and a phase in which
//! no stream runs keeps its mass properties and the Cholesky factor of its
//! inertia about the centre of mass (`StillMass`): the same numbers, bit
//! for bit, without the laws and the factorisation at every call.
//!
//! With non-rolling axes (V.84) the balance is the same, in body axes from
//! the body's attitude and ω (`Frame`); only the attitude's and ω's rates
//! are then written for the state's non-rolling axes, with the roll's.

use super::{AxisLoad, RigidBodySystem};
use crate::math::{Mat3, Quat, Vec3};
use crate::model::rigid::body::MassModel;
use crate::model::rigid::inertia::MassProperties;

/// How the balance takes the launch rail.
#[derive(Debug, Clone, Copy, PartialEq)]
enum RailView {
    /// As it acts now: held at rest before the lift-off, then the part of
    /// the free acceleration along it (V.28).
    AsIs,
    /// Not at all: the free acceleration (the lift-off's event function).
    Unconstrained,
}

impl RigidBodySystem {
    /// The right-hand side into `out` (the first `state_len()` components of
    /// `y`), with an extra load on a fixed axis; returns the mass properties
    /// with their rates. No allocation.
    pub(crate) fn evaluate(
        &self,
        t: f64,
        y: &[f64],
        out: &mut [f64],
        load: AxisLoad,
    ) -> MassProperties {
        self.balance(t, y, out, load, true)
    }

    /// On the rail, B's acceleration as if nothing held it (no rail, no
    /// hold), inertial, m/s²: the lift-off event's function (V.28). No
    /// allocation.
    pub(super) fn unconstrained_acceleration_m_s2(&self, t: f64, y: &[f64]) -> Vec3 {
        let mut out = [0.0; crate::integrate::DYN_CAPACITY];
        let l = self.layout;
        self.balance_with(
            t,
            y,
            &mut out[..l.len],
            AxisLoad::default(),
            false,
            RailView::Unconstrained,
        );
        match l.translation {
            Some(i) => Vec3::new(out[i + 3], out[i + 4], out[i + 5]),
            None => Vec3::zeros(),
        }
    }

    /// [`evaluate`](Self::evaluate); with `full` false the inertia and its
    /// rate are left zero in the returned properties where the equations do
    /// not use them (the integrator's right-hand side).
    #[inline(always)]
    pub(super) fn balance(
        &self,
        t: f64,
        y: &[f64],
        out: &mut [f64],
        load: AxisLoad,
        full: bool,
    ) -> MassProperties {
        self.balance_with(t, y, out, load, full, RailView::AsIs)
    }

    /// [`balance`](Self::balance), with the rail's constraint as `view` says.
    #[inline(always)]
    fn balance_with(
        &self,
        t: f64,
        y: &[f64],
        out: &mut [f64],
        load: AxisLoad,
        full: bool,
        view: RailView,
    ) -> MassProperties {
        let l = &self.layout;
        let frame = self.frame(y);
        let masses = self.masses(y);
        // A phase in which nothing flows keeps its mass properties (`still`).
        let flowing = self.active.contains(&true);
        let still = self.still.as_ref().and_then(|s| s.at(masses, flowing));
        let (mass, s_vec) = match still {
            Some(s) => (s.properties().mass_kg, s.properties().first_moment_kg_m),
            None => self.assembly.mass_and_first_moment(masses),
        };
        let kin = self.kinematics_of(t, &frame, mass, s_vec, masses);
        let omega = frame.omega;
        let rotation = frame.rotation;
        let v = rotation.transpose() * frame.velocity;
        let exit = self.config.mass_model == MassModel::ExitPoint;
        let (mut thrust, mut moment_w) = (Vec3::zeros(), Vec3::zeros());
        // Exit-point model: Σ s q p × (ω × p), and the internal flow's
        // momentum J = Σ s q (c_e − p) and angular momentum L = Σ s q p × c_e.
        let mut jet_damping = Vec3::zeros();
        let (mut flow_momentum, mut flow_angular) = (Vec3::zeros(), Vec3::zeros());
        out[l.masses..l.len].fill(0.0);
        for (k, s) in self.config.streams.iter().enumerate() {
            let q = self.rate(k, &kin);
            if q == 0.0 {
                continue;
            }
            let sq = s.sign() * q;
            let e = self.stream_element[k];
            out[l.masses + e] += sq;
            let point = &s.point_m;
            let w = s.velocity.relative_m_s(point, &kin);
            thrust += w * sq;
            moment_w += point.cross(&w) * sq;
            if exit {
                let centre = &self.config.elements[e].centre_m;
                jet_damping += point.cross(&omega.cross(point)) * sq;
                flow_momentum += (centre - point) * sq;
                flow_angular += point.cross(centre) * sq;
            }
        }
        let rates = &out[l.masses..l.len];
        // Translation only: on the rail (V.28) or with the attitude held
        // (V.29), ω' = 0 and the inertia plays no part.
        let translation_only = l.translation.is_some()
            && ((self.config.rail.is_some() && self.on_rail) || self.attitude_held);
        let (inertia, inertia_rate) = if full || !translation_only {
            match still {
                Some(s) => (s.properties().inertia_kg_m2, Mat3::zeros()),
                None => self
                    .assembly
                    .inertia_and_rate(masses, rates, &self.known_inertia),
            }
        } else {
            (Mat3::zeros(), Mat3::zeros())
        };
        let (mass_rate, first_moment_rate) = self.assembly.mass_rates(rates);
        let p = MassProperties {
            mass_kg: mass,
            first_moment_kg_m: s_vec,
            inertia_kg_m2: inertia,
            mass_rate_kg_s: mass_rate,
            first_moment_rate_kg_m_s: first_moment_rate,
            inertia_rate_kg_m2_s: inertia_rate,
        };
        let centre_model = kin.centre_of_mass();
        let (force_factor, moment_factor) = self.factor.split_at(self.config.forces.len());
        let mut force = Vec3::zeros();
        for (f, &factor) in self.config.forces.iter().zip(force_factor) {
            if factor != 0.0 {
                force += f.force_n(&centre_model) * factor;
            }
        }
        let mut force_b = rotation.transpose() * force;
        let (moment_factor, load_factor) = moment_factor.split_at(self.config.moments.len());
        let mut moment = Vec3::zeros();
        for (m, &factor) in self.config.moments.iter().zip(moment_factor) {
            if factor != 0.0 {
                moment += m.body_n_m(&kin) * factor;
            }
        }
        // Loads (V.60): a force at the centre of mass and a moment about it.
        for (load, &factor) in self.config.loads.iter().zip(load_factor) {
            if factor != 0.0 {
                let (f, m) = load.body_n(&kin);
                force_b += f * factor;
                moment += m * factor;
            }
        }
        // Angular balance about B, less S × v' (module docs).
        let angular = || {
            let mut moment = moment;
            if mass > 0.0 {
                moment += s_vec.cross(&force_b) / mass;
            }
            let mut g = moment + moment_w
                - omega.cross(&(s_vec.cross(&v) + inertia * omega))
                - v.cross(&omega.cross(&s_vec));
            if exit {
                g += jet_damping - inertia_rate * omega - omega.cross(&flow_angular);
            }
            g
        };
        let solve = |m: Mat3, b: Vec3| {
            m.cholesky()
                .map(|c| c.solve(&b))
                .unwrap_or_else(|| Vec3::repeat(f64::NAN))
        };
        match (l.translation, self.axis) {
            (Some(i), _) => {
                let mut f = force_b + thrust - omega.cross(&(v * mass + omega.cross(&s_vec)));
                if exit {
                    f -= omega.cross(&flow_momentum) * 2.0;
                }
                let (omega_dot, accel) = match (&self.config.rail, self.on_rail) {
                    // On the rail ω = 0: B's free acceleration is f / m,
                    // of which the rail lets the part along it act, and
                    // none while it holds the body at rest before the lift-off
                    // (V.28).
                    (Some(rail), true) => (
                        Vec3::zeros(),
                        match view {
                            RailView::Unconstrained => rotation * (f / mass),
                            RailView::AsIs if self.held_on_rail => Vec3::zeros(),
                            RailView::AsIs => {
                                rail.acceleration_m_s2(&(rotation * (f / mass)), &frame.velocity)
                            }
                        },
                    ),
                    // Attitude held (V.29): ω = 0, B moves as a particle.
                    _ if self.attitude_held => (Vec3::zeros(), rotation * (f / mass)),
                    _ => {
                        let b = angular() - s_vec.cross(&f) / mass;
                        let omega_dot = match still {
                            Some(s) => s.solve(b),
                            None => solve(p.inertia_about_centre_of_mass_kg_m2(), b),
                        };
                        let v_dot = (f - omega_dot.cross(&s_vec)) / mass;
                        (omega_dot, rotation * (v_dot + omega.cross(&v)))
                    }
                };
                for j in 0..3 {
                    out[i + j] = frame.velocity[j];
                    out[i + 3 + j] = accel[j];
                    out[l.omega + j] = omega_dot[j];
                }
            }
            (None, Some(axis)) => {
                let axial = axis.dot(&(inertia * axis)) + load.added_inertia_kg_m2;
                out[l.omega] = (axis.dot(&angular()) + load.moment_n_m) / axial;
            }
            (None, None) => {
                let omega_dot = solve(inertia, angular());
                for j in 0..3 {
                    out[l.omega + j] = omega_dot[j];
                }
            }
        }
        // Non-rolling axes (V.84): ω̇_N from the body's ω′, the axes turn
        // at Ω = ω_N − p a, and φ̇ = p.
        let turning = match (&frame.roll, l.roll) {
            (Some(roll), Some(r)) => {
                let o = l.omega;
                let rate = roll.state_rate(Vec3::new(out[o], out[o + 1], out[o + 2]));
                for j in 0..3 {
                    out[o + j] = rate[j];
                }
                out[r] = roll.spin_rad_s();
                roll.axes_rate_rad_s()
            }
            _ => omega,
        };
        if let Some(a) = l.attitude {
            let q = Quat::new(y[a], y[a + 1], y[a + 2], y[a + 3]);
            let q_dot = q * Quat::from_imag(turning) * 0.5;
            out[a] = q_dot.w;
            out[a + 1] = q_dot.i;
            out[a + 2] = q_dot.j;
            out[a + 3] = q_dot.k;
        }
        if let Some(i) = l.angle {
            out[i] = y[l.omega];
        }
        p
    }
}

#[cfg(test)]
mod tests {
    use crate::integrate::{DynState, OdeSystem, State};
    use crate::math::Vec3;
    use crate::model::rigid::{DryPart, InertiaLaw, MassElement, RigidBody, Support};
    use crate::model::Model;

    /// A tumbling free body with an off-axis element that nothing drains.
    fn body() -> super::RigidBodySystem {
        RigidBody::new(
            Support::Free {
                position_m: Vec3::new(1.0, 2.0, 3.0),
                velocity_m_s: Vec3::new(10.0, -4.0, 30.0),
            },
            DryPart::principal(10.0, Vec3::new(2.0, 2.2, 0.4)),
        )
        .element(MassElement::new(
            "payload",
            Vec3::new(0.05, -0.02, 0.7),
            1.5,
            InertiaLaw::SolidCylinder {
                radius_m: 0.05,
                length_m: 0.3,
                axis: Vec3::new(0.0, 0.0, 1.0),
            },
        ))
        .angular_velocity(Vec3::new(0.3, -1.2, 20.0))
        .build()
        .unwrap()
    }

    #[test]
    fn a_phase_without_flow_keeps_the_balances_numbers_bit_for_bit() {
        let mut system = body();
        let (t, y) = system.start();
        let mut plain = y;
        system.rhs(t, &y, &mut plain);
        system.prepare(t, &y);
        assert!(system.still.is_some());
        let mut still = y;
        system.rhs(t, &y, &mut still);
        assert_eq!(still.as_slice(), plain.as_slice());
        // At other masses (a state the phase cannot reach) it is not taken.
        let mut moved: DynState = y;
        let last = moved.as_slice().len() - 1;
        moved.as_mut_slice()[last] = 1.0;
        let mut with_still = y;
        system.rhs(t, &moved, &mut with_still);
        system.still = None;
        let mut without = y;
        system.rhs(t, &moved, &mut without);
        assert_eq!(with_still.as_slice(), without.as_slice());
        assert_ne!(with_still.as_slice(), still.as_slice());
    }
}
