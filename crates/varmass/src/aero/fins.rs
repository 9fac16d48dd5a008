//! Fin sets in Barrowman's method, as RocketPy computes them: trapezoidal
//! and elliptical planforms (V.53), (V.54), their normal-force slope with
//! Diederich's planform correlation, the Prandtl–Glauert factor (V.50), the
//! fin–body interference 1 + 1/τ and the n-fin factor, their centre of
//! pressure, and the roll forcing and damping coefficients (V.55) of
//! theory §9.3.
//!
//! Both planforms reduce to a [`FinPlanform`] (area, aspect ratio,
//! mid-chord sweep, spanwise position of the mean aerodynamic chord, the
//! roll constant G and the interference factors), and every coefficient is
//! computed from it, as RocketPy's `Fins` base class does.

use std::f64::consts::PI;

use super::compressibility::{prandtl_glauert_beta, prandtl_glauert_beta_squared};
use super::error::{finite, non_negative, positive, AeroError};

/// How the leading edge of a trapezoidal fin is swept.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Sweep {
    /// RocketPy's default: the trailing edge is square to the body, so the
    /// sweep length is root chord − tip chord.
    #[default]
    SquareTrailingEdge,
    /// The axial distance from the root leading edge to the tip leading
    /// edge, m.
    Length(f64),
    /// The leading edge's angle to the normal of the body axis, rad: the
    /// sweep length is tan(angle) · span.
    Angle(f64),
}

/// The section lift slope of the fins' airfoil, per radian, at α = 0.
///
/// Without one the fins are flat plates, clα = 2π.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirfoilLift {
    /// dCl/dα at α = 0, incompressible, per radian.
    pub lift_slope_per_rad: f64,
}

/// The unit of the angles of an airfoil's lift table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AngleUnit {
    /// Radians.
    Radians,
    /// Degrees.
    Degrees,
}

impl AirfoilLift {
    /// A lift slope given directly, per radian.
    pub fn from_slope(lift_slope_per_rad: f64) -> Result<Self, AeroError> {
        positive("airfoil.lift_slope_per_rad", lift_slope_per_rad)?;
        Ok(Self { lift_slope_per_rad })
    }

    /// The slope of a (α, Cl) table at α = 0, as RocketPy takes it: the
    /// slope of the linear interpolant's segment that holds α = 10⁻³ (in the
    /// table's unit; RocketPy's complex-step derivative at 10⁻³ of a linear
    /// interpolant), converted to per radian. The angles must increase and
    /// a segment must hold α = 10⁻³.
    pub fn from_table(points: &[(f64, f64)], unit: AngleUnit) -> Result<Self, AeroError> {
        const PROBE: f64 = 1e-3;
        if points.len() < 2 {
            return Err(AeroError::BadTable {
                parameter: "airfoil",
                reason: "needs at least two (angle, lift coefficient) points",
            });
        }
        if points.iter().any(|(a, c)| !a.is_finite() || !c.is_finite())
            || points.windows(2).any(|w| w[1].0 <= w[0].0)
        {
            return Err(AeroError::BadTable {
                parameter: "airfoil",
                reason: "angles must be finite and increasing, lift coefficients finite",
            });
        }
        let segment = points
            .windows(2)
            .find(|w| w[0].0 <= PROBE && PROBE < w[1].0)
            .ok_or(AeroError::BadTable {
                parameter: "airfoil",
                reason: "the table must cover the angle of attack 0.001",
            })?;
        let slope = (segment[1].1 - segment[0].1) / (segment[1].0 - segment[0].0);
        let per_rad = match unit {
            AngleUnit::Radians => slope,
            AngleUnit::Degrees => slope * 180.0 / PI,
        };
        Self::from_slope(per_rad)
    }
}

