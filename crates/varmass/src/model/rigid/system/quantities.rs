//! What a [`RigidBodySystem`] publishes ([`Model::quantities`](crate::model::Model::quantities)).
//!
//! Quantities, SI units, in this order (vectors in body axes unless said
//! otherwise; I the inertia tensor about the body origin B, which is the
//! fixed point on a fixed point and a point of the axis on a fixed axis):
//! - `m` (kg): the total mass, the dry mass plus the elements' m_n of (8.49);
//! - `com_x`, `com_y`, `com_z` (m): the centre of mass c_G = S/m of (V.13),
//!   body axes (0 while the mass is 0);
//! - `inertia_xx`, `inertia_yy`, `inertia_zz`, `inertia_xy`, `inertia_xz`,
//!   `inertia_yz` (kg m2): the tensor I_B about B of (V.13), body axes (the
//!   tensor's own elements: I_xy = −Σ m x y);
//! - on a fixed point or in free flight: `reactive_moment_x/y/z` (N m), the
//!   reactive moment M^W = Σ s q p × w of (8.56) about B;
//!   `angular_momentum_x/y/z` (kg m2/s), inertial: R I ω about the fixed
//!   point (K_O of (8.50)) or, in free flight, about the centre of mass
//!   (I_G of (V.13) shifted to c_G); `angular_acceleration_x/y/z` (rad/s2),
//!   ω′ of (V.14)/(V.15);
//! - on a fixed axis a: `axial_inertia` aᵀ I a (kg m2, the I_3 of (8.59)),
//!   `reactive_moment` a · M^W (N m, the M_3^W of (8.59)),
//!   `angular_momentum` aᵀ I a ω (kg m2/s) and `angular_acceleration` ω′
//!   (rad/s2) of (8.59);
//! - `kinetic_energy` ½ Σ m_n |v_n|² = ½ m |v|² + v · (ω × S) + ½ ωᵀ I_B ω
//!   and `rotational_kinetic_energy` ½ ωᵀ I ω (I about O, or about the
//!   centre of mass in free flight), J (theory §7);
//! - `momentum_x/y/z` (kg m/s): Σ m_n v_n = R (m v + ω × S) of §5.3,
//!   inertial, on every support (on a fixed point or axis the support's
//!   reaction changes it);
//! - in free flight, `ax`, `ay`, `az` (m/s2): the inertial acceleration of
//!   B, R (v′ + ω × v) of (V.14)/(V.15);
//! - `thrust` (N), when there are expelled streams: |Σ −q w| over them,
//!   the magnitude of their reactive force of (V.14);
//! - per stream k: `rate_<name>` (q >= 0, kg/s) and `thrust_<name>`, the
//!   magnitude q |w| of its reactive force s q w (N);
//! - per force: `force_<name>` (N), the magnitude of the force as it acts
//!   now (times its factor); per couple: `moment_<name>` (N m), likewise.
//!
//! A stream's name is written with `_` for every character that is not a
//! letter, a digit or `_` (`core jet` publishes `rate_core_jet`). Nothing
//! here runs in the step loop unless a scenario's formula reads a quantity,
//! and nothing allocates.

use super::{AxisLoad, RigidBodySystem};
use crate::integrate::DYN_CAPACITY;
use crate::math::Vec3;
use crate::model::{QuantitySpec, StreamKind};

