//! A round planet: central gravity with an optional J2 term, altitude above
//! a sphere, launch sites, downrange distance, flight-path angle and the
//! osculating orbit.
//!
//! **Frame.** Everything here is in the planet-centred inertial frame: the
//! origin at the planet's centre, z along its rotation axis (north), x
//! through the meridian of longitude 0 at t = 0 s, y completing a
//! right-handed triad. The planet turns about z at
//! [`Planet::rotation_rate_rad_s`], so the meridian of longitude λ lies at
//! the inertial angle λ + ω t. With a planet, positions are *not* the
//! flat-Earth coordinates of the rest of [`crate::model`] (where z is the
//! altitude): the altitude is |r| − R.
//!
//! **Equations** (numbered as in the project's `docs/theory.md`, section
//! "Equations added by varmass"):
//! - (V.1) gravity per unit mass, g = −μ r / r³ plus the J2 term
//!   −(3/2) J2 μ R² / r⁵ [x (1 − 5 z²/r²), y (1 − 5 z²/r²), z (3 − 5 z²/r²)],
//!   the gradient of the potential U = −μ/r + μ J2 R² (3 z²/r² − 1) / (2 r³);
//! - (V.2) a launch site (latitude φ, longitude λ, altitude h) at time t is
//!   r = (R + h) û with û = [cos φ cos λ', cos φ sin λ', sin φ], λ' = λ + ω t;
//!   a launch of speed V at azimuth A (from north, clockwise seen from
//!   above, so 90° is east) and flight-path angle γ (above the local
//!   horizontal) has the velocity relative to the ground
//!   V [cos γ (sin A ê + cos A n̂) + sin γ û], ê = [−sin λ', cos λ', 0],
//!   n̂ = [−sin φ cos λ', −sin φ sin λ', cos φ]; the inertial velocity adds
//!   ω × r when the launch is from the turning ground;
//! - (V.3) the altitude h = |r| − R above the sphere, the downrange distance
//!   R θ along the great circle (θ the angle between the two points seen
//!   from the centre, in the planet-fixed frame), and the flight-path angle
//!   γ = asin(r·v / (|r| |v|));
//! - (V.4) the osculating orbit of (r, v): the specific energy
//!   ε = |v|²/2 − μ/|r|, the semi-major axis a = −μ/(2ε), the angular
//!   momentum h = r × v, the eccentricity vector e = v × h / μ − r/|r|, the
//!   perigee radius r_p = a(1 − e) = p/(1 + e) (p = |h|²/μ, the form used,
//!   exact also for parabolas and hyperbolas) and, for a bound orbit
//!   (ε < 0), the apogee radius r_a = a(1 + e).
//!
//! Angles of the public API are in degrees where a person writes them (a
//! site's latitude and longitude, a launch azimuth and flight-path angle)
//! and in radians where they come out of a computation, each with its unit
//! in the name.

use super::error::{finite, non_negative, positive, ModelError};
use crate::math::Vec3;

/// The Earth's gravitational parameter μ (WGS 84, atmosphere included), m³/s².
pub const EARTH_MU_M3_S2: f64 = 3.986_004_418e14;
/// The Earth's equatorial radius (WGS 84), m: the sphere of
/// [`Planet::earth`] and the reference radius of its J2.
pub const EARTH_EQUATORIAL_RADIUS_M: f64 = 6_378_137.0;
/// The Earth's mean radius (IUGG), m: [`Planet::earth_mean_sphere`].
pub const EARTH_MEAN_RADIUS_M: f64 = 6_371_008.8;
/// The Earth's second zonal harmonic J2 (EGM 2008, unnormalised), for the
/// reference radius [`EARTH_EQUATORIAL_RADIUS_M`].
pub const EARTH_J2: f64 = 1.082_626_68e-3;
/// The Earth's rotation rate (WGS 84), rad/s.
pub const EARTH_ROTATION_RATE_RAD_S: f64 = 7.292_115_9e-5;

/// A round planet: a sphere of radius R whose gravity is central (μ) with
/// an optional J2 term, turning about the inertial z axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Planet {
    /// Gravitational parameter μ = G M, m³/s² (> 0).
    pub mu_m3_s2: f64,
    /// Radius R of the sphere, m (> 0): altitudes are above it, and it is
    /// the reference radius of [`Self::j2`].
    pub radius_m: f64,
    /// Second zonal harmonic J2 (dimensionless, >= 0); 0 for a purely
    /// central field.
    pub j2: f64,
    /// Rotation rate ω about +z, rad/s (finite; 0 for a planet at rest).
    pub rotation_rate_rad_s: f64,
}

