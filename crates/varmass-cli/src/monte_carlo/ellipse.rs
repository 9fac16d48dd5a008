//! What the landing plot of [`plots`](super::plots) computes: the
//! covariance of points in the plane by running sums ([`PlaneMoments`]),
//! its k-σ ellipses ([`Ellipse`]), and a bounded, evenly thinned sample of
//! the points offered ([`Kept`]).

/// Items offered one by one, of which at most [`Kept::LIMIT`] are kept:
/// every one until the limit, then every second one, every fourth, ...
#[derive(Debug, Clone)]
pub struct Kept<T> {
    items: Vec<T>,
    stride: u64,
    seen: u64,
}

impl<T> Default for Kept<T> {
    fn default() -> Self {
        Self {
            items: Vec::new(),
            stride: 1,
            seen: 0,
        }
    }
}

impl<T> Kept<T> {
    /// Most items kept.
    pub const LIMIT: usize = 20_000;

    /// Offers one item.
    pub fn push(&mut self, item: T) {
        if self.seen % self.stride == 0 {
            self.items.push(item);
            if self.items.len() >= Self::LIMIT {
                let mut index = 0;
                self.items.retain(|_| {
                    index += 1;
                    index % 2 == 1
                });
                self.stride *= 2;
            }
        }
        self.seen += 1;
    }

    /// The items kept, in the order offered.
    pub fn items(&self) -> &[T] {
        &self.items
    }
}

/// Running mean and covariance of points in the plane (Welford's updates).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PlaneMoments {
    /// Number of points.
    pub count: u64,
    /// Their mean.
    pub mean: (f64, f64),
    /// Sums of the products of the offsets from the running mean: xx, xy, yy.
    sums: [f64; 3],
}

impl PlaneMoments {
    /// Adds the point (x, y).
    pub fn add(&mut self, x: f64, y: f64) {
        self.count += 1;
        let count = self.count as f64;
        let (off_x, off_y) = (x - self.mean.0, y - self.mean.1);
        self.mean.0 += off_x / count;
        self.mean.1 += off_y / count;
        self.sums[0] += off_x * (x - self.mean.0);
        self.sums[1] += off_x * (y - self.mean.1);
        self.sums[2] += off_y * (y - self.mean.1);
    }

    /// The sample covariance `[[xx, xy], [xy, yy]]` (divisor n − 1); `None`
    /// below two points.
    pub fn covariance(&self) -> Option<[[f64; 2]; 2]> {
        (self.count >= 2).then(|| {
            let d = (self.count - 1) as f64;
            let [xx, xy, yy] = self.sums.map(|s| s / d);
            [[xx, xy], [xy, yy]]
        })
    }
}

/// An ellipse of points at one Mahalanobis distance from a mean.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipse {
    /// Its centre.
    pub centre: (f64, f64),
    /// Half its longest diameter.
    pub semi_major: f64,
    /// Half its shortest diameter.
    pub semi_minor: f64,
    /// The angle of the long axis from the x axis towards the y axis,
    /// radians in (−π/2, π/2].
    pub angle: f64,
}

impl Ellipse {
    /// The points at Mahalanobis distance `k` from `centre` under
    /// `covariance`: semi-axes k√λ along the covariance's eigenvectors (λ
    /// its eigenvalues). `None` for a covariance that is not positive
    /// semi-definite or not finite.
    pub fn of_covariance(centre: (f64, f64), covariance: [[f64; 2]; 2], k: f64) -> Option<Self> {
        let [[a, b], [_, c]] = covariance;
        let half_trace = 0.5 * (a + c);
        let radius = (0.25 * (a - c) * (a - c) + b * b).sqrt();
        let (major, minor) = (half_trace + radius, half_trace - radius);
        if !(major.is_finite() && minor >= -1e-12 * major.abs()) {
            return None;
        }
        let mut angle = 0.5 * (2.0 * b).atan2(a - c);
        if angle <= -std::f64::consts::FRAC_PI_2 {
            angle += std::f64::consts::PI;
        }
        Some(Self {
            centre,
            semi_major: k * major.max(0.0).sqrt(),
            semi_minor: k * minor.max(0.0).sqrt(),
            angle,
        })
    }

    /// `count` points round it, the first repeated at the end.
    pub fn outline(&self, count: usize) -> Vec<(f64, f64)> {
        let (sin, cos) = self.angle.sin_cos();
        (0..=count)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / count.max(1) as f64;
                let (u, v) = (self.semi_major * t.cos(), self.semi_minor * t.sin());
                (
                    self.centre.0 + u * cos - v * sin,
                    self.centre.1 + u * sin + v * cos,
                )
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tolerance: f64) -> bool {
        (a - b).abs() <= tolerance * b.abs().max(1.0)
    }