/// What both fin planforms reduce to (V.53)–(V.55): every derived quantity
/// RocketPy's fin classes compute from the geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FinPlanform {
    /// Number of fins.
    pub count: u32,
    /// Area of one fin, m².
    pub area_m2: f64,
    /// Aspect ratio 2 s²/A_f.
    pub aspect_ratio: f64,
    /// Mid-chord sweep angle Γc, rad.
    pub mid_chord_sweep_rad: f64,
    /// Spanwise position of the mean aerodynamic chord from the root, m.
    pub mean_chord_span_m: f64,
    /// The roll-damping geometric constant G, m⁴.
    pub roll_constant_m4: f64,
    /// τ = (s + r)/r.
    pub tau: f64,
    /// Fin–body interference factor of the lift, 1 + 1/τ.
    pub lift_interference: f64,
    /// Fin–body interference factor of the roll damping, K_d.
    pub roll_damping_interference: f64,
    /// Fin–body interference factor of the roll forcing, K_f.
    pub roll_forcing_interference: f64,
    /// Centre of pressure behind the root leading edge, m.
    pub center_of_pressure_offset_m: f64,
    /// Body radius at the fins, m.
    pub body_radius_m: f64,
    /// Cant angle, rad.
    pub cant_angle_rad: f64,
    /// Incompressible section lift slope, per radian (2π for a flat plate).
    pub section_lift_slope_per_rad: f64,
}

/// Barrowman's roll-forcing interference factor K_f(τ) (V.55), as in
/// RocketPy's fin classes.
pub fn roll_forcing_interference(tau: f64) -> f64 {
    let t = tau;
    let t2 = t * t;
    let ratio = (t2 - 1.0) / (t2 + 1.0);
    let asin = ratio.asin();
    let a = (t2 + 1.0) * (t2 + 1.0) / (t2 * (t - 1.0) * (t - 1.0));
    let b = (t + 1.0) / (t * (t - 1.0));
    (PI * PI / 4.0 * (t + 1.0) * (t + 1.0) / t2 + PI * a * asin - 2.0 * PI * b + a * asin * asin
        - 4.0 * b * asin
        + 8.0 / ((t - 1.0) * (t - 1.0)) * ((t2 + 1.0) / (2.0 * t)).ln())
        / (PI * PI)
}

/// RocketPy's factor for n fins, f(n) = n/2, except 2.37, 2.74, 2.99, 3.24
/// for n = 5, 6, 7, 8 (OpenRocket's table).
pub fn fin_count_factor(count: u32) -> f64 {
    match count {
        5 => 2.37,
        6 => 2.74,
        7 => 2.99,
        8 => 3.24,
        n => f64::from(n) / 2.0,
    }
}

impl FinPlanform {
    /// CNα₁ of one fin at Mach `mach`, referred to π r_ref², Diederich's
    /// formula (V.53): clα = clα₀/β(M), F_D = 2π AR/(clα cos Γc),
    /// CNα₁ = clα F_D (A_f/A_ref) cos Γc / (2 + F_D √(1 + (2/F_D)²)).
    pub fn single_fin_normal_force_slope(&self, mach: f64, reference_radius_m: f64) -> f64 {
        let reference_area_m2 = PI * reference_radius_m * reference_radius_m;
        let section = self.section_lift_slope_per_rad / prandtl_glauert_beta(mach);
        let cos_sweep = self.mid_chord_sweep_rad.cos();
        let diederich = 2.0 * PI * self.aspect_ratio / (section * cos_sweep);
        section * diederich * (self.area_m2 / reference_area_m2) * cos_sweep
            / (2.0 + diederich * (1.0 + (2.0 / diederich).powi(2)).sqrt())
    }

    /// CNα of the fin set, (1 + 1/τ) f(n) CNα₁, per radian (V.53).
    pub fn normal_force_slope(&self, mach: f64, reference_radius_m: f64) -> f64 {
        self.lift_interference
            * fin_count_factor(self.count)
            * self.single_fin_normal_force_slope(mach, reference_radius_m)
    }

    /// The roll-forcing coefficient Clf_δ = K_f n (Y_ma + r) CNα₁ / d, per
    /// radian of cant, referred to the fin set's own body radius r
    /// (d = 2r, A = π r²), as RocketPy's fin set is (V.55).
    pub fn roll_forcing_coefficient(&self, mach: f64) -> f64 {
        self.roll_forcing_given(self.single_fin_normal_force_slope(mach, self.body_radius_m))
    }