impl Planet {
    /// The Earth as a sphere of the WGS 84 equatorial radius 6378137 m, with
    /// μ = 3.986004418e14 m³/s², J2 = 1.08262668e-3 and ω = 7.2921159e-5
    /// rad/s. The equatorial radius is the reference radius of the J2
    /// coefficient and the usual one for perigee and apogee altitudes; the
    /// sphere lies up to 21.4 km above the WGS 84 ellipsoid near the poles
    /// (the altitude there reads that much too low).
    pub fn earth() -> Self {
        Self {
            mu_m3_s2: EARTH_MU_M3_S2,
            radius_m: EARTH_EQUATORIAL_RADIUS_M,
            j2: EARTH_J2,
            rotation_rate_rad_s: EARTH_ROTATION_RATE_RAD_S,
        }
    }

    /// The Earth as [`Self::earth`] but on the sphere of the mean radius
    /// 6371008.8 m (within ±14.3 km of the ellipsoid everywhere); the J2
    /// coefficient is rescaled to that radius, J2 (R_e / R_mean)², so that
    /// the field is the same.
    pub fn earth_mean_sphere() -> Self {
        let ratio = EARTH_EQUATORIAL_RADIUS_M / EARTH_MEAN_RADIUS_M;
        Self {
            radius_m: EARTH_MEAN_RADIUS_M,
            j2: EARTH_J2 * ratio * ratio,
            ..Self::earth()
        }
    }

    /// A non-rotating sphere with a purely central field.
    pub fn spherical(mu_m3_s2: f64, radius_m: f64) -> Self {
        Self {
            mu_m3_s2,
            radius_m,
            j2: 0.0,
            rotation_rate_rad_s: 0.0,
        }
    }

    /// Checks the parameters; errors name them under `p` (such as `planet`).
    pub fn validate(&self, p: &str) -> Result<(), ModelError> {
        positive(format!("{p}.mu_m3_s2"), self.mu_m3_s2)?;
        positive(format!("{p}.radius_m"), self.radius_m)?;
        non_negative(format!("{p}.j2"), self.j2)?;
        finite(format!("{p}.rotation_rate_rad_s"), self.rotation_rate_rad_s)
    }

    /// The rotation vector ω ẑ, rad/s.
    #[inline]
    pub fn rotation_rad_s(&self) -> Vec3 {
        Vec3::new(0.0, 0.0, self.rotation_rate_rad_s)
    }

    /// The velocity ω × r of the planet's surface (or of air turning with
    /// it) at the inertial position r, m/s.
    #[inline]
    pub fn rotation_velocity_m_s(&self, position_m: &Vec3) -> Vec3 {
        let w = self.rotation_rate_rad_s;
        Vec3::new(-w * position_m.y, w * position_m.x, 0.0)
    }

    /// The altitude |r| − R above the sphere (V.3), m.
    #[inline]
    pub fn altitude_m(&self, position_m: &Vec3) -> f64 {
        position_m.norm() - self.radius_m
    }

    /// The gravitational acceleration at r (V.1), m/s²: −μ r/r³ plus the J2
    /// term (see [`central_gravity_m_s2`]).
    #[inline]
    pub fn gravity_m_s2(&self, position_m: &Vec3) -> Vec3 {
        central_gravity_m_s2(self.mu_m3_s2, self.radius_m, self.j2, position_m)
    }

    /// The gravitational potential per unit mass at r (V.1), J/kg (m²/s²),
    /// zero at infinity.
    #[inline]
    pub fn potential_j_kg(&self, position_m: &Vec3) -> f64 {
        central_potential_j_kg(self.mu_m3_s2, self.radius_m, self.j2, position_m)
    }

    /// The inertial position r at time t (s) as seen in the planet-fixed
    /// frame (the inertial frame turned back by ω t about z), m.
    pub fn to_planet_fixed(&self, t_s: f64, position_m: &Vec3) -> Vec3 {
        let (s, c) = (-self.rotation_rate_rad_s * t_s).sin_cos();
        Vec3::new(
            c * position_m.x - s * position_m.y,
            s * position_m.x + c * position_m.y,
            position_m.z,
        )
    }

    /// The site under (or above) the inertial position r at time t:
    /// latitude and longitude of the planet-fixed direction (longitude in
    /// (−180°, 180°]) and the altitude above the sphere (V.2 inverted).
    pub fn site_at(&self, t_s: f64, position_m: &Vec3) -> LaunchSite {
        let fixed = self.to_planet_fixed(t_s, position_m);
        let r = fixed.norm();
        LaunchSite {
            latitude_deg: (fixed.z / r).clamp(-1.0, 1.0).asin().to_degrees(),
            longitude_deg: fixed.y.atan2(fixed.x).to_degrees(),
            altitude_m: r - self.radius_m,
        }
    }

