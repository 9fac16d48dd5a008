//! Mass, first moment and inertia tensor of a body made of a dry part and
//! mass elements, about the body's reference point B (the origin of body
//! axes), by the parallel-axis theorem (theory §5, (8.49)).
//!
//! A part of mass m, centre c (body axes) and inertia I_own about its own
//! centre contributes m to the mass, m c to the first moment S and
//! I_own + m (|c|² 1 − c cᵀ) to the inertia about B. An element's own
//! inertia is a function of its mass ([`InertiaLaw`]), so the rate of its
//! contribution is (dI_own/dm + |c|² 1 − c cᵀ) dm/dt.

use std::fmt;
use std::sync::Arc;

use crate::math::{Mat3, Vec3};

/// An element's inertia about its own centre as a function of its mass:
/// returns (I_own(m), dI_own/dm), kg m² and m², in body axes.
pub type InertiaFunction = Arc<dyn Fn(f64) -> (Mat3, Mat3) + Send + Sync>;

/// How an element's inertia about its own centre depends on its mass.
#[derive(Clone)]
#[non_exhaustive]
pub enum InertiaLaw {
    /// A point mass: no inertia about its own centre.
    Point,
    /// A fixed shape whose density changes uniformly:
    /// I_own(m) = (m / `full_mass_kg`) `full_inertia_kg_m2`.
    Scaled {
        /// The mass at which the inertia is `full_inertia_kg_m2`, kg.
        full_mass_kg: f64,
        /// The inertia about the element's centre at that mass, body axes, kg m².
        full_inertia_kg_m2: Mat3,
    },
    /// A thin hoop of fixed radius about `axis` (rope wound on a drum):
    /// m r² about the axis, m r²/2 about a diameter.
    Ring {
        /// Radius, m.
        radius_m: f64,
        /// Axis direction in body axes (normalised when used).
        axis: Vec3,
    },
    /// A uniform solid cylinder of fixed size: m r²/2 about its axis,
    /// m (r²/4 + L²/12) about a diameter through its centre.
    SolidCylinder {
        /// Radius, m.
        radius_m: f64,
        /// Length, m.
        length_m: f64,
        /// Axis direction in body axes (normalised when used).
        axis: Vec3,
    },
    /// Any law (inertia and its derivative with respect to the mass).
    Custom(InertiaFunction),
}

impl fmt::Debug for InertiaLaw {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Point => write!(f, "Point"),
            Self::Scaled { full_mass_kg, .. } => write!(f, "Scaled(full mass {full_mass_kg} kg)"),
            Self::Ring { radius_m, .. } => write!(f, "Ring(r {radius_m} m)"),
            Self::SolidCylinder {
                radius_m, length_m, ..
            } => write!(f, "SolidCylinder(r {radius_m} m, L {length_m} m)"),
            Self::Custom(_) => write!(f, "Custom(..)"),
        }
    }
}

impl InertiaLaw {
    /// The inertia per unit mass (m²) of a law linear in the mass; `None`
    /// for a custom law or a degenerate parameter (zero axis or full mass).
    pub fn per_kg_m2(&self) -> Option<Mat3> {
        let axial = |axis: &Vec3| {
            let n = axis.norm();
            (n > 0.0 && n.is_finite()).then(|| {
                let a = axis / n;
                a * a.transpose()
            })
        };
        match self {
            Self::Point => Some(Mat3::zeros()),
            Self::Scaled {
                full_mass_kg,
                full_inertia_kg_m2,
            } => (*full_mass_kg > 0.0).then(|| full_inertia_kg_m2 / *full_mass_kg),
            Self::Ring { radius_m, axis } => {
                let aa = axial(axis)?;
                let r2 = radius_m * radius_m;
                Some((Mat3::identity() + aa) * (0.5 * r2))
            }
            Self::SolidCylinder {
                radius_m,
                length_m,
                axis,
            } => {
                let aa = axial(axis)?;
                let r2 = radius_m * radius_m;
                let diametral = r2 / 4.0 + length_m * length_m / 12.0;
                Some((Mat3::identity() - aa) * diametral + aa * (0.5 * r2))
            }
            Self::Custom(_) => None,
        }
    }

    /// (I_own(m), dI_own/dm) at mass `mass_kg`.
    pub fn evaluate(&self, mass_kg: f64) -> (Mat3, Mat3) {
        match self {
            Self::Custom(f) => f(mass_kg),
            _ => {
                let per_kg = self.per_kg_m2().unwrap_or_else(Mat3::zeros);
                (per_kg * mass_kg, per_kg)
            }
        }
    }
}