    /// Clf_δ from CNα₁ referred to the fin set's own body radius.
    fn roll_forcing_given(&self, single_fin_slope: f64) -> f64 {
        let r = self.body_radius_m;
        self.roll_forcing_interference
            * f64::from(self.count)
            * (self.mean_chord_span_m + r)
            * single_fin_slope
            / (2.0 * r)
    }

    /// The roll-damping coefficient Cld_ω = 2 K_d n CNα₁ cos δ G /(A d²),
    /// referred to the fin set's own body radius (V.55). The damping moment
    /// it gives varies as 1/A through CNα₁, so the reference matters: the
    /// fin set's own, as in RocketPy.
    pub fn roll_damping_coefficient(&self, mach: f64) -> f64 {
        self.roll_damping_given(self.single_fin_normal_force_slope(mach, self.body_radius_m))
    }

    /// Cld_ω from CNα₁ referred to the fin set's own body radius.
    fn roll_damping_given(&self, single_fin_slope: f64) -> f64 {
        let r = self.body_radius_m;
        let (area, diameter) = (PI * r * r, 2.0 * r);
        2.0 * self.roll_damping_interference
            * f64::from(self.count)
            * single_fin_slope
            * self.cant_angle_rad.cos()
            * self.roll_constant_m4
            / (area * diameter * diameter)
    }

    /// The roll moment about the body axis, N m (V.57):
    /// ½ρ|s|² A d Clf_δ δ − ½ρ|s| A d² Cld_ω ω_z / 2, with the fin set's
    /// A = π r², d = 2r, |s| the local stream speed and M its Mach number.
    pub fn roll_moment_n_m(
        &self,
        stream_speed_m_s: f64,
        mach: f64,
        density_kg_m3: f64,
        roll_rate_rad_s: f64,
    ) -> f64 {
        let r = self.body_radius_m;
        let (area, diameter) = (PI * r * r, 2.0 * r);
        let single_fin_slope = self.single_fin_normal_force_slope(mach, r);
        let half_rho_speed = 0.5 * density_kg_m3 * stream_speed_m_s;
        let forcing = half_rho_speed
            * stream_speed_m_s
            * area
            * diameter
            * self.roll_forcing_given(single_fin_slope)
            * self.cant_angle_rad;
        let damping = half_rho_speed
            * area
            * diameter
            * diameter
            * self.roll_damping_given(single_fin_slope)
            * roll_rate_rad_s
            / 2.0;
        forcing - damping
    }
}

/// A fin set's coefficients reduced, once, to what varies with the Mach
/// number: the same (V.53), (V.55) as [`FinPlanform`]'s methods, in fewer
/// operations. With F_D = k β (k = 2π AR/(clα₀ cos Γc)), Diederich's
/// CNα₁ = clα F_D (A_f/A) cos Γc / (2 + F_D √(1 + (2/F_D)²)) is
/// 2π AR (A_f/A) / (2 + √(k² β² + 4)): one square root and no cosine per
/// call. The set's slope is (1 + 1/τ) f(n) CNα₁ at A = A_ref, and the roll
/// moment (V.57) is CNα₁,own ½ρ|s| (F |s| − D ω_z) at the fin set's own
/// A = π r², with F = A d K_f n (Y_ma + r) δ/(2r) and D = K_d n cos δ G.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct FinConstants {
    /// 2π AR A_f / (π r²), r the fins' own body radius.
    own_numerator: f64,
    /// k².
    diederich_squared: f64,
    /// (1 + 1/τ) f(n) r² / r_ref²: the set's CNα at A_ref per CNα₁,own.
    set_factor: f64,
    /// F, m³ per radian of CNα₁ (the forcing per ½ρ|s|², CNα₁,own).
    roll_forcing_m3: f64,
    /// D, m⁴ (the damping per ½ρ|s| ω_z, CNα₁,own).
    roll_damping_m4: f64,
}

impl FinConstants {
    /// CNα₁ at Mach `mach`, referred to the fins' own body radius.
    #[inline]
    fn own_single_fin_slope(&self, mach: f64) -> f64 {
        let beta_squared = prandtl_glauert_beta_squared(mach);
        self.own_numerator / (2.0 + (self.diederich_squared * beta_squared + 4.0).sqrt())
    }