    /// The inertial position and velocity (m, m/s) of a launch (V.2) from
    /// `site` at time `t_s`: the site's point, and the launch velocity
    /// relative to the ground plus, with [`Launch::from_turning_ground`],
    /// the ground's own velocity ω × r.
    pub fn launch_state(
        &self,
        site: &LaunchSite,
        launch: &Launch,
        t_s: f64,
    ) -> Result<(Vec3, Vec3), ModelError> {
        self.validate("planet")?;
        site.validate("launch_site", self.radius_m)?;
        launch.validate("launch")?;
        finite("launch.t_s", t_s)?;
        let frame = LocalFrame::at(self, site, t_s);
        let position_m = frame.up * (self.radius_m + site.altitude_m);
        let (sa, ca) = launch.azimuth_deg.to_radians().sin_cos();
        let (sg, cg) = launch.flight_path_angle_deg.to_radians().sin_cos();
        let relative =
            (frame.east * (cg * sa) + frame.north * (cg * ca) + frame.up * sg) * launch.speed_m_s;
        let velocity_m_s = if launch.from_turning_ground {
            relative + self.rotation_velocity_m_s(&position_m)
        } else {
            relative
        };
        Ok((position_m, velocity_m_s))
    }

    /// The azimuth (deg from north, clockwise, in [0, 360)) and flight-path
    /// angle (deg above the local horizontal) of the velocity `velocity_m_s`
    /// at the inertial position r, both relative to the local horizon: the
    /// inverse of the direction part of [`Self::launch_state`] for a
    /// velocity given relative to the ground (subtract ω × r first from an
    /// inertial velocity launched from the turning ground). At a pole the
    /// azimuth is measured from the meridian of the position's longitude.
    pub fn heading_deg(&self, t_s: f64, position_m: &Vec3, velocity_m_s: &Vec3) -> (f64, f64) {
        let site = self.site_at(t_s, position_m);
        let frame = LocalFrame::at(self, &site, t_s);
        let (e, n, u) = (
            velocity_m_s.dot(&frame.east),
            velocity_m_s.dot(&frame.north),
            velocity_m_s.dot(&frame.up),
        );
        let azimuth = e.atan2(n).to_degrees().rem_euclid(360.0);
        let gamma = u.atan2(e.hypot(n)).to_degrees();
        (azimuth, gamma)
    }

    /// The great-circle distance R θ (V.3) on the sphere between the points
    /// under two inertial positions taken at their own times, m: each is
    /// turned into the planet-fixed frame first, so that it is the distance
    /// over the ground (over a planet at rest, the angle between the two
    /// positions times R).
    pub fn downrange_m(&self, from: (f64, &Vec3), to: (f64, &Vec3)) -> f64 {
        let a = self.to_planet_fixed(from.0, from.1);
        let b = self.to_planet_fixed(to.0, to.1);
        self.radius_m * angle_between_rad(&a, &b)
    }

    /// The osculating Keplerian orbit of (r, v) about this planet's μ (V.4),
    /// J2 left out.
    pub fn osculating_orbit(&self, position_m: &Vec3, velocity_m_s: &Vec3) -> OsculatingOrbit {
        OsculatingOrbit::new(self.mu_m3_s2, self.radius_m, position_m, velocity_m_s)
    }
}

/// The gravitational acceleration of (V.1), m/s²: −μ r / r³ −
/// (3/2) J2 μ R² / r⁵ [x (1 − 5 z²/r²), y (1 − 5 z²/r²), z (3 − 5 z²/r²)],
/// with z along the planet's axis. No allocation; one square root.
#[inline]
pub fn central_gravity_m_s2(mu_m3_s2: f64, radius_m: f64, j2: f64, position_m: &Vec3) -> Vec3 {
    let r2 = position_m.norm_squared();
    let r = r2.sqrt();
    let mu_r3 = mu_m3_s2 / (r2 * r);
    if j2 == 0.0 {
        return position_m * -mu_r3;
    }
    let k = 1.5 * j2 * radius_m * radius_m / r2;
    let z2 = 5.0 * position_m.z * position_m.z / r2;
    let horizontal = 1.0 + k * (1.0 - z2);
    let axial = 1.0 + k * (3.0 - z2);
    Vec3::new(
        -mu_r3 * horizontal * position_m.x,
        -mu_r3 * horizontal * position_m.y,
        -mu_r3 * axial * position_m.z,
    )
}