/// The part of the body whose mass does not change.
#[derive(Debug, Clone, PartialEq)]
pub struct DryPart {
    /// Mass, kg (>= 0).
    pub mass_kg: f64,
    /// Centre of mass, body axes, m.
    pub centre_of_mass_m: Vec3,
    /// Inertia about its own centre of mass, body axes, kg m² (symmetric,
    /// positive semi-definite, principal moments obeying the triangle
    /// inequality).
    pub inertia_kg_m2: Mat3,
}

impl DryPart {
    /// A dry part at the origin of body axes with the given principal
    /// moments along the axes.
    pub fn principal(mass_kg: f64, moments_kg_m2: Vec3) -> Self {
        Self {
            mass_kg,
            centre_of_mass_m: Vec3::zeros(),
            inertia_kg_m2: Mat3::from_diagonal(&moments_kg_m2),
        }
    }
}

/// A part of the body whose mass changes through streams.
#[derive(Debug, Clone)]
pub struct MassElement {
    /// Name, referred to by streams; its mass is the state `m_<name>`.
    pub name: String,
    /// Its centre, body axes, m.
    pub centre_m: Vec3,
    /// Initial mass, kg (0 <= mass <= capacity).
    pub mass_kg: f64,
    /// The most it can hold, kg (an absorbing stream stops when it is full).
    pub capacity_kg: f64,
    /// Its inertia about its own centre as a function of its mass.
    pub inertia: InertiaLaw,
}

impl MassElement {
    /// An element holding `mass_kg`, full (capacity = mass).
    pub fn new(name: &str, centre_m: Vec3, mass_kg: f64, inertia: InertiaLaw) -> Self {
        Self {
            name: name.to_string(),
            centre_m,
            mass_kg,
            capacity_kg: mass_kg,
            inertia,
        }
    }

    /// Sets the capacity, kg.
    pub fn capacity(mut self, kg: f64) -> Self {
        self.capacity_kg = kg;
        self
    }
}

/// |c|² 1 − c cᵀ: the parallel-axis shift per unit mass for a part at c, m².
#[inline]
pub fn parallel_axis_m2(c: &Vec3) -> Mat3 {
    Mat3::identity() * c.norm_squared() - c * c.transpose()
}

/// Mass, first moment and inertia of the body about B, with their rates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// Total mass m, kg.
    pub mass_kg: f64,
    /// First moment S = Σ m c = m c_G about B, body axes, kg m.
    pub first_moment_kg_m: Vec3,
    /// Inertia tensor I_B about B, body axes, kg m².
    pub inertia_kg_m2: Mat3,
    /// dm/dt, kg/s.
    pub mass_rate_kg_s: f64,
    /// dS/dt, kg m/s.
    pub first_moment_rate_kg_m_s: Vec3,
    /// dI_B/dt, kg m²/s.
    pub inertia_rate_kg_m2_s: Mat3,
}

impl MassProperties {
    /// Centre of mass c_G = S / m, body axes, m.
    pub fn centre_of_mass_m(&self) -> Vec3 {
        self.first_moment_kg_m / self.mass_kg
    }

    /// Inertia about the centre of mass, I_G = I_B − m (|c_G|² 1 − c_G c_Gᵀ), kg m².
    pub fn inertia_about_centre_of_mass_kg_m2(&self) -> Mat3 {
        if self.mass_kg > 0.0 {
            self.inertia_kg_m2 - parallel_axis_m2(&self.centre_of_mass_m()) * self.mass_kg
        } else {
            self.inertia_kg_m2
        }
    }
}

/// One element, prepared for fast assembly.
#[derive(Debug, Clone)]
struct Prepared {
    centre_m: Vec3,
    /// |c|² 1 − c cᵀ.
    shift_m2: Mat3,
    /// Own inertia per kg for linear laws: the rate is (per_kg + shift) ṁ.
    per_kg_m2: Option<Mat3>,
    law: InertiaLaw,
}

/// The body's mass distribution, with the dry part's contribution summed once.
#[derive(Debug, Clone)]
pub(crate) struct Assembly {
    dry_mass_kg: f64,
    dry_first_moment_kg_m: Vec3,
    dry_inertia_kg_m2: Mat3,
    elements: Vec<Prepared>,
}

