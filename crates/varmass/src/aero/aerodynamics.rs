//! The aerodynamic surfaces and drag of one rocket: total normal-force
//! slope, centre of pressure and static margin (V.58), the axial drag
//! (V.59), and the summed force and moment of (V.56), (V.57) of theory §9.3.

use super::drag::DragCurve;
use super::error::{positive, AeroError};
use super::fins::FinPlanform;
use super::surface::{Air, BodyMotion, Load, Surface, SurfaceConstants};
use crate::math::Vec3;

/// cos 80°: when the axis is more than 80° from the air velocity the axial
/// drag (V.59) blends linearly from RocketPy's (towards the tail) to its
/// reverse at 100°.
const DRAG_REVERSAL_COSINE: f64 = 0.173_648_177_666_930_4;

/// Whether the motor burns, which picks the drag curve (V.59).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Propulsion {
    /// The motor burns: the power-on curve.
    PowerOn,
    /// The motor is out (or not yet lit): the power-off curve.
    PowerOff,
}

/// A rocket's surfaces, reference radius and drag curves.
#[derive(Debug, Clone, PartialEq)]
pub struct Aerodynamics {
    reference_radius_m: f64,
    surfaces: Vec<Surface>,
    /// What each surface's load needs that depends on its geometry alone,
    /// computed once at build: its centre of pressure, its CNα(M) reduced
    /// to its Mach-dependent part, the fins' roll coefficients.
    cached: Vec<SurfaceConstants>,
    /// Each surface's fin planform (`None` for a body), derived once for
    /// the centre of pressure at a Mach number.
    planforms: Vec<Option<FinPlanform>>,
    /// The centre of pressure at M = 0 (the static margin's), m.
    static_center_of_pressure_m: Option<f64>,
    power_on_drag: DragCurve,
    power_off_drag: DragCurve,
}

/// Builds an [`Aerodynamics`]; [`AerodynamicsBuilder::build`] checks it.
#[derive(Debug, Clone, PartialEq)]
pub struct AerodynamicsBuilder {
    reference_radius_m: f64,
    surfaces: Vec<Surface>,
    power_on_drag: Option<DragCurve>,
    power_off_drag: Option<DragCurve>,
}

impl AerodynamicsBuilder {
    /// Adds a surface (a [`super::NoseCone`], [`super::Tail`],
    /// [`super::TrapezoidalFins`] or [`super::EllipticalFins`]).
    pub fn surface(mut self, surface: impl Into<Surface>) -> Self {
        self.surfaces.push(surface.into());
        self
    }

    /// The drag curves while the motor burns and after (RocketPy's
    /// `power_on_drag`, `power_off_drag`). Without them there is no drag.
    pub fn drag(mut self, power_on: DragCurve, power_off: DragCurve) -> Self {
        self.power_on_drag = Some(power_on);
        self.power_off_drag = Some(power_off);
        self
    }

    /// Checks the reference radius and every surface.
    pub fn build(self) -> Result<Aerodynamics, AeroError> {
        positive("reference_radius_m", self.reference_radius_m)?;
        for surface in &self.surfaces {
            surface.validate()?;
        }
        let no_drag = || DragCurve::constant(0.0).expect("0 is finite");
        let cached = self
            .surfaces
            .iter()
            .map(|surface| surface.constants(self.reference_radius_m))
            .collect();
        let planforms = self.surfaces.iter().map(Surface::fin_planform).collect();
        let mut aerodynamics = Aerodynamics {
            reference_radius_m: self.reference_radius_m,
            surfaces: self.surfaces,
            cached,
            planforms,
            static_center_of_pressure_m: None,
            power_on_drag: self.power_on_drag.unwrap_or_else(no_drag),
            power_off_drag: self.power_off_drag.unwrap_or_else(no_drag),
        };
        aerodynamics.static_center_of_pressure_m = aerodynamics.center_of_pressure_m(0.0);
        Ok(aerodynamics)
    }
}

impl Aerodynamics {
    /// Starts a rocket of reference radius `reference_radius_m` (the body
    /// radius; A_ref = π r_ref², reference length 2 r_ref).
    pub fn builder(reference_radius_m: f64) -> AerodynamicsBuilder {
        AerodynamicsBuilder {
            reference_radius_m,
            surfaces: Vec::new(),
            power_on_drag: None,
            power_off_drag: None,
        }
    }

    /// The reference radius, m.
    pub fn reference_radius_m(&self) -> f64 {
        self.reference_radius_m
    }