/// The potential per unit mass of (V.1), J/kg: −μ/r + μ J2 R² (3 z²/r² − 1)
/// / (2 r³), zero at infinity.
#[inline]
pub fn central_potential_j_kg(mu_m3_s2: f64, radius_m: f64, j2: f64, position_m: &Vec3) -> f64 {
    let r2 = position_m.norm_squared();
    let r = r2.sqrt();
    let sin2 = position_m.z * position_m.z / r2;
    -mu_m3_s2 / r * (1.0 - 0.5 * j2 * radius_m * radius_m / r2 * (3.0 * sin2 - 1.0))
}

/// The angle between two non-zero vectors, rad, in [0, π]: atan2(|a × b|,
/// a · b), accurate for small and near-π angles alike.
#[inline]
pub fn angle_between_rad(a: &Vec3, b: &Vec3) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}

/// The flight-path angle γ = asin(r·v / (|r| |v|)) of (V.3), rad, in
/// [−π/2, π/2]: the angle of the velocity above the plane perpendicular to
/// r (the local horizontal), positive climbing. Computed as
/// atan2(r·v, |r × v|), the same angle without the loss of accuracy of asin
/// near ±π/2. 0 at rest.
#[inline]
pub fn flight_path_angle_rad(position_m: &Vec3, velocity_m_s: &Vec3) -> f64 {
    let radial = position_m.dot(velocity_m_s);
    let horizontal = position_m.cross(velocity_m_s).norm();
    if radial == 0.0 && horizontal == 0.0 {
        0.0
    } else {
        radial.atan2(horizontal)
    }
}

/// A point on (or above) the planet, where a launch starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaunchSite {
    /// Latitude φ, deg, in [−90, 90] (north positive).
    pub latitude_deg: f64,
    /// Longitude λ, deg (east positive; any finite value).
    pub longitude_deg: f64,
    /// Altitude h above the sphere, m (> −R).
    pub altitude_m: f64,
}

impl LaunchSite {
    /// Checks the site on a sphere of radius `radius_m`; errors name its
    /// parameters under `p`.
    pub fn validate(&self, p: &str, radius_m: f64) -> Result<(), ModelError> {
        let latitude = self.latitude_deg;
        if !(-90.0..=90.0).contains(&latitude) {
            return Err(ModelError::OutOfRange {
                parameter: format!("{p}.latitude_deg"),
                value: latitude,
                expected: "a latitude in [-90, 90] degrees",
            });
        }
        finite(format!("{p}.longitude_deg"), self.longitude_deg)?;
        finite(format!("{p}.altitude_m"), self.altitude_m)?;
        if self.altitude_m <= -radius_m {
            return Err(ModelError::OutOfRange {
                parameter: format!("{p}.altitude_m"),
                value: self.altitude_m,
                expected: "above the planet's centre (altitude > -radius)",
            });
        }
        Ok(())
    }
}

/// How a body leaves its launch site (V.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Launch {
    /// Speed V relative to the ground, m/s (>= 0).
    pub speed_m_s: f64,
    /// Azimuth A of the horizontal part of the velocity, deg from north,
    /// clockwise seen from above (90 = east); any finite value.
    pub azimuth_deg: f64,
    /// Flight-path angle γ above the local horizontal, deg, in [−90, 90]
    /// (90 = straight up).
    pub flight_path_angle_deg: f64,
    /// Whether the body starts with the turning ground's velocity ω × r
    /// added (true: launched from the planet's surface or a pad; false: the
    /// velocity given is already inertial). [`Launch::new`] sets true.
    pub from_turning_ground: bool,
}

impl Launch {
    /// A launch from the turning ground (ω × r added).
    pub fn new(speed_m_s: f64, azimuth_deg: f64, flight_path_angle_deg: f64) -> Self {
        Self {
            speed_m_s,
            azimuth_deg,
            flight_path_angle_deg,
            from_turning_ground: true,
        }
    }

    /// The same launch with the velocity taken as inertial (ω × r not added).
    pub fn inertial(mut self) -> Self {
        self.from_turning_ground = false;
        self
    }

    fn validate(&self, p: &str) -> Result<(), ModelError> {
        non_negative(format!("{p}.speed_m_s"), self.speed_m_s)?;
        finite(format!("{p}.azimuth_deg"), self.azimuth_deg)?;
        let gamma = self.flight_path_angle_deg;
        if !(-90.0..=90.0).contains(&gamma) {
            return Err(ModelError::OutOfRange {
                parameter: format!("{p}.flight_path_angle_deg"),
                value: gamma,
                expected: "an angle in [-90, 90] degrees",
            });
        }
        Ok(())
    }
}

