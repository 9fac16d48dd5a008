//! The checks made when a [`RigidBody`] is built into a
//! [`RigidBodySystem`](super::RigidBodySystem): finite and physical
//! values, unique names, elements and their inertia, the support's
//! inertia, streams and their exit points.

use super::{BodyCondition, BodyRate, BodyStream, RigidBody, Support};
use crate::math::Vec3;
use crate::model::error::{finite, non_negative, positive, ModelError};
use crate::model::rigid::inertia::{inertia_defect, Assembly, InertiaLaw, MassElement};
use crate::model::rigid::JetVelocity;
use crate::model::StreamKind;

impl RigidBody {
    pub(super) fn validate(&self) -> Result<(), ModelError> {
        finite("start_time_s", self.start_time_s)?;
        vector("angular_velocity_rad_s", &self.angular_velocity_rad_s)?;
        let q = self.attitude.quaternion();
        for (i, v) in q.coords.iter().enumerate() {
            finite(format!("attitude[{i}]"), *v)?;
        }
        let d = &self.dry;
        non_negative("dry.mass_kg", d.mass_kg)?;
        vector("dry.centre_of_mass_m", &d.centre_of_mass_m)?;
        if let Some(why) = inertia_defect(&d.inertia_kg_m2) {
            return Err(not_physical("dry.inertia_kg_m2", why));
        }
        match &self.support {
            Support::FixedPoint => {}
            Support::FixedAxis { axis } => {
                vector("support.axis", axis)?;
                positive("support.axis (length)", axis.norm())?;
                finite("angle_rad", self.angle_rad)?;
                let a = axis / axis.norm();
                let w = self.angular_velocity_rad_s;
                if (w - a * a.dot(&w)).norm() > 1e-12 * w.norm() {
                    return Err(ModelError::Inconsistent {
                        parameter: "angular_velocity_rad_s".into(),
                        reason: "on a fixed axis the angular velocity lies along the axis".into(),
                    });
                }
            }
            Support::Free {
                position_m,
                velocity_m_s,
            } => {
                vector("support.position_m", position_m)?;
                vector("support.velocity_m_s", velocity_m_s)?;
                positive("dry.mass_kg", d.mass_kg)?;
            }
        }
        if let Some(axis) = &self.non_rolling_axis {
            vector("non_rolling_axis", axis)?;
            positive("non_rolling_axis (length)", axis.norm())?;
            if matches!(self.support, Support::FixedAxis { .. }) {
                return Err(ModelError::Inconsistent {
                    parameter: "non_rolling_axis".into(),
                    reason: "on a fixed axis the angle about the axis is the state already".into(),
                });
            }
        }
        if let Some(rail) = &self.rail {
            rail.validate(&self.support, &self.angular_velocity_rad_s)?;
        }
        for (e, el) in self.elements.iter().enumerate() {
            self.validate_element(e, el)?;
        }
        self.validate_support_inertia()?;
        for (k, s) in self.streams.iter().enumerate() {
            self.validate_stream(k, s)?;
        }
        for (w, watch) in self.watches.iter().enumerate() {
            if let BodyCondition::Time { time_s } = watch.condition {
                finite(format!("watches[{w}].time_s"), time_s)?;
            }
        }
        for (f, force) in self.forces.iter().enumerate() {
            force.validate(&format!("forces[{f}]"))?;
        }
        self.validate_names()
    }

