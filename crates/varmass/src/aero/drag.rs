//! Drag coefficient against Mach number, and the axial drag it gives,
//! (V.59) of theory §9.3.

use super::error::{finite, AeroError};

/// C_d(M): a constant, or a table interpolated linearly and held constant
/// beyond its ends (RocketPy's `Function` with linear interpolation and
/// constant extrapolation, as a headerless two-column CSV gives it).
#[derive(Debug, Clone, PartialEq)]
pub struct DragCurve {
    /// (Mach, C_d) points, Mach strictly increasing; one point is a constant.
    points: Vec<(f64, f64)>,
    /// (points − 1) / (last Mach − first Mach): the segment of an evenly
    /// spaced table at a glance (a first guess, checked; 0 for one point).
    segments_per_mach: f64,
}

impl DragCurve {
    /// A drag coefficient that does not depend on Mach.
    pub fn constant(drag_coefficient: f64) -> Result<Self, AeroError> {
        finite("drag_coefficient", drag_coefficient)?;
        Ok(Self {
            points: vec![(0.0, drag_coefficient)],
            segments_per_mach: 0.0,
        })
    }

    /// A table of (Mach, C_d) points, Mach strictly increasing, all finite.
    pub fn table(points: Vec<(f64, f64)>) -> Result<Self, AeroError> {
        if points.is_empty() {
            return Err(AeroError::BadTable {
                parameter: "drag_curve",
                reason: "needs at least one (Mach, drag coefficient) point",
            });
        }
        if points.iter().any(|(m, c)| !m.is_finite() || !c.is_finite())
            || points.windows(2).any(|w| w[1].0 <= w[0].0)
        {
            return Err(AeroError::BadTable {
                parameter: "drag_curve",
                reason: "Mach numbers must be finite and strictly increasing, coefficients finite",
            });
        }
        let span = points[points.len() - 1].0 - points[0].0;
        let segments_per_mach = if span > 0.0 {
            (points.len() - 1) as f64 / span
        } else {
            0.0
        };
        Ok(Self {
            points,
            segments_per_mach,
        })
    }

    /// The same curve with every C_d multiplied by `factor` (RocketPy's
    /// `power_off_drag`/`power_on_drag` factors of its Monte Carlo): the
    /// drag (V.59) scales by it at every Mach number.
    pub fn scaled(&self, factor: f64) -> Result<Self, AeroError> {
        finite("drag_factor", factor)?;
        Ok(Self {
            points: self.points.iter().map(|&(m, c)| (m, c * factor)).collect(),
            segments_per_mach: self.segments_per_mach,
        })
    }

    /// The table's points.
    pub fn points(&self) -> &[(f64, f64)] {
        &self.points
    }

    /// C_d at Mach `mach`: linear between points, the end values beyond
    /// them. Allocates nothing. The segment is guessed as if the points were
    /// evenly spaced and checked (moved by up to two points), with a binary
    /// search when that fails: the segment is the one holding `mach` in any
    /// case.
    #[inline]
    pub fn drag_coefficient(&self, mach: f64) -> f64 {
        let points = &self.points;
        let n = points.len();
        let (first, last) = (points[0], points[n - 1]);
        if n == 1 || mach <= first.0 {
            return first.1;
        }
        if mach >= last.0 {
            return last.1;
        }
        // The segment [low, low + 1] with points[low].0 <= mach < points[low + 1].0.
        let guess = ((mach - first.0) * self.segments_per_mach) as usize;
        let mut low = guess.min(n - 2);
        for _ in 0..2 {
            if points[low].0 > mach {
                low -= 1;
            } else if points[low + 1].0 <= mach {
                low += 1;
            }
        }
        if !(points[low].0 <= mach && mach < points[low + 1].0) {
            // (A NaN Mach number falls through to here, and gives NaN.)
            low = points
                .partition_point(|&(m, _)| m <= mach)
                .saturating_sub(1);
        }
        let (low, high) = (points[low], points[low + 1]);
        low.1 + (high.1 - low.1) * (mach - low.0) / (high.0 - low.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The segment guessed from the mean spacing is the one a binary search
    /// finds, on an even table and on an uneven one, at the nodes and
    /// between them.
    #[test]
    fn the_guessed_segment_is_the_searched_one() {
        let even: Vec<(f64, f64)> = (0..200)
            .map(|i| (0.01 * f64::from(i + 1), (f64::from(i) * 0.37).sin()))
            .collect();
        let uneven: Vec<(f64, f64)> = (0..60)
            .map(|i| {
                let x = f64::from(i) / 59.0;
                (3.0 * x * x * x + 0.1 * x, (f64::from(i) * 1.3).cos())
            })
            .collect();
        for points in [even, uneven] {
            let curve = DragCurve::table(points.clone()).unwrap();
            let (first, last) = (points[0].0, points[points.len() - 1].0);
            for k in 0..=5000 {
                let mach = first - 0.1 + (last - first + 0.2) * f64::from(k) / 5000.0;
                let expected = if mach <= first {
                    points[0].1
                } else if mach >= last {
                    points[points.len() - 1].1
                } else {
                    let upper = points.partition_point(|&(m, _)| m <= mach);
                    let (low, high) = (points[upper - 1], points[upper]);
                    low.1 + (high.1 - low.1) * (mach - low.0) / (high.0 - low.0)
                };
                assert_eq!(curve.drag_coefficient(mach), expected, "at {mach}");
            }
            for &(mach, cd) in &points {
                assert_eq!(curve.drag_coefficient(mach), cd);
            }
        }
        assert!(DragCurve::table(vec![(0.0, 0.4), (1.0, 0.5)])
            .unwrap()
            .drag_coefficient(f64::NAN)
            .is_nan());
        assert_eq!(
            DragCurve::constant(0.3).unwrap().drag_coefficient(f64::NAN),
            0.3
        );
    }
}