    #[test]
    fn ellipse_of_a_diagonal_covariance_lies_along_the_axes() {
        let e = Ellipse::of_covariance((1.0, -2.0), [[4.0, 0.0], [0.0, 1.0]], 2.0).unwrap();
        assert!(close(e.semi_major, 4.0, 1e-14), "{e:?}");
        assert!(close(e.semi_minor, 2.0, 1e-14), "{e:?}");
        assert!(e.angle.abs() < 1e-15, "{e:?}");
        let tall = Ellipse::of_covariance((0.0, 0.0), [[1.0, 0.0], [0.0, 9.0]], 1.0).unwrap();
        assert!(close(tall.semi_major, 3.0, 1e-14) && close(tall.semi_minor, 1.0, 1e-14));
        assert!(
            close(tall.angle, std::f64::consts::FRAC_PI_2, 1e-14),
            "{tall:?}"
        );
    }

    #[test]
    fn ellipse_of_a_correlated_covariance_has_its_eigen_axes() {
        // [[2.5, 1.5], [1.5, 2.5]]: eigenvalues 4 along (1, 1), 1 along (1, −1).
        let e = Ellipse::of_covariance((0.0, 0.0), [[2.5, 1.5], [1.5, 2.5]], 3.0).unwrap();
        assert!(close(e.semi_major, 6.0, 1e-14), "{e:?}");
        assert!(close(e.semi_minor, 3.0, 1e-14), "{e:?}");
        assert!(close(e.angle, std::f64::consts::FRAC_PI_4, 1e-14), "{e:?}");
        // A negative correlation tilts it the other way.
        let n = Ellipse::of_covariance((0.0, 0.0), [[2.5, -1.5], [-1.5, 2.5]], 1.0).unwrap();
        assert!(close(n.angle, -std::f64::consts::FRAC_PI_4, 1e-14), "{n:?}");
    }

    #[test]
    fn ellipse_outline_points_are_at_mahalanobis_distance_k() {
        let covariance = [[900.0, -240.0], [-240.0, 400.0]];
        let centre = (12.0, 650.0);
        let k = 2.0;
        let e = Ellipse::of_covariance(centre, covariance, k).unwrap();
        let [[a, b], [_, c]] = covariance;
        let determinant = a * c - b * b;
        for (x, y) in e.outline(36) {
            let (dx, dy) = (x - centre.0, y - centre.1);
            // d² = [dx dy] Σ⁻¹ [dx dy]ᵀ
            let d2 = (c * dx * dx - 2.0 * b * dx * dy + a * dy * dy) / determinant;
            assert!(
                close(d2.sqrt(), k, 1e-12),
                "distance {} at ({x}, {y})",
                d2.sqrt()
            );
        }
    }

    #[test]
    fn ellipse_refuses_a_covariance_that_is_not_one() {
        assert!(Ellipse::of_covariance((0.0, 0.0), [[1.0, 2.0], [2.0, 1.0]], 1.0).is_none());
        assert!(Ellipse::of_covariance((0.0, 0.0), [[f64::NAN, 0.0], [0.0, 1.0]], 1.0).is_none());
    }

    #[test]
    fn plane_moments_give_the_sample_covariance() {
        let points = [(1.0, 2.0), (3.0, 1.0), (4.0, 7.0), (-2.0, 0.5), (0.0, -1.0)];
        let mut m = PlaneMoments::default();
        for &(x, y) in &points {
            m.add(x, y);
        }
        let n = points.len() as f64;
        let mx = points.iter().map(|p| p.0).sum::<f64>() / n;
        let my = points.iter().map(|p| p.1).sum::<f64>() / n;
        let cov = |f: &dyn Fn(&(f64, f64)) -> f64| points.iter().map(f).sum::<f64>() / (n - 1.0);
        let xx = cov(&|p| (p.0 - mx) * (p.0 - mx));
        let xy = cov(&|p| (p.0 - mx) * (p.1 - my));
        let yy = cov(&|p| (p.1 - my) * (p.1 - my));
        let c = m.covariance().unwrap();
        assert!(close(m.mean.0, mx, 1e-15) && close(m.mean.1, my, 1e-15));
        for (got, want) in [(c[0][0], xx), (c[0][1], xy), (c[1][0], xy), (c[1][1], yy)] {
            assert!(close(got, want, 1e-14), "{got} against {want}");
        }
        let mut one = PlaneMoments::default();
        one.add(1.0, 1.0);
        assert!(one.covariance().is_none());
    }

    #[test]
    fn kept_stays_bounded_and_evenly_spaced() {
        let mut kept = Kept::default();
        let offered = 3 * Kept::<u64>::LIMIT as u64 + 17;
        for i in 0..offered {
            kept.push(i);
        }
        let items = kept.items();
        assert!(items.len() < Kept::<u64>::LIMIT && items.len() >= Kept::<u64>::LIMIT / 4);
        let stride = items[1] - items[0];
        assert!(stride > 1);
        assert!(items.windows(2).all(|w| w[1] - w[0] == stride));
        assert_eq!(items[0], 0);
        assert!(offered - items[items.len() - 1] <= stride);
    }
}