    /// Force and couple names: no more names than forces (couples), given
    /// names unique among both, and `forces_off` naming one of them.
    fn validate_names(&self) -> Result<(), ModelError> {
        for (parameter, names, count) in [
            ("force_names", &self.force_names, self.forces.len()),
            ("moment_names", &self.moment_names, self.moments.len()),
            ("load_names", &self.load_names, self.loads.len()),
        ] {
            if names.len() > count {
                return Err(ModelError::Inconsistent {
                    parameter: parameter.into(),
                    reason: format!("{} names for {count}", names.len()),
                });
            }
        }
        let forces = self.force_labels();
        let mut moments = self.moment_labels();
        let loads = self.load_labels();
        let given = |names: &[String], labels: &[String], what: &str| {
            for (i, name) in names.iter().enumerate() {
                if !name.is_empty() && labels[i] != *name {
                    return Err(ModelError::Inconsistent {
                        parameter: format!("{what}[{i}].name"),
                        reason: format!("two {what} are called {name:?}"),
                    });
                }
            }
            Ok(())
        };
        given(&self.force_names, &forces, "forces")?;
        given(&self.moment_names, &moments, "moments")?;
        given(&self.load_names, &loads, "loads")?;
        if let Some((i, name)) = loads
            .iter()
            .enumerate()
            .find(|(_, l)| forces.contains(l) || moments.contains(l))
        {
            return Err(ModelError::Inconsistent {
                parameter: format!("loads[{i}].name"),
                reason: format!("a load and a force or moment are both called {name:?}"),
            });
        }
        moments.extend(loads);
        if let Some((i, name)) = moments.iter().enumerate().find(|(_, m)| forces.contains(m)) {
            return Err(ModelError::Inconsistent {
                parameter: format!("moments[{i}].name"),
                reason: format!("a force and a moment are both called {name:?}"),
            });
        }
        for name in &self.forces_off {
            if !forces.contains(name) && !moments.contains(name) {
                return Err(ModelError::UnknownReference {
                    parameter: "forces_off".into(),
                    name: name.clone(),
                });
            }
        }
        Ok(())
    }

    fn validate_element(&self, e: usize, el: &MassElement) -> Result<(), ModelError> {
        let p = format!("elements[{e}]");
        if self.elements[..e].iter().any(|o| o.name == el.name) {
            return Err(ModelError::Inconsistent {
                parameter: format!("{p}.name"),
                reason: format!("two elements are called {:?}", el.name),
            });
        }
        vector(&format!("{p}.centre_m"), &el.centre_m)?;
        non_negative(format!("{p}.mass_kg"), el.mass_kg)?;
        non_negative(format!("{p}.capacity_kg"), el.capacity_kg)?;
        if el.mass_kg > el.capacity_kg {
            return Err(ModelError::Inconsistent {
                parameter: format!("{p}.mass_kg"),
                reason: format!(
                    "the element holds {} kg, above its capacity {} kg",
                    el.mass_kg, el.capacity_kg
                ),
            });
        }
        match &el.inertia {
            InertiaLaw::Point | InertiaLaw::Custom(_) => {}
            InertiaLaw::Scaled {
                full_mass_kg,
                full_inertia_kg_m2,
            } => {
                positive(format!("{p}.inertia.full_mass_kg"), *full_mass_kg)?;
                if let Some(why) = inertia_defect(full_inertia_kg_m2) {
                    return Err(not_physical(
                        &format!("{p}.inertia.full_inertia_kg_m2"),
                        why,
                    ));
                }
            }
            InertiaLaw::Ring { radius_m, axis } => {
                non_negative(format!("{p}.inertia.radius_m"), *radius_m)?;
                unit_axis(&format!("{p}.inertia.axis"), axis)?;
            }
            InertiaLaw::SolidCylinder {
                radius_m,
                length_m,
                axis,
            } => {
                non_negative(format!("{p}.inertia.radius_m"), *radius_m)?;
                non_negative(format!("{p}.inertia.length_m"), *length_m)?;
                unit_axis(&format!("{p}.inertia.axis"), axis)?;
            }
        }
        if let InertiaLaw::Custom(f) = &el.inertia {
            for m in [el.mass_kg, el.capacity_kg] {
                let (own, derivative) = f(m);
                if let Some(why) = inertia_defect(&own) {
                    return Err(not_physical(&format!("{p}.inertia (at {m} kg)"), why));
                }
                if derivative.iter().any(|v| !v.is_finite()) {
                    return Err(not_physical(&format!("{p}.inertia derivative"), "finite"));
                }
            }
        }
        Ok(())
    }

