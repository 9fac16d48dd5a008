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
//!   now (times its factor); per couple: `moment_<name>` (N m), likewise;
//! - with non-rolling axes (V.84), whose state holds the attitude and ω of
//!   those axes: the body's own `qw`, `qx`, `qy`, `qz` (body to inertial,
//!   normalised) and `omega_x`, `omega_y`, `omega_z` (rad/s, body axes).
//!
//! A stream's name is written with `_` for every character that is not a
//! letter, a digit or `_` (`core jet` publishes `rate_core_jet`). Nothing
//! here runs in the step loop unless a scenario's formula reads a quantity,
//! and nothing allocates.

use super::{AxisLoad, RigidBodySystem};
use crate::integrate::DYN_CAPACITY;
use crate::math::{Mat3, Vec3};
use crate::model::rigid::inertia::MassProperties;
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
        if self.layout.roll.is_some() {
            all(&mut specs, &["qw", "qx", "qy", "qz"], "");
            all(&mut specs, &["omega_x", "omega_y", "omega_z"], "rad/s");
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
        self.wanted_quantity_values(t, y, None, None, out);
    }

    /// [`quantity_values`](Self::quantity_values) for the quantities whose
    /// flags in `wanted` are set (all of them with `None`); the others'
    /// slots are left as they are, and what only they need is not computed
    /// (the streams' moment, the inertia about the centre of mass, each
    /// force, couple and report). `derivative`, when given, is the
    /// right-hand side at (t, y): ω′ and the acceleration are read from it
    /// instead of an evaluation of the balance. No allocation.
    pub(super) fn wanted_quantity_values(
        &self,
        t: f64,
        y: &[f64],
        derivative: Option<&[f64]>,
        wanted: Option<&[bool]>,
        out: &mut [f64],
    ) {
        let l = self.layout;
        let mut slots = Slots { out, at: 0, wanted };
        // The layout of `quantity_specs`: m, c_G, I (10), the rotation's
        // group, the energies (2) and the momentum (3), then ax, ay, az.
        let rotation_len = if self.axis.is_some() { 4 } else { 9 };
        let acceleration_at = 10 + rotation_len + 5;
        let needs_rates = slots.wants_at(10, rotation_len)
            || (l.translation.is_some() && slots.wants_at(acceleration_at, 3));
        let masses = self.masses(y);
        let mut rates = [0.0; DYN_CAPACITY];
        // The inertia (not the mass and first moment alone) for I, the
        // rotation's group and the energies.
        let needs_inertia = slots.wants_at(4, 6) || slots.wants_at(10, rotation_len + 2);
        let properties = || {
            if needs_inertia {
                self.assembly.properties(masses)
            } else {
                let (mass, first_moment) = self.assembly.mass_and_first_moment(masses);
                MassProperties {
                    mass_kg: mass,
                    first_moment_kg_m: first_moment,
                    inertia_kg_m2: Mat3::zeros(),
                    mass_rate_kg_s: 0.0,
                    first_moment_rate_kg_m_s: Vec3::zeros(),
                    inertia_rate_kg_m2_s: Mat3::zeros(),
                }
            }
        };
        let p = match derivative {
            Some(d) if needs_rates => {
                rates[..l.len].copy_from_slice(&d[..l.len]);
                properties()
            }
            _ if needs_rates => self.evaluate(t, y, &mut rates[..l.len], AxisLoad::default()),
            _ => properties(),
        };
        let frame = self.frame(y);
        let kin = self.kinematics(t, &frame, &p, masses);
        let omega = frame.omega;
        slots.put(p.mass_kg);
        slots.put3(kin.centre_of_mass_m);
        let i = p.inertia_kg_m2;
        for (r, c) in [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)] {
            slots.put(i[(r, c)]);
        }
        // One pass over the streams: M^W (8.56) and the expelled thrust.
        let (mut moment_w, mut expelled) = (Vec3::zeros(), Vec3::zeros());
        let thrust_at = acceleration_at + if l.translation.is_some() { 3 } else { 0 };
        if slots.wants_at(10, rotation_len) || slots.wants_at(thrust_at, 1) {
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
        }
        let about_centre = || match l.translation {
            Some(_) => p.inertia_about_centre_of_mass_kg_m2(),
            None => p.inertia_kg_m2,
        };
        if !slots.wants(rotation_len) {
            slots.skip(rotation_len);
        } else {
            match self.axis {
                Some(axis) => {
                    let axial = axis.dot(&(i * axis));
                    slots.put(axial);
                    slots.put(axis.dot(&moment_w));
                    slots.put(axial * y[l.omega]);
                    slots.put(rates[l.omega]);
                }
                None => {
                    slots.put3(moment_w);
                    slots.put3(frame.rotation * (about_centre() * omega));
                    let rate = Vec3::new(rates[l.omega], rates[l.omega + 1], rates[l.omega + 2]);
                    // Non-rolling axes (V.84): ω′ in body axes from ω̇_N.
                    slots.put3(match &frame.roll {
                        Some(roll) => roll.body_rate(rate),
                        None => rate,
                    });
                }
            }
        }
        if !slots.wants(5) {
            slots.skip(5);
        } else {
            let v = frame.rotation.transpose() * frame.velocity;
            let s_vec = p.first_moment_kg_m;
            slots.put(
                0.5 * p.mass_kg * v.norm_squared()
                    + v.dot(&omega.cross(&s_vec))
                    + 0.5 * omega.dot(&(i * omega)),
            );
            slots.put(0.5 * omega.dot(&(about_centre() * omega)));
            slots.put3(frame.rotation * (v * p.mass_kg + omega.cross(&s_vec)));
        }
        if let Some(j) = l.translation {
            slots.put3(Vec3::new(rates[j + 3], rates[j + 4], rates[j + 5]));
        }
        if self.has_expelled() {
            slots.put(expelled.norm());
        }
        for (k, s) in self.config.streams.iter().enumerate() {
            if !slots.wants(2) {
                slots.skip(2);
                continue;
            }
            let q = self.rate(k, &kin);
            slots.put(q);
            slots.put(if q > 0.0 {
                q * s.velocity.relative_m_s(&s.point_m, &kin).norm()
            } else {
                0.0
            });
        }
        let (force_factor, moment_factor) = self.factor.split_at(self.config.forces.len());
        let centre = kin.centre_of_mass();
        for (f, factor) in self.config.forces.iter().zip(force_factor) {
            if !slots.wants(1) {
                slots.skip(1);
                continue;
            }
            slots.put(if *factor == 0.0 {
                0.0
            } else {
                f.force_n(&centre).norm() * factor
            });
        }
        for (m, factor) in self.config.moments.iter().zip(moment_factor) {
            if !slots.wants(1) {
                slots.skip(1);
                continue;
            }
            slots.put(if *factor == 0.0 {
                0.0
            } else {
                m.body_n_m(&kin).norm() * factor
            });
        }
        if l.roll.is_some() {
            if slots.wants(7) {
                let q = frame.attitude.quaternion();
                for value in [q.w, q.i, q.j, q.k] {
                    slots.put(value);
                }
                slots.put3(omega);
            } else {
                slots.skip(7);
            }
        }
        for report in &self.config.reports {
            let len = report.specs.len();
            if !slots.wants(len) {
                slots.skip(len);
                continue;
            }
            let flags = slots.flags(len);
            match slots.rest(len) {
                Some(now) => (report.function)(&kin, now, flags),
                None => {
                    // A shorter `out`: the report writes into scratch space.
                    let mut scratch = [0.0; DYN_CAPACITY];
                    let k = len.min(DYN_CAPACITY);
                    (report.function)(&kin, &mut scratch[..k], flags);
                    slots.copy_partial(&scratch[..k]);
                }
            }
            slots.skip(len);
        }
    }
}