    /// The set's CNα(M) at A_ref and the roll moment about the axis, N m,
    /// for a local stream of speed `speed_m_s` (Mach `mach`), density
    /// `density_kg_m3` and roll rate `roll_rate_rad_s`.
    #[inline]
    pub(crate) fn slope_and_roll_moment(
        &self,
        mach: f64,
        speed_m_s: f64,
        density_kg_m3: f64,
        roll_rate_rad_s: f64,
    ) -> (f64, f64) {
        let own = self.own_single_fin_slope(mach);
        let roll = own
            * 0.5
            * density_kg_m3
            * speed_m_s
            * (self.roll_forcing_m3 * speed_m_s - self.roll_damping_m4 * roll_rate_rad_s);
        (self.set_factor * own, roll)
    }
}

impl FinPlanform {
    /// The planform's [`FinConstants`] for the reference radius
    /// `reference_radius_m`.
    pub(crate) fn constants(&self, reference_radius_m: f64) -> FinConstants {
        let r = self.body_radius_m;
        let (area, diameter) = (PI * r * r, 2.0 * r);
        let count = f64::from(self.count);
        let k = 2.0 * PI * self.aspect_ratio
            / (self.section_lift_slope_per_rad * self.mid_chord_sweep_rad.cos());
        FinConstants {
            own_numerator: 2.0 * PI * self.aspect_ratio * self.area_m2 / area,
            diederich_squared: k * k,
            set_factor: self.lift_interference * fin_count_factor(self.count) * (r * r)
                / (reference_radius_m * reference_radius_m),
            roll_forcing_m3: area
                * diameter
                * self.roll_forcing_interference
                * count
                * (self.mean_chord_span_m + r)
                * self.cant_angle_rad
                / (2.0 * r),
            roll_damping_m4: self.roll_damping_interference
                * count
                * self.cant_angle_rad.cos()
                * self.roll_constant_m4,
        }
    }
}

/// A set of `count` identical trapezoidal fins spaced evenly round the body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrapezoidalFins {
    /// Number of fins (at least 1; RocketPy asks for more than 2).
    pub count: u32,
    /// Root chord, m.
    pub root_chord_m: f64,
    /// Tip chord, m (0 for a delta fin).
    pub tip_chord_m: f64,
    /// Span, from the root to the tip, m.
    pub span_m: f64,
    /// The leading edge's sweep.
    pub sweep: Sweep,
    /// Cant angle of each fin to the body axis, rad; positive cant drives a
    /// positive roll about the axis towards the nose.
    pub cant_angle_rad: f64,
    /// Body radius at the fins, m (τ = (s + r)/r).
    pub body_radius_m: f64,
    /// Axis coordinate of the root leading edge, m (positive towards the nose).
    pub position_m: f64,
    /// The airfoil's lift slope; `None` for flat plates (2π).
    pub airfoil: Option<AirfoilLift>,
}

impl TrapezoidalFins {
    /// Checks the geometry.
    pub fn validate(&self) -> Result<(), AeroError> {
        validate_count(self.count)?;
        positive("fins.root_chord_m", self.root_chord_m)?;
        non_negative("fins.tip_chord_m", self.tip_chord_m)?;
        positive("fins.span_m", self.span_m)?;
        positive("fins.body_radius_m", self.body_radius_m)?;
        finite("fins.cant_angle_rad", self.cant_angle_rad)?;
        finite("fins.position_m", self.position_m)?;
        match self.sweep {
            Sweep::SquareTrailingEdge => {}
            Sweep::Length(length) => {
                finite("fins.sweep.length_m", length)?;
            }
            Sweep::Angle(angle) => {
                if angle.is_nan() || angle.abs() >= PI / 2.0 {
                    return Err(AeroError::OutOfRange {
                        parameter: "fins.sweep.angle_rad",
                        value: angle,
                        expected: "in (-pi/2, pi/2)",
                    });
                }
            }
        }
        Ok(())
    }

    /// The sweep length x_s, m.
    pub fn sweep_length_m(&self) -> f64 {
        match self.sweep {
            Sweep::SquareTrailingEdge => self.root_chord_m - self.tip_chord_m,
            Sweep::Length(length) => length,
            Sweep::Angle(angle) => angle.tan() * self.span_m,
        }
    }