/// `name` with `_` for each character that is not ASCII alphanumeric or `_`.
fn identifier(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

impl RigidBodySystem {
    fn has_expelled(&self) -> bool {
        self.config
            .streams
            .iter()
            .any(|s| s.kind == StreamKind::Expel)
    }

    pub(super) fn quantity_specs(&self) -> Vec<QuantitySpec> {
        let mut specs: Vec<QuantitySpec> = Vec::new();
        let push = |specs: &mut Vec<QuantitySpec>, name: String, unit: &str| {
            // Two stream names that differ only in the characters replaced
            // would publish one name twice: number the second.
            let mut unique = name.clone();
            let mut k = 2;
            while specs.iter().any(|s| s.name == unique) {
                unique = format!("{name}_{k}");
                k += 1;
            }
            specs.push(QuantitySpec::new(unique, unit));
        };
        let all = |specs: &mut Vec<QuantitySpec>, names: &[&str], unit: &str| {
            for name in names {
                push(specs, name.to_string(), unit);
            }
        };
        all(&mut specs, &["m"], "kg");
        all(&mut specs, &["com_x", "com_y", "com_z"], "m");
        all(
            &mut specs,
            &[
                "inertia_xx",
                "inertia_yy",
                "inertia_zz",
                "inertia_xy",
                "inertia_xz",
                "inertia_yz",
            ],
            "kg m2",
        );
        if self.axis.is_some() {
            all(&mut specs, &["axial_inertia"], "kg m2");
            all(&mut specs, &["reactive_moment"], "N m");
            all(&mut specs, &["angular_momentum"], "kg m2/s");
            all(&mut specs, &["angular_acceleration"], "rad/s2");
        } else {
            let xyz = |base: &str| ["x", "y", "z"].map(|c| format!("{base}_{c}"));
            for (base, unit) in [
                ("reactive_moment", "N m"),
                ("angular_momentum", "kg m2/s"),
                ("angular_acceleration", "rad/s2"),
            ] {
                for name in xyz(base) {
                    push(&mut specs, name, unit);
                }
            }
        }
        all(
            &mut specs,
            &["kinetic_energy", "rotational_kinetic_energy"],
            "J",
        );
        all(
            &mut specs,
            &["momentum_x", "momentum_y", "momentum_z"],
            "kg m/s",
        );
        if self.layout.translation.is_some() {
            all(&mut specs, &["ax", "ay", "az"], "m/s2");
        }
        if self.has_expelled() {
            all(&mut specs, &["thrust"], "N");
        }
        for s in &self.config.streams {
            let name = identifier(&s.name);
            push(&mut specs, format!("rate_{name}"), "kg/s");
            push(&mut specs, format!("thrust_{name}"), "N");
        }
        for label in self.force_labels.iter() {
            push(&mut specs, format!("force_{}", identifier(label)), "N");
        }
        for label in self.moment_labels.iter() {
            push(&mut specs, format!("moment_{}", identifier(label)), "N m");
        }
        for report in &self.config.reports {
            for spec in &report.specs {
                push(&mut specs, spec.name.clone(), &spec.unit);
            }
        }
        specs
    }

    /// The values of [`quantity_specs`](Self::quantity_specs) at (t, y)
    /// into `out` (a shorter `out` takes the first ones). No allocation.
    pub(super) fn quantity_values(&self, t: f64, y: &[f64], out: &mut [f64]) {
        let l = self.layout;
        let mut rates = [0.0; DYN_CAPACITY];
        let p = self.evaluate(t, y, &mut rates[..l.len], AxisLoad::default());
        let frame = self.frame(y);
        let masses = self.masses(y);
        let kin = self.kinematics(t, &frame, &p, masses);
        let omega = frame.omega;
        let mut values = out.iter_mut();
        let mut put = |value: f64| {
            if let Some(slot) = values.next() {
                *slot = value;
            }
        };
        let put3 = |v: Vec3, put: &mut dyn FnMut(f64)| {
            put(v.x);
            put(v.y);
            put(v.z);
        };
        put(p.mass_kg);
        put3(kin.centre_of_mass_m, &mut put);
        let i = p.inertia_kg_m2;
        for (r, c) in [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)] {
            put(i[(r, c)]);
        }
        // One pass over the streams: M^W (8.56) and the expelled thrust.
        let (mut moment_w, mut expelled) = (Vec3::zeros(), Vec3::zeros());
        for (k, s) in self.config.streams.iter().enumerate() {
            let q = self.rate(k, &kin);
            if q > 0.0 {
                let w = s.velocity.relative_m_s(&s.point_m, &kin);
                moment_w += s.point_m.cross(&w) * (s.sign() * q);
                if s.kind == StreamKind::Expel {
                    expelled -= w * q;
                }
            }
        }
        let inertia = match l.translation {
            Some(_) => p.inertia_about_centre_of_mass_kg_m2(),
            None => p.inertia_kg_m2,
        };
        match self.axis {
            Some(axis) => {
                let axial = axis.dot(&(i * axis));
                put(axial);
                put(axis.dot(&moment_w));
                put(axial * y[l.omega]);
                put(rates[l.omega]);
            }
            None => {
                put3(moment_w, &mut put);
                put3(frame.rotation * (inertia * omega), &mut put);
                put3(
                    Vec3::new(rates[l.omega], rates[l.omega + 1], rates[l.omega + 2]),
                    &mut put,
                );
            }
        }
        let v = frame.rotation.transpose() * frame.velocity;
        let s_vec = p.first_moment_kg_m;
        put(0.5 * p.mass_kg * v.norm_squared()
            + v.dot(&omega.cross(&s_vec))
            + 0.5 * omega.dot(&(i * omega)));
        put(0.5 * omega.dot(&(inertia * omega)));
        put3(
            frame.rotation * (v * p.mass_kg + omega.cross(&s_vec)),
            &mut put,
        );
        if let Some(j) = l.translation {
            put3(
                Vec3::new(rates[j + 3], rates[j + 4], rates[j + 5]),
                &mut put,
            );
        }
        if self.has_expelled() {
            put(expelled.norm());
        }
        for (k, s) in self.config.streams.iter().enumerate() {
            let q = self.rate(k, &kin);
            put(q);
            put(if q > 0.0 {
                q * s.velocity.relative_m_s(&s.point_m, &kin).norm()
            } else {
                0.0
            });
        }
        let (force_factor, moment_factor) = self.factor.split_at(self.config.forces.len());
        let centre = kin.centre_of_mass();
        for (f, factor) in self.config.forces.iter().zip(force_factor) {
            put(if *factor == 0.0 {
                0.0
            } else {
                f.force_n(&centre).norm() * factor
            });
        }
        for (m, factor) in self.config.moments.iter().zip(moment_factor) {
            put(if *factor == 0.0 {
                0.0
            } else {
                m.body_n_m(&kin).norm() * factor
            });
        }
        let mut rest = values.into_slice();
        for report in &self.config.reports {
            let n = report.specs.len().min(rest.len());
            let (now, later) = rest.split_at_mut(n);
            if n == report.specs.len() {
                (report.function)(&kin, now);
            } else {
                // A shorter `out`: the report writes into scratch space.
                let mut scratch = [0.0; DYN_CAPACITY];
                let k = report.specs.len().min(DYN_CAPACITY);
                (report.function)(&kin, &mut scratch[..k]);
                now.copy_from_slice(&scratch[..n]);
            }
            rest = later;
        }
    }
}
