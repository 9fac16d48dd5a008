//! BATES grains ([`BatesGrains`]): N hollow cylinders whose bore and both
//! faces burn back at one rate, theory §9.1 (V.33)–(V.35), (V.39).
//!
//! RocketPy integrates the regression dR_i/dt = −V̇/A_b, dh/dt = −2 dR_i/dt
//! with LSODA. With the burnt depth s, R_i = R_i0 + s and h = h0 − 2s, the
//! grain's volume V(s) = π(R_o² − R_i²) h has dV/ds = −A_b, so the ODE is
//! exactly V(s(t)) = V0 · m_p(t)/m_p0: varmass solves that cubic for s
//! ([`BatesGrains::burnt_depth_m`], Newton's method kept inside a bracket),
//! which is the ODE's solution to round-off, with no integration error.

use std::f64::consts::PI;

use crate::model::ModelError;

/// The grains of a solid motor: `count` identical BATES grains (hollow
/// cylinders, inhibited nowhere) of one density, stacked along the motor
/// axis `separation_m` apart, their common centre at `position_m` (motor
/// coordinate along the axis). Fields are RocketPy's `grain_*` arguments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatesGrains {
    /// Number of grains N (>= 1).
    pub count: u32,
    /// Propellant density ρ, kg/m³.
    pub density_kg_m3: f64,
    /// Outer radius R_o, m.
    pub outer_radius_m: f64,
    /// Bore radius at ignition R_i0, m (0 <= R_i0 < R_o).
    pub initial_inner_radius_m: f64,
    /// Height of one grain at ignition h0, m.
    pub initial_height_m: f64,
    /// Gap between neighbouring grains, m (>= 0).
    pub separation_m: f64,
    /// The grains' centre (their centre of mass) along the motor axis, m.
    pub position_m: f64,
}

/// The grains at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrainState {
    /// Depth burnt into every surface, s, m.
    pub burnt_depth_m: f64,
    /// Bore radius R_i = R_i0 + s, m.
    pub inner_radius_m: f64,
    /// Height of each grain h = h0 − 2s, m.
    pub height_m: f64,
    /// Mass of all grains N ρ π (R_o² − R_i²) h, kg.
    pub mass_kg: f64,
    /// Burning area of all grains N · 2π(R_o² − R_i² + R_i h), m².
    pub burn_area_m2: f64,
}