    /// The derived quantities (V.53), (V.55).
    pub fn planform(&self) -> FinPlanform {
        let (cr, ct, s, r) = (
            self.root_chord_m,
            self.tip_chord_m,
            self.span_m,
            self.body_radius_m,
        );
        let sweep = self.sweep_length_m();
        let chord_sum = cr + ct;
        let area_m2 = chord_sum * s / 2.0;
        let tau = (s + r) / r;
        let taper = ct / cr;
        let roll_damping_interference = 1.0
            + ((tau - taper) / tau - (1.0 - taper) / (tau - 1.0) * tau.ln())
                / ((tau + 1.0) * (tau - taper) / 2.0
                    - (1.0 - taper) * (tau.powi(3) - 1.0) / (3.0 * (tau - 1.0)));
        FinPlanform {
            count: self.count,
            area_m2,
            aspect_ratio: 2.0 * s * s / area_m2,
            mid_chord_sweep_rad: ((sweep + 0.5 * ct - 0.5 * cr) / s).atan(),
            mean_chord_span_m: s / 3.0 * (cr + 2.0 * ct) / chord_sum,
            roll_constant_m4: ((cr + 3.0 * ct) * s.powi(3)
                + 4.0 * (cr + 2.0 * ct) * r * s * s
                + 6.0 * chord_sum * s * r * r)
                / 12.0,
            tau,
            lift_interference: 1.0 + 1.0 / tau,
            roll_damping_interference,
            roll_forcing_interference: roll_forcing_interference(tau),
            center_of_pressure_offset_m: sweep / 3.0 * (cr + 2.0 * ct) / chord_sum
                + (chord_sum - cr * ct / chord_sum) / 6.0,
            body_radius_m: r,
            cant_angle_rad: self.cant_angle_rad,
            section_lift_slope_per_rad: section_slope(self.airfoil),
        }
    }

    /// Axis coordinate of the centre of pressure, m.
    pub fn center_of_pressure_m(&self) -> f64 {
        self.position_m - self.planform().center_of_pressure_offset_m
    }
}

/// A set of `count` identical elliptical fins (half an ellipse of axes the
/// root chord and twice the span), spaced evenly round the body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EllipticalFins {
    /// Number of fins (at least 1).
    pub count: u32,
    /// Root chord, m.
    pub root_chord_m: f64,
    /// Span, m.
    pub span_m: f64,
    /// Cant angle of each fin, rad (sign as for [`TrapezoidalFins`]).
    pub cant_angle_rad: f64,
    /// Body radius at the fins, m.
    pub body_radius_m: f64,
    /// Axis coordinate of the root leading edge, m (positive towards the nose).
    pub position_m: f64,
    /// The airfoil's lift slope; `None` for flat plates (2π).
    pub airfoil: Option<AirfoilLift>,
}

impl EllipticalFins {
    /// Checks the geometry.
    pub fn validate(&self) -> Result<(), AeroError> {
        validate_count(self.count)?;
        positive("fins.root_chord_m", self.root_chord_m)?;
        positive("fins.span_m", self.span_m)?;
        positive("fins.body_radius_m", self.body_radius_m)?;
        finite("fins.cant_angle_rad", self.cant_angle_rad)?;
        finite("fins.position_m", self.position_m)?;
        Ok(())
    }

    /// The derived quantities (V.54), (V.55), from RocketPy's
    /// `EllipticalFins`: A_f = π C_r s/4, Γc = 0,
    /// Y_ma = s √(9π² − 64)/(3π), G = C_r s (3π s² + 32 r s + 12π r²)/48,
    /// CP 0.288 C_r behind the root leading edge, and K_d in three
    /// branches (s > r, s < r, s = r).
    pub fn planform(&self) -> FinPlanform {
        let (cr, s, r) = (self.root_chord_m, self.span_m, self.body_radius_m);
        let area_m2 = PI * cr / 2.0 * s / 2.0;
        let tau = (s + r) / r;
        FinPlanform {
            count: self.count,
            area_m2,
            aspect_ratio: 2.0 * s * s / area_m2,
            mid_chord_sweep_rad: 0.0,
            mean_chord_span_m: s / (3.0 * PI) * (9.0 * PI * PI - 64.0).sqrt(),
            roll_constant_m4: cr * s * (3.0 * PI * s * s + 32.0 * r * s + 12.0 * PI * r * r) / 48.0,
            tau,
            lift_interference: 1.0 + 1.0 / tau,
            roll_damping_interference: elliptical_roll_damping_interference(s, r),
            roll_forcing_interference: roll_forcing_interference(tau),
            center_of_pressure_offset_m: 0.288 * cr,
            body_radius_m: r,
            cant_angle_rad: self.cant_angle_rad,
            section_lift_slope_per_rad: section_slope(self.airfoil),
        }
    }