/// The local east, north, up unit vectors at a site, in the inertial frame.
struct LocalFrame {
    east: Vec3,
    north: Vec3,
    up: Vec3,
}

impl LocalFrame {
    fn at(planet: &Planet, site: &LaunchSite, t_s: f64) -> Self {
        let (sp, cp) = site.latitude_deg.to_radians().sin_cos();
        let lambda = site.longitude_deg.to_radians() + planet.rotation_rate_rad_s * t_s;
        let (sl, cl) = lambda.sin_cos();
        Self {
            east: Vec3::new(-sl, cl, 0.0),
            north: Vec3::new(-sp * cl, -sp * sl, cp),
            up: Vec3::new(cp * cl, cp * sl, sp),
        }
    }
}

/// The osculating Keplerian orbit of a state (V.4): the conic the body
/// would follow from (r, v) in the central field μ alone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OsculatingOrbit {
    /// Specific orbital energy ε = |v|²/2 − μ/|r|, J/kg.
    pub specific_energy_j_kg: f64,
    /// Semi-major axis a = −μ/(2ε), m: positive for an ellipse, negative
    /// for a hyperbola, infinite for a parabola.
    pub semi_major_axis_m: f64,
    /// Eccentricity |e| (0 circle, < 1 ellipse, 1 parabola or a radial
    /// orbit, > 1 hyperbola).
    pub eccentricity: f64,
    /// Semi-latus rectum p = |r × v|²/μ, m.
    pub semi_latus_rectum_m: f64,
    /// Perigee radius r_p = p/(1 + e) (= a(1 − e)), m.
    pub perigee_radius_m: f64,
    /// Apogee radius r_a = a(1 + e) for a bound orbit (ε < 0), m; `None`
    /// when the body escapes (ε >= 0).
    pub apogee_radius_m: Option<f64>,
    /// Inclination of the orbital plane to the equator (the xy plane), rad,
    /// in [0, π].
    pub inclination_rad: f64,
    /// Right ascension of the ascending node, rad, in (−π, π], measured in
    /// the inertial frame from x; 0 for an equatorial orbit.
    pub ascending_node_rad: f64,
    /// The sphere's radius, m (for the altitudes).
    radius_m: f64,
}

impl OsculatingOrbit {
    /// The orbit of (r, v) about μ; `radius_m` is the sphere the altitudes
    /// are measured from.
    pub fn new(mu_m3_s2: f64, radius_m: f64, position_m: &Vec3, velocity_m_s: &Vec3) -> Self {
        let r = position_m.norm();
        let energy = 0.5 * velocity_m_s.norm_squared() - mu_m3_s2 / r;
        let h = position_m.cross(velocity_m_s);
        let e_vec = velocity_m_s.cross(&h) / mu_m3_s2 - position_m / r;
        let e = e_vec.norm();
        let p = h.norm_squared() / mu_m3_s2;
        let a = -mu_m3_s2 / (2.0 * energy);
        let hn = h.norm();
        let inclination_rad = if hn > 0.0 {
            (h.z / hn).clamp(-1.0, 1.0).acos()
        } else {
            0.0
        };
        // The node line is ẑ × h = (−h_y, h_x, 0).
        let ascending_node_rad = if h.x == 0.0 && h.y == 0.0 {
            0.0
        } else {
            h.x.atan2(-h.y)
        };
        Self {
            specific_energy_j_kg: energy,
            semi_major_axis_m: a,
            eccentricity: e,
            semi_latus_rectum_m: p,
            perigee_radius_m: p / (1.0 + e),
            apogee_radius_m: (energy < 0.0).then_some(a * (1.0 + e)),
            inclination_rad,
            ascending_node_rad,
            radius_m,
        }
    }

    /// The perigee altitude r_p − R above the sphere, m (negative when the
    /// conic dips below the surface: a suborbital trajectory).
    pub fn perigee_altitude_m(&self) -> f64 {
        self.perigee_radius_m - self.radius_m
    }

    /// The apogee altitude r_a − R above the sphere, m; `None` on an escape
    /// trajectory.
    pub fn apogee_altitude_m(&self) -> Option<f64> {
        self.apogee_radius_m.map(|r| r - self.radius_m)
    }

    /// The period 2π sqrt(a³/μ) of a bound orbit, s; `None` otherwise.
    pub fn period_s(&self, mu_m3_s2: f64) -> Option<f64> {
        (self.specific_energy_j_kg < 0.0)
            .then(|| std::f64::consts::TAU * (self.semi_major_axis_m.powi(3) / mu_m3_s2).sqrt())
    }
}