    /// The support needs an invertible inertia: positive about the axis, or
    /// positive definite about O or the centre of mass. Elements only add
    /// positive semi-definite terms, so the dry part decides.
    fn validate_support_inertia(&self) -> Result<(), ModelError> {
        let dry = Assembly::new(&self.dry, &[]).dry_inertia_kg_m2();
        let scale = dry.amax().max(f64::MIN_POSITIVE);
        let (ok, what) = match &self.support {
            Support::FixedAxis { axis } => {
                let a = axis / axis.norm();
                (
                    (a.transpose() * dry * a)[0] > 1e-12 * scale,
                    "positive about the axis",
                )
            }
            Support::FixedPoint => (
                dry.symmetric_eigenvalues().min() > 1e-12 * scale,
                "positive definite about the fixed point",
            ),
            Support::Free { .. } => (
                self.dry.inertia_kg_m2.symmetric_eigenvalues().min() > 1e-12 * scale,
                "positive definite about its centre of mass (free flight)",
            ),
        };
        if ok {
            Ok(())
        } else {
            Err(not_physical("dry.inertia_kg_m2", what))
        }
    }

    fn validate_stream(&self, k: usize, s: &BodyStream) -> Result<(), ModelError> {
        let p = format!("streams[{k}]");
        if self.streams[..k].iter().any(|o| o.name == s.name) {
            return Err(ModelError::Inconsistent {
                parameter: format!("{p}.name"),
                reason: format!("two streams are called {:?}", s.name),
            });
        }
        let Some(e) = self.element_index(&s.element) else {
            return Err(ModelError::UnknownReference {
                parameter: format!("{p}.element"),
                name: s.element.clone(),
            });
        };
        vector(&format!("{p}.point_m"), &s.point_m)?;
        match &s.velocity {
            JetVelocity::Relative(w) | JetVelocity::Absolute(w) => {
                vector(&format!("{p}.velocity"), w)?
            }
            JetVelocity::RelativeFunction(_) => {}
        }
        self.refuse_an_instant_burn(&p, e, s)?;
        match &s.rate {
            BodyRate::Law(law) => law.validate(&p)?,
            BodyRate::Spin {
                coefficient_kg_per_rad,
                axis,
            } => {
                non_negative(
                    format!("{p}.rate.coefficient_kg_per_rad"),
                    *coefficient_kg_per_rad,
                )?;
                unit_axis(&format!("{p}.rate.axis"), axis)?;
            }
            BodyRate::Custom(_) => {}
        }
        // Laws that move a known mass may not move more than the element has
        // room for, unless another stream works the other way.
        let el = &self.elements[e];
        let same = |kind| {
            self.streams
                .iter()
                .filter(move |o| o.element == s.element && o.kind == kind)
        };
        let opposite = match s.kind {
            StreamKind::Expel => StreamKind::Absorb,
            StreamKind::Absorb => StreamKind::Expel,
        };
        if same(opposite).next().is_none() {
            let totals: Option<f64> = same(s.kind).map(|o| o.rate.total_mass_kg()).sum();
            if let Some(total) = totals {
                let room = match s.kind {
                    StreamKind::Expel => el.mass_kg,
                    StreamKind::Absorb => el.capacity_kg - el.mass_kg,
                };
                if total > room * (1.0 + 1e-12) + f64::MIN_POSITIVE {
                    return Err(ModelError::Inconsistent {
                        parameter: format!("{p}.rate"),
                        reason: format!(
                            "the streams of element {:?} would move {total} kg, but it has {room} kg \
                             to give or take",
                            el.name
                        ),
                    });
                }
            }
        }
        Ok(())
    }
}

fn vector(parameter: &str, v: &Vec3) -> Result<(), ModelError> {
    for i in 0..3 {
        finite(format!("{parameter}[{i}]"), v[i])?;
    }
    Ok(())
}

fn unit_axis(parameter: &str, axis: &Vec3) -> Result<(), ModelError> {
    vector(parameter, axis)?;
    positive(format!("{parameter} (length)"), axis.norm())
}

fn not_physical(parameter: &str, why: &str) -> ModelError {
    ModelError::Inconsistent {
        parameter: parameter.to_string(),
        reason: format!("an inertia tensor must be {why}"),
    }
}