    /// Axis coordinate of the centre of pressure, m.
    pub fn center_of_pressure_m(&self) -> f64 {
        self.position_m - 0.288 * self.root_chord_m
    }
}

/// K_d of elliptical fins of span s on a body of radius r (V.55), the three
/// branches of RocketPy's `EllipticalFins`.
fn elliptical_roll_damping_interference(s: f64, r: f64) -> f64 {
    let r2 = r * r;
    if s > r {
        let root = (s * s - r2).sqrt();
        let numerator = r2
            * (2.0 * r2 * root * ((2.0 * s * root + 2.0 * s * s) / r).ln()
                - 2.0 * r2 * root * (2.0 * s).ln()
                + 2.0 * s.powi(3)
                - PI * r * s * s
                - 2.0 * r2 * s
                + PI * r.powi(3));
        1.0 + numerator / (2.0 * s * s * (s / 3.0 + PI * r / 4.0) * (s * s - r2))
    } else if s < r {
        let root = (r2 - s * s).sqrt();
        let numerator = r2
            * (2.0 * s.powi(3) - PI * s * s * r - 2.0 * s * r2
                + PI * r.powi(3)
                + 2.0 * r2 * root * (s / root).atan()
                - PI * r2 * root);
        1.0 - numerator / (2.0 * s * (r2 - s * s) * (s * s / 3.0 + PI * s * r / 4.0))
    } else {
        (28.0 - 3.0 * PI) / (4.0 + 3.0 * PI)
    }
}

fn section_slope(airfoil: Option<AirfoilLift>) -> f64 {
    airfoil.map_or(2.0 * PI, |lift| lift.lift_slope_per_rad)
}

fn validate_count(count: u32) -> Result<(), AeroError> {
    if count == 0 {
        return Err(AeroError::OutOfRange {
            parameter: "fins.count",
            value: 0.0,
            expected: "at least 1",
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reduced constants give the planform's CNα and roll moment, to
    /// round-off, on both sides of β's plateau, for a canted trapezoidal set
    /// on a body narrower than the reference and an elliptical one.
    #[test]
    fn constants_give_the_planforms_slope_and_roll_moment() {
        let trapezoidal = TrapezoidalFins {
            count: 4,
            root_chord_m: 0.12,
            tip_chord_m: 0.06,
            span_m: 0.11,
            sweep: Sweep::Length(0.03),
            cant_angle_rad: 0.02,
            body_radius_m: 0.05,
            position_m: -1.0,
            airfoil: None,
        }
        .planform();
        let elliptical = EllipticalFins {
            count: 3,
            root_chord_m: 0.12,
            span_m: 0.1,
            cant_angle_rad: -0.01,
            body_radius_m: 0.0635,
            position_m: -1.0,
            airfoil: Some(AirfoilLift::from_slope(5.5).unwrap()),
        }
        .planform();
        let reference_radius_m = 0.0635;
        for planform in [trapezoidal, elliptical] {
            let constants = planform.constants(reference_radius_m);
            for mach in [0.0, 0.3, 0.79, 0.9, 1.2, 2.5] {
                let (slope, roll) = constants.slope_and_roll_moment(mach, 250.0, 0.9, 3.0);
                let expected_slope = planform.normal_force_slope(mach, reference_radius_m);
                let expected_roll = planform.roll_moment_n_m(250.0, mach, 0.9, 3.0);
                assert!((slope - expected_slope).abs() <= 1e-14 * expected_slope.abs());
                assert!((roll - expected_roll).abs() <= 1e-13 * expected_roll.abs());
            }
        }
    }
}