    /// The reference area π r_ref², m².
    pub fn reference_area_m2(&self) -> f64 {
        std::f64::consts::PI * self.reference_radius_m * self.reference_radius_m
    }

    /// The surfaces, in the order they were added.
    pub fn surfaces(&self) -> &[Surface] {
        &self.surfaces
    }

    /// The drag curve of `propulsion`.
    pub fn drag_curve(&self, propulsion: Propulsion) -> &DragCurve {
        match propulsion {
            Propulsion::PowerOn => &self.power_on_drag,
            Propulsion::PowerOff => &self.power_off_drag,
        }
    }

    /// Σ CNα_i(M) of all surfaces, per radian, referred to π r_ref² (V.58).
    pub fn normal_force_slope(&self, mach: f64) -> f64 {
        self.surfaces
            .iter()
            .map(|surface| surface.normal_force_slope(mach, self.reference_radius_m))
            .sum()
    }

    /// The centre of pressure, axis coordinate in m (V.58):
    /// Σ CNα_i(M) x_i / Σ CNα_i(M). `None` when Σ CNα_i = 0 (no surfaces).
    pub fn center_of_pressure_m(&self, mach: f64) -> Option<f64> {
        let (mut slope, mut moment) = (0.0, 0.0);
        let surfaces = self.surfaces.iter().zip(&self.planforms);
        for ((surface, planform), cached) in surfaces.zip(&self.cached) {
            let slope_i = surface.slope_given(planform.as_ref(), mach, self.reference_radius_m);
            slope += slope_i;
            moment += slope_i * cached.center_of_pressure_m;
        }
        (slope != 0.0).then(|| moment / slope)
    }

    /// The stability margin in calibres at Mach `mach` (V.58):
    /// (z_cm − z_cp(M))/(2 r_ref), positive when the centre of pressure is
    /// behind the centre of mass. RocketPy's `stability_margin(M, t)`.
    pub fn stability_margin_calibers(&self, center_of_mass_m: f64, mach: f64) -> Option<f64> {
        self.center_of_pressure_m(mach)
            .map(|cp| (center_of_mass_m - cp) / (2.0 * self.reference_radius_m))
    }

    /// The static margin in calibres, the stability margin at M = 0
    /// (RocketPy's `static_margin(t)`, with the centre of mass at t) (V.58).
    pub fn static_margin_calibers(&self, center_of_mass_m: f64) -> Option<f64> {
        self.static_center_of_pressure_m
            .map(|cp| (center_of_mass_m - cp) / (2.0 * self.reference_radius_m))
    }

    /// The drag, body axes, N (V.59): −½ ρ |v|² A_ref C_d(|v|/a) k(cos α) ẑ,
    /// along the body axis, with v the air velocity of the body (its centre
    /// of mass), α the angle between v and the axis and
    /// k(c) = clamp(c / cos 80°, −1, 1): towards the tail whatever the angle
    /// of attack up to 80° (as RocketPy), reversed beyond 100° (tail-first
    /// flight), linear between.
    pub fn drag_force_n(&self, air_velocity_m_s: &Vec3, air: &Air, propulsion: Propulsion) -> Vec3 {
        let speed_squared = air_velocity_m_s.norm_squared();
        let speed = speed_squared.sqrt();
        if speed == 0.0 {
            return Vec3::zeros();
        }
        let mach = speed / air.speed_of_sound_m_s;
        let coefficient = self.drag_curve(propulsion).drag_coefficient(mach);
        let direction = (air_velocity_m_s.z / (speed * DRAG_REVERSAL_COSINE)).clamp(-1.0, 1.0);
        Vec3::new(
            0.0,
            0.0,
            -0.5 * air.density_kg_m3
                * speed_squared
                * self.reference_area_m2()
                * coefficient
                * direction,
        )
    }

    /// The aerodynamic force and moment about the centre of mass, body axes:
    /// every surface's (V.56), (V.57) plus the drag (V.59), which acts on the
    /// axis and so has no moment about it. Allocates nothing.
    pub fn load(&self, motion: &BodyMotion, air: &Air, propulsion: Propulsion) -> Load {
        let mut total = Load {
            force_n: self.drag_force_n(&motion.air_velocity_m_s, air, propulsion),
            moment_n_m: Vec3::zeros(),
        };
        for surface in &self.cached {
            total += surface.load(motion, air);
        }
        total
    }
}