impl Assembly {
    pub(crate) fn new(dry: &DryPart, elements: &[MassElement]) -> Self {
        let c = dry.centre_of_mass_m;
        Self {
            dry_mass_kg: dry.mass_kg,
            dry_first_moment_kg_m: c * dry.mass_kg,
            dry_inertia_kg_m2: dry.inertia_kg_m2 + parallel_axis_m2(&c) * dry.mass_kg,
            elements: elements
                .iter()
                .map(|e| Prepared {
                    centre_m: e.centre_m,
                    shift_m2: parallel_axis_m2(&e.centre_m),
                    per_kg_m2: e.inertia.per_kg_m2(),
                    law: e.inertia.clone(),
                })
                .collect(),
        }
    }

    /// The dry part's inertia about B, kg m².
    pub(crate) fn dry_inertia_kg_m2(&self) -> Mat3 {
        self.dry_inertia_kg_m2
    }

    /// Mass properties at element masses `masses_kg`, with zero rates.
    #[inline]
    pub(crate) fn properties(&self, masses_kg: &[f64]) -> MassProperties {
        let mut p = MassProperties {
            mass_kg: self.dry_mass_kg,
            first_moment_kg_m: self.dry_first_moment_kg_m,
            inertia_kg_m2: self.dry_inertia_kg_m2,
            mass_rate_kg_s: 0.0,
            first_moment_rate_kg_m_s: Vec3::zeros(),
            inertia_rate_kg_m2_s: Mat3::zeros(),
        };
        for (el, &m) in self.elements.iter().zip(masses_kg) {
            p.mass_kg += m;
            p.first_moment_kg_m += el.centre_m * m;
            p.inertia_kg_m2 += match el.per_kg_m2 {
                Some(per_kg) => (per_kg + el.shift_m2) * m,
                None => el.law.evaluate(m).0 + el.shift_m2 * m,
            };
        }
        p
    }

    /// The mass and the first moment S about B at element masses
    /// `masses_kg` (what the translation and the kinematics need).
    #[inline]
    pub(crate) fn mass_and_first_moment(&self, masses_kg: &[f64]) -> (f64, Vec3) {
        let (mut mass, mut first_moment) = (self.dry_mass_kg, self.dry_first_moment_kg_m);
        for (el, &m) in self.elements.iter().zip(masses_kg) {
            mass += m;
            first_moment += el.centre_m * m;
        }
        (mass, first_moment)
    }

    /// dm/dt and dS/dt for element masses changing at `rates_kg_s`.
    #[inline]
    pub(crate) fn mass_rates(&self, rates_kg_s: &[f64]) -> (f64, Vec3) {
        let (mut mass_rate, mut first_moment_rate) = (0.0, Vec3::zeros());
        for (el, &dm) in self.elements.iter().zip(rates_kg_s) {
            mass_rate += dm;
            first_moment_rate += el.centre_m * dm;
        }
        (mass_rate, first_moment_rate)
    }

    /// The inertia about B and its rate at element masses `masses_kg`
    /// changing at `rates_kg_s`, each element's law evaluated once:
    /// Σ I_own(m) + m (|c|² 1 − c cᵀ) and Σ (dI_own/dm + |c|² 1 − c cᵀ) ṁ.
    /// An element that does not change (ṁ = 0) at the mass of its entry in
    /// `known` ([`known_inertia`](Self::known_inertia), bit for bit) takes
    /// that entry's term instead of its law: the same numbers.
    #[inline]
    pub(crate) fn inertia_and_rate(
        &self,
        masses_kg: &[f64],
        rates_kg_s: &[f64],
        known: &[KnownInertia],
    ) -> (Mat3, Mat3) {
        let (mut inertia, mut rate) = (self.dry_inertia_kg_m2, Mat3::zeros());
        for (i, ((el, &m), &dm)) in self
            .elements
            .iter()
            .zip(masses_kg)
            .zip(rates_kg_s)
            .enumerate()
        {
            if dm == 0.0 {
                if let Some(entry) = known.get(i).filter(|k| k.mass_kg.to_bits() == m.to_bits()) {
                    inertia += entry.term_kg_m2;
                    continue;
                }
            }
            let per_kg = match el.per_kg_m2 {
                Some(per_kg) => {
                    inertia += (per_kg + el.shift_m2) * m;
                    per_kg
                }
                None => {
                    let (own, per_kg) = el.law.evaluate(m);
                    inertia += own + el.shift_m2 * m;
                    per_kg
                }
            };
            if dm != 0.0 {
                rate += (per_kg + el.shift_m2) * dm;
            }
        }
        (inertia, rate)
    }