impl BatesGrains {
    /// Checks the parameters: N >= 1, ρ, R_o, h0 > 0, 0 <= R_i0 < R_o,
    /// separation >= 0, all finite.
    pub fn validate(&self) -> Result<(), ModelError> {
        let positive = |name: &str, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(ModelError::OutOfRange {
                    parameter: format!("grains.{name}"),
                    value,
                    expected: "positive and finite",
                })
            }
        };
        if self.count == 0 {
            return Err(ModelError::OutOfRange {
                parameter: "grains.count".into(),
                value: 0.0,
                expected: "at least 1",
            });
        }
        positive("density_kg_m3", self.density_kg_m3)?;
        positive("outer_radius_m", self.outer_radius_m)?;
        positive("initial_height_m", self.initial_height_m)?;
        let inner = self.initial_inner_radius_m;
        if !(inner.is_finite() && inner >= 0.0 && inner < self.outer_radius_m) {
            return Err(ModelError::OutOfRange {
                parameter: "grains.initial_inner_radius_m".into(),
                value: inner,
                expected: "finite, >= 0 and below grains.outer_radius_m",
            });
        }
        if !(self.separation_m.is_finite() && self.separation_m >= 0.0) {
            return Err(ModelError::OutOfRange {
                parameter: "grains.separation_m".into(),
                value: self.separation_m,
                expected: "finite and >= 0",
            });
        }
        if !self.position_m.is_finite() {
            return Err(ModelError::OutOfRange {
                parameter: "grains.position_m".into(),
                value: self.position_m,
                expected: "finite",
            });
        }
        Ok(())
    }

    /// Volume of one grain burnt to depth `s_m`, m³: π(R_o² − (R_i0+s)²)(h0 − 2s).
    #[inline]
    pub fn grain_volume_m3(&self, s_m: f64) -> f64 {
        let inner = self.initial_inner_radius_m + s_m;
        PI * (self.outer_radius_m * self.outer_radius_m - inner * inner)
            * (self.initial_height_m - 2.0 * s_m)
    }

    /// Burning area of one grain at depth `s_m`, m²: bore and both faces,
    /// A_b = 2π(R_o² − R_i² + R_i h) (V.33); it is −dV/ds.
    #[inline]
    pub fn grain_burn_area_m2(&self, s_m: f64) -> f64 {
        let inner = self.initial_inner_radius_m + s_m;
        let height = self.initial_height_m - 2.0 * s_m;
        2.0 * PI * (self.outer_radius_m * self.outer_radius_m - inner * inner + inner * height)
    }

    /// The propellant mass at ignition, m_p0 = N ρ π (R_o² − R_i0²) h0, kg (V.33).
    pub fn initial_mass_kg(&self) -> f64 {
        f64::from(self.count) * self.density_kg_m3 * self.grain_volume_m3(0.0)
    }

    /// The depth at which the grains are gone, m: the web R_o − R_i0 or half
    /// the height h0/2, whichever is burnt through first; V = 0 there (V.34).
    pub fn burnout_depth_m(&self) -> f64 {
        (self.outer_radius_m - self.initial_inner_radius_m).min(0.5 * self.initial_height_m)
    }

    /// The depth s at which the grains hold `fraction` (in [0, 1], clamped)
    /// of their initial mass, m: the root of V(s) = fraction · V(0) on
    /// [0, s_max] (V.34), by Newton's method kept inside [`lower_m`,
    /// `upper_m`] (a bracket of the root, such as the depths at the thrust
    /// curve's neighbouring points; pass 0 and s_max when there is none).
    /// V decreases strictly on [0, s_max], so the root is unique.
    pub fn burnt_depth_m(&self, fraction: f64, lower_m: f64, upper_m: f64) -> f64 {
        let s_max = self.burnout_depth_m();
        let fraction = fraction.clamp(0.0, 1.0);
        if fraction >= 1.0 {
            return 0.0;
        }
        if fraction <= 0.0 {
            return s_max;
        }
        let target = fraction * self.grain_volume_m3(0.0);
        let (mut lo, mut hi) = (lower_m.max(0.0), upper_m.min(s_max));
        if lo >= hi || self.grain_volume_m3(lo) < target || self.grain_volume_m3(hi) > target {
            (lo, hi) = (0.0, s_max);
        }
        // Start from the linear interpolation of V between the bracket ends.
        let (v_lo, v_hi) = (self.grain_volume_m3(lo), self.grain_volume_m3(hi));
        let mut s = if v_lo > v_hi {
            lo + (hi - lo) * (v_lo - target) / (v_lo - v_hi)
        } else {
            0.5 * (lo + hi)
        };
        for _ in 0..100 {
            let residual = self.grain_volume_m3(s) - target;
            if residual > 0.0 {
                lo = s;
            } else if residual < 0.0 {
                hi = s;
            } else {
                return s;
            }
            let slope = -self.grain_burn_area_m2(s);
            let mut next = s - residual / slope;
            if !(next > lo && next < hi) {
                next = 0.5 * (lo + hi);
            }
            if (next - s).abs() <= 4.0 * f64::EPSILON * s_max
                || hi - lo <= 4.0 * f64::EPSILON * s_max
            {
                return next;
            }
            s = next;
        }
        s
    }

    /// The grains at depth `s_m` (clamped to [0, s_max]).
    pub fn state_at_depth(&self, s_m: f64) -> GrainState {
        let s = s_m.clamp(0.0, self.burnout_depth_m());
        let count = f64::from(self.count);
        GrainState {
            burnt_depth_m: s,
            inner_radius_m: self.initial_inner_radius_m + s,
            height_m: self.initial_height_m - 2.0 * s,
            mass_kg: (count * self.density_kg_m3 * self.grain_volume_m3(s)).max(0.0),
            burn_area_m2: (count * self.grain_burn_area_m2(s)).max(0.0),
        }
    }

    /// Σ_k d_k² over the grains' centres about their common centre, m²,
    /// with d_k = (k − (N−1)/2)(h0 + separation): (h0 + gap)² N(N² − 1)/12.
    /// RocketPy keeps the centres where they were at ignition.
    pub fn spacing_sum_m2(&self) -> f64 {
        let n = f64::from(self.count);
        let pitch = self.initial_height_m + self.separation_m;
        pitch * pitch * n * (n * n - 1.0) / 12.0
    }

    /// The grains' inertia about their common centre, (transverse I11 = I22,
    /// axial I33), kg m², for the state `state` (V.35, RocketPy's formula):
    /// I11 = N m_g[(R_o² + R_i²)/4 + h²/12] + m_g Σ d_k², I33 = ½ m_p (R_o² + R_i²),
    /// m_g = m_p / N.
    pub fn inertia_kg_m2(&self, state: &GrainState) -> (f64, f64) {
        let n = f64::from(self.count);
        let grain_mass = state.mass_kg / n;
        let radii =
            self.outer_radius_m * self.outer_radius_m + state.inner_radius_m * state.inner_radius_m;
        let transverse = n * grain_mass * (radii / 4.0 + state.height_m * state.height_m / 12.0)
            + grain_mass * self.spacing_sum_m2();
        (transverse, 0.5 * state.mass_kg * radii)
    }

    /// The derivative of [`inertia_kg_m2`](Self::inertia_kg_m2) with
    /// respect to the propellant mass at `state`, (dI11/dm_p, dI33/dm_p),
    /// m²: (V.35) differentiated along the regression by the chain rule,
    /// dI/dm_p = (dI/ds) / (dm_p/ds) with dm_p/ds = −ρ A_b (V.33) and
    /// dR_i/ds = 1, dh/ds = −2:
    /// dI11/ds = (dm_p/ds)[(R_o² + R_i²)/4 + h²/12 + Σd²/N] + m_p (R_i/2 − h/3),
    /// dI33/ds = ½ (dm_p/ds)(R_o² + R_i²) + m_p R_i.
    /// This is (V.61)'s dI_own,p/dm. Axes: the grains' principal axes about
    /// their common centre (1, 2 transverse, 3 along the motor's axis).
    /// Zero when no surface burns (A_b = 0, where m_p does not change).
    pub fn inertia_mass_derivative_m2(&self, state: &GrainState) -> (f64, f64) {
        let mass_rate = -self.density_kg_m3 * state.burn_area_m2; // dm_p/ds, kg/m
        if mass_rate == 0.0 {
            return (0.0, 0.0);
        }
        let n = f64::from(self.count);
        let inner = state.inner_radius_m;
        let radii = self.outer_radius_m * self.outer_radius_m + inner * inner;
        let d_transverse = mass_rate
            * (radii / 4.0 + state.height_m * state.height_m / 12.0 + self.spacing_sum_m2() / n)
            + state.mass_kg * (inner / 2.0 - state.height_m / 3.0);
        let d_axial = 0.5 * mass_rate * radii + state.mass_kg * inner;
        (d_transverse / mass_rate, d_axial / mass_rate)
    }
}