/// The slots of the quantities, written in their order; `wanted` flags the
/// ones a reader wants (`None`: all).
struct Slots<'a> {
    out: &'a mut [f64],
    at: usize,
    wanted: Option<&'a [bool]>,
}

impl<'a> Slots<'a> {
    /// Whether one of the `len` slots from `at` is wanted (and in `out`).
    fn wants_at(&self, at: usize, len: usize) -> bool {
        let end = (at + len).min(self.out.len());
        at < end
            && self
                .wanted
                .is_none_or(|w| w.get(at..end).is_none_or(|f| f.contains(&true)))
    }

    /// Whether one of the next `len` slots is wanted.
    fn wants(&self, len: usize) -> bool {
        self.wants_at(self.at, len)
    }

    /// The flags of the next `len` slots (`None`: all wanted).
    fn flags(&self, len: usize) -> Option<&'a [bool]> {
        self.wanted
            .and_then(|w| w.get(self.at..(self.at + len).min(w.len())))
    }

    /// The next `len` slots, when `out` holds them all.
    fn rest(&mut self, len: usize) -> Option<&mut [f64]> {
        self.out.get_mut(self.at..self.at + len)
    }

    /// The first of `values` into the slots left in `out`.
    fn copy_partial(&mut self, values: &[f64]) {
        let from = self.at.min(self.out.len());
        let tail = &mut self.out[from..];
        let n = tail.len().min(values.len());
        tail[..n].copy_from_slice(&values[..n]);
    }

    fn put(&mut self, value: f64) {
        if let Some(slot) = self.out.get_mut(self.at) {
            *slot = value;
        }
        self.at += 1;
    }

    fn put3(&mut self, v: Vec3) {
        self.put(v.x);
        self.put(v.y);
        self.put(v.z);
    }

    fn skip(&mut self, len: usize) {
        self.at += len;
    }
}