    /// Each element's term of the inertia about B at the masses
    /// `masses_kg`, I_own(m) + m (|c|² 1 − c cᵀ) as
    /// [`inertia_and_rate`](Self::inertia_and_rate) computes it, for an
    /// element whose mass a phase of the integration does not change (no
    /// stream draws from it): its law is then not evaluated at every
    /// right-hand side (a rocket's emptied propellant in the coast).
    pub(crate) fn known_inertia(&self, masses_kg: &[f64], known: &mut Vec<KnownInertia>) {
        known.clear();
        known.extend(self.elements.iter().zip(masses_kg).map(|(el, &m)| {
            let term_kg_m2 = match el.per_kg_m2 {
                Some(per_kg) => (per_kg + el.shift_m2) * m,
                None => el.law.evaluate(m).0 + el.shift_m2 * m,
            };
            KnownInertia {
                mass_kg: m,
                term_kg_m2,
            }
        }));
    }
}

/// An element's term of the inertia about B at one mass
/// ([`Assembly::known_inertia`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct KnownInertia {
    /// The element's mass, kg.
    pub(crate) mass_kg: f64,
    /// I_own(m) + m (|c|² 1 − c cᵀ), kg m².
    pub(crate) term_kg_m2: Mat3,
}

/// Why an inertia tensor is not physical, or `None` when it is: symmetric
/// (to 1e-12 relative), principal moments >= 0 and each at most the sum of
/// the other two (to 1e-12 relative).
pub(crate) fn inertia_defect(i: &Mat3) -> Option<&'static str> {
    if i.iter().any(|v| !v.is_finite()) {
        return Some("finite");
    }
    let scale = i.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    if (i - i.transpose()).amax() > 1e-12 * scale {
        return Some("symmetric");
    }
    let eig = i.symmetric_eigenvalues();
    let slack = 1e-12 * scale;
    if eig.iter().any(|&l| l < -slack) {
        return Some("positive semi-definite");
    }
    let sum: f64 = eig.iter().sum();
    if eig.iter().any(|&l| l > sum - l + slack) {
        return Some("a body's: each principal moment at most the sum of the other two");
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A custom law (its own inertia cubic in the mass) and a linear one.
    fn assembly() -> Assembly {
        let cubic: InertiaFunction = Arc::new(|m: f64| {
            let own = Mat3::from_diagonal(&Vec3::new(0.3, 0.3, 0.1)) * (m * m * m);
            (
                own,
                Mat3::from_diagonal(&Vec3::new(0.9, 0.9, 0.3)) * (m * m),
            )
        });
        let elements = [
            MassElement::new(
                "grains",
                Vec3::new(0.01, -0.02, 0.4),
                2.5,
                InertiaLaw::Custom(cubic),
            ),
            MassElement::new(
                "payload",
                Vec3::new(0.0, 0.0, 1.1),
                1.0,
                InertiaLaw::SolidCylinder {
                    radius_m: 0.05,
                    length_m: 0.3,
                    axis: Vec3::new(0.0, 0.0, 1.0),
                },
            ),
        ];
        Assembly::new(
            &DryPart::principal(5.0, Vec3::new(2.0, 2.0, 0.05)),
            &elements,
        )
    }

    #[test]
    fn known_terms_give_the_laws_inertia_bit_for_bit_and_only_at_their_masses() {
        let assembly = assembly();
        let masses = [1.37, 1.0];
        let mut known = Vec::new();
        assembly.known_inertia(&masses, &mut known);
        let (evaluated, _) = assembly.inertia_and_rate(&masses, &[0.0, 0.0], &[]);
        let (from_known, rate) = assembly.inertia_and_rate(&masses, &[0.0, 0.0], &known);
        assert_eq!(from_known, evaluated);
        assert_eq!(rate, Mat3::zeros());
        // A flowing element, or one at another mass, takes its law.
        for (moved, rates) in [([1.2, 1.0], [0.0, 0.0]), ([1.37, 1.0], [-0.5, 0.0])] {
            let (evaluated, evaluated_rate) = assembly.inertia_and_rate(&moved, &rates, &[]);
            let (with_known, with_known_rate) = assembly.inertia_and_rate(&moved, &rates, &known);
            assert_eq!(with_known, evaluated);
            assert_eq!(with_known_rate, evaluated_rate);
        }
        // The first element's term differs from the one at 1.2 kg: a stale
        // entry taken would have shown.
        let (other, _) = assembly.inertia_and_rate(&[1.2, 1.0], &[0.0, 0.0], &[]);
        assert_ne!(other, evaluated);
    }
}
