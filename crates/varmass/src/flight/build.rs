//! Building a [`RocketFlight`] into a rigid body of variable mass with its
//! scenario events (theory §9.4, (V.60)–(V.67)).

use std::sync::{Arc, OnceLock};

use super::air::RocketAir;
use super::report::{flight_report, ReportInputs};
use super::summary::FlightSummarizer;
use super::{ParachuteTrigger, RocketFlight};
use crate::aero::Surface;
use crate::environment::{SiteWind, Wind};
use crate::integrate::Crossing;
use crate::math::{Mat3, Quat, UnitQuat, Vec3};
use crate::model::rigid::{
    BodyCondition, BodyKinematics, BodyLoad, BodyRate, BodyStream, BodyWatch, DryPart, InertiaLaw,
    JetVelocity, MassElement, MassModel, Rail, RigidBody, RigidBodySystem, StateFunction, Support,
};
use crate::model::{
    Action, Augmented, Density, EventTrigger, Extremum, Force, Kinematics, ModelAction, ModelError,
    RateLaw, ScalarFunction, ScenarioEvent, Table,
};
use crate::motor::Motor;

/// The event at apogee: the centre of dry mass's vertical velocity falls
/// through zero (V.67).
pub const APOGEE: &str = "apogee";
/// The event that ends the flight: the centre of dry mass reaches the
/// ground (V.67).
pub const LANDING: &str = "landing";
/// The scenario event at each maximum of the centre of dry mass's speed
/// (recorded only).
pub const MAX_SPEED: &str = "max_speed";
/// The name of the aerodynamic load (for [`ModelAction::SetForceFactor`]).
pub const AERODYNAMICS: &str = "aerodynamics";
/// The propellant's mass element.
pub const PROPELLANT: &str = "propellant";
/// The motor's exhaust stream (q = T/c, (V.62)).
pub const EXHAUST: &str = "exhaust";
/// The intervals of the propellant's inertia table (evenly spaced in mass).
const PROPELLANT_INERTIA_NODES: usize = 1024;
/// The Earth's sidereal rotation rate, rad/s (RocketPy's 2π / 86164.1 s).
const EARTH_ROTATION_RAD_S: f64 = 2.0 * std::f64::consts::PI / 86164.1;

/// A built flight: the rigid body with its events, ready for
/// [`simulate`](crate::model::simulate), and where its centre of dry mass is.
#[derive(Clone)]
pub struct Flight {
    /// The rigid body of variable mass with the scenario's events.
    pub model: Augmented<RigidBodySystem>,
    /// The centre of dry mass (rocket and motor without propellant), body axes, m.
    pub dry_centre_m: Vec3,
    /// Each parachute's name and the name of the event that triggers it.
    pub(super) parachutes: Vec<(String, String)>,
    /// The launch site's elevation above sea level, m.
    pub(super) elevation_m: f64,
}

/// The third row of the attitude matrix R of a state (body to inertial),
/// from its quaternion normalised: R₃ = (2(xz − wy), 2(yz + wx),
/// 1 − 2(x² + y²)) / |q|².
fn vertical_row(y: &[f64]) -> Vec3 {
    let (w, x, yq, z) = (y[6], y[7], y[8], y[9]);
    let norm = w * w + x * x + yq * yq + z * z;
    Vec3::new(
        2.0 * (x * z - w * yq),
        2.0 * (yq * z + w * x),
        w * w - x * x - yq * yq + z * z,
    ) / norm
}

/// The height of a centre of dry mass on the axis at coordinate
/// `axis_m` in a state: z_B + (R (0, 0, a))_z, m (V.67).
fn dry_centre_height_m(axis_m: f64, y: &[f64]) -> f64 {
    y[2] + vertical_row(y).z * axis_m
}

/// Its vertical velocity: v_B,z + (R (ω × (0, 0, a)))_z, m/s (V.67).
fn dry_centre_vertical_speed_m_s(axis_m: f64, y: &[f64]) -> f64 {
    let row = vertical_row(y);
    let (wx, wy) = (y[10], y[11]);
    y[5] + axis_m * (row.x * wy - row.y * wx)
}

/// The inertial position of the centre of dry mass `dry_centre_m` (body
/// axes, on the rocket's axis z) in a state, m.
pub(super) fn dry_centre_position_m(dry_centre_m: Vec3, y: &[f64]) -> Vec3 {
    Vec3::new(y[0], y[1], y[2]) + Flight::rotation(y) * dry_centre_m
}

impl Flight {
    /// The attitude matrix of a state's quaternion y[6..10]: of the
    /// non-rolling axes about the rocket's axis z (V.84), or of body axes
    /// when the flight is built without them. Either carries every point of
    /// the axis, where the flight's functions read the centre of dry mass,
    /// as body axes do (R_a(φ) leaves the axis as it is), and likewise
    /// ω × c with the state's ω, so these need no roll.
    fn rotation(y: &[f64]) -> Mat3 {
        let q = UnitQuat::new_normalize(Quat::new(y[6], y[7], y[8], y[9]));
        *q.to_rotation_matrix().matrix()
    }

    /// The inertial position of the centre of dry mass in a state, m.
    pub fn dry_centre_position_m(&self, y: &[f64]) -> Vec3 {
        dry_centre_position_m(self.dry_centre_m, y)
    }

    /// A summarizer of this flight's runs, reading the model's quantities
    /// ([`FlightSummarizer`]).
    pub fn summarizer(&self) -> FlightSummarizer {
        let specs = crate::model::Model::quantities(&self.model);
        let names: Vec<&str> = specs.iter().map(|s| s.name.as_str()).collect();
        FlightSummarizer::new(self, &names).expect("a flight publishes its quantities")
    }

    /// The inertial velocity of the centre of dry mass in a state, m/s.
    pub fn dry_centre_velocity_m_s(&self, y: &[f64]) -> Vec3 {
        let omega = Vec3::new(y[10], y[11], y[12]);
        Vec3::new(y[3], y[4], y[5]) + Self::rotation(y) * omega.cross(&self.dry_centre_m)
    }
}

/// RocketPy's initial attitude: 3-1-3 Euler angles ψ = −heading,
/// θ = inclination − 90°, φ = the buttons' angle, as a quaternion (V.65).
fn launch_attitude(heading_deg: f64, inclination_deg: f64, roll_deg: f64) -> UnitQuat {
    let psi = -heading_deg.to_radians() / 2.0;
    let theta = (inclination_deg - 90.0).to_radians() / 2.0;
    let phi = roll_deg.to_radians() / 2.0;
    let (sp, cp) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (ss, cs) = psi.sin_cos();
    UnitQuat::new_normalize(Quat::new(
        cp * ct * cs - sp * ct * ss,
        cp * cs * st + sp * st * ss,
        cp * st * ss - sp * cs * st,
        cp * ct * ss + ct * cs * sp,
    ))
}

impl RocketFlight {
    /// The rail's direction up, inertial (x east, y north, z up).
    pub fn rail_direction(&self) -> Vec3 {
        let (i, h) = (
            self.rail.inclination_deg.to_radians(),
            self.rail.heading_deg.to_radians(),
        );
        Vec3::new(h.sin() * i.cos(), h.cos() * i.cos(), i.sin())
    }

    /// How far the rocket travels along the rail before it is free, m (V.65).
    pub fn rail_travel_m(&self) -> f64 {
        let nozzle = self.rocket.motor_position_m + self.motor.nozzle().position_m;
        match self.rail.upper_button_position_m {
            Some(button) => self.rail.length_m - (nozzle - button).abs(),
            None => self.rail.length_m,
        }
    }

    /// The dry part (rocket and motor without propellant): mass, centre on
    /// the axis and inertia about that centre by the parallel-axis theorem
    /// (V.61).
    pub fn dry_part(&self) -> DryPart {
        let rocket = &self.rocket;
        let motor = self.motor.dry();
        let (m_r, z_r) = (rocket.mass_kg, rocket.center_of_mass_without_motor_m);
        let (m_m, z_m) = (
            motor.mass_kg,
            rocket.motor_position_m + motor.center_of_mass_m,
        );
        let mass = m_r + m_m;
        let z = (m_r * z_r + m_m * z_m) / mass;
        let shift = m_r * (z_r - z).powi(2) + m_m * (z_m - z).powi(2);
        let [r1, r2, r3] = rocket.inertia_kg_m2;
        let [d1, d2, d3] = motor.inertia_kg_m2;
        DryPart {
            mass_kg: mass,
            centre_of_mass_m: Vec3::new(0.0, 0.0, z),
            inertia_kg_m2: Mat3::from_diagonal(&Vec3::new(
                r1 + d1 + shift,
                r2 + d2 + shift,
                r3 + d3,
            )),
        }
    }

    /// The propellant's inertia about its own centre as a function of its
    /// mass, with its derivative (V.61): the grains burnt to the depth that
    /// leaves that mass (V.34), (V.35), and its derivative in closed form
    /// along the regression (V.61). Both are tabulated at
    /// [`PROPELLANT_INERTIA_NODES`] + 1 evenly spaced masses, and the law
    /// is their cubic Hermite interpolant and its derivative, so no more
    /// than one root-find per node runs in the right-hand side.
    ///
    /// A node is computed the first time the law reads it (and kept, for
    /// every copy of the model): a flight reads about half of them (a
    /// Calisto flight at rtol 1e-7, 513 of 1025), and their root-finds
    /// were the bulk of a flight's build (1.1 M of its 1.7 M instructions
    /// when each node took three, for a central difference). A node's
    /// value is the same whenever it is computed.
    fn propellant_inertia(&self) -> InertiaLaw {
        let grains = *self.motor.grains();
        let initial = self.motor.propellant_initial_mass_kg();
        let s_max = grains.burnout_depth_m();
        let n = PROPELLANT_INERTIA_NODES;
        let step = initial / n as f64;
        // (value, derivative) of (transverse, axial) at node j: one
        // root-find of the depth, the derivative in closed form.
        let node = move |j: usize| {
            let m = if j == n { initial } else { j as f64 * step };
            let state = grains.state_at_depth(grains.burnt_depth_m(m / initial, 0.0, s_max));
            let (transverse, axial) = grains.inertia_kg_m2(&state);
            let (d_transverse, d_axial) = grains.inertia_mass_derivative_m2(&state);
            ([transverse, axial], [d_transverse, d_axial])
        };
        let nodes: Vec<OnceLock<([f64; 2], [f64; 2])>> = (0..=n).map(|_| OnceLock::new()).collect();
        InertiaLaw::Custom(Arc::new(move |m: f64| {
            let x = (m / step).clamp(0.0, n as f64);
            let j = (x as usize).min(n - 1);
            let t = x - j as f64;
            let (y0, d0) = *nodes[j].get_or_init(|| node(j));
            let (y1, d1) = *nodes[j + 1].get_or_init(|| node(j + 1));
            let (t2, t3) = (t * t, t * t * t);
            let (h00, h10, h01, h11) = (
                2.0 * t3 - 3.0 * t2 + 1.0,
                t3 - 2.0 * t2 + t,
                -2.0 * t3 + 3.0 * t2,
                t3 - t2,
            );
            let (g00, g10, g11) = (
                6.0 * t2 - 6.0 * t,
                3.0 * t2 - 4.0 * t + 1.0,
                3.0 * t2 - 2.0 * t,
            );
            let value =
                |k: usize| h00 * y0[k] + h10 * step * d0[k] + h01 * y1[k] + h11 * step * d1[k];
            let slope =
                |k: usize| (g00 * (y0[k] - y1[k]) + g10 * step * d0[k] + g11 * step * d1[k]) / step;
            let (transverse, axial) = (value(0), value(1));
            let (d_transverse, d_axial) = (slope(0), slope(1));
            (
                Mat3::from_diagonal(&Vec3::new(transverse, transverse, axial)),
                Mat3::from_diagonal(&Vec3::new(d_transverse, d_transverse, d_axial)),
            )
        }))
    }

    /// The rocket's extent on its axis from its surfaces, (aft end, nose
    /// tip), m: the lowest tail bottom or fin root trailing edge, and the
    /// highest point of any surface. `None` without a tail or fins (the
    /// body tube is no surface, so a nose alone does not tell where the
    /// rocket ends).
    pub fn rocket_extent_m(&self) -> Option<(f64, f64)> {
        let (mut aft, mut tip) = (f64::INFINITY, f64::NEG_INFINITY);
        for surface in self.rocket.aerodynamics.surfaces() {
            let (top, bottom) = match surface {
                Surface::Nose(n) => (n.position_m, f64::INFINITY),
                Surface::Tail(t) => (t.position_m, t.position_m - t.length_m),
                Surface::TrapezoidalFins(f) => (f.position_m, f.position_m - f.root_chord_m),
                Surface::EllipticalFins(f) => (f.position_m, f.position_m - f.root_chord_m),
            };
            tip = tip.max(top);
            aft = aft.min(bottom);
        }
        (aft.is_finite() && tip > aft).then_some((aft, tip))
    }

    /// The motor's extent on the rocket's axis, (aft end, forward end), m:
    /// its nozzle and its grains' column (count · height + (count − 1) ·
    /// separation about the grains' centre).
    pub fn motor_extent_m(&self) -> (f64, f64) {
        let origin = self.rocket.motor_position_m;
        let grains = self.motor.grains();
        let column = f64::from(grains.count) * grains.initial_height_m
            + f64::from(grains.count.saturating_sub(1)) * grains.separation_m;
        let centre = origin + grains.position_m;
        let nozzle = origin + self.motor.nozzle().position_m;
        (
            nozzle.min(centre - 0.5 * column),
            nozzle.max(centre + 0.5 * column),
        )
    }

    /// Refuses a motor longer than the rocket, or reaching ahead of its
    /// nose tip (a nozzle may stand out behind the tail).
    fn check_motor_fits(&self) -> Result<(), ModelError> {
        let Some((aft, tip)) = self.rocket_extent_m() else {
            return Ok(());
        };
        let (low, high) = self.motor_extent_m();
        let reason = if high - low > tip - aft {
            format!(
                "the motor is {:.4} m long from its nozzle to its grains' forward end, longer than the rocket ({:.4} m from its aft end to its nose tip)",
                high - low,
                tip - aft
            )
        } else if high > tip {
            format!(
                "the motor's forward end (axis coordinate {high:.4} m) is ahead of the nose tip ({tip:.4} m)"
            )
        } else {
            return Ok(());
        };
        Err(ModelError::Inconsistent {
            parameter: "motor position".into(),
            reason,
        })
    }

    /// A canopy's force with the air it carries (V.75): its drag D in the
    /// wind at the centre of mass's height, less m_a/(m + m_a) of D and of
    /// the weight, so that with the body's gravity force the centre of
    /// mass accelerates as (D − m g ẑ)/(m + m_a) — RocketPy's
    /// `u_dot_parachute` (its Coriolis acceleration, a separate force here,
    /// is not scaled either).
    fn canopy_with_added_mass(
        &self,
        env: &Arc<crate::environment::Environment>,
        drag_area_m2: f64,
        added: super::CanopyAddedMass,
    ) -> Force {
        let env = env.clone();
        Force::Custom(Arc::new(move |k: &Kinematics| {
            let height = k.position_m.z;
            let density = env.density_kg_m3(height);
            let air = k.velocity_m_s - env.wind_at(height).east_north_up_m_s();
            let drag = air * (-0.5 * density * drag_area_m2 * air.norm());
            let weight = Vec3::new(0.0, 0.0, -k.mass_kg * env.gravity_m_s2(height));
            let share = added.mass_kg(density) / (k.mass_kg + added.mass_kg(density));
            drag - (drag + weight) * share
        }))
    }

    /// Builds the rigid body and its events (module docs).
    pub fn build(&self) -> Result<Flight, ModelError> {
        self.check_motor_fits()?;
        let motor = &self.motor;
        let env = Arc::new(self.environment.clone());
        let dry = self.dry_part();
        let dry_centre = dry.centre_of_mass_m;
        let attitude = launch_attitude(
            self.rail.heading_deg,
            self.rail.inclination_deg,
            self.rail.button_angle_deg,
        );
        let start = -(attitude * dry_centre);
        let c = motor.exhaust_speed_m_s();
        let curve = motor.thrust_curve();
        let thrust =
            Table::new(curve.times_s().to_vec(), curve.thrusts_n().to_vec()).ok_or_else(|| {
                ModelError::Inconsistent {
                    parameter: "motor.thrust_curve".into(),
                    reason: "not a table".into(),
                }
            })?;
        let axis = self.rocket.motor_position_m;
        let nozzle = Vec3::new(0.0, 0.0, axis + motor.nozzle().position_m);
        let gravity_env = env.clone();
        let mut body = RigidBody::new(
            Support::Free {
                position_m: start,
                velocity_m_s: Vec3::zeros(),
            },
            dry,
        )
        .mass_model(MassModel::ExitPoint)
        .attitude(attitude)
        .element(MassElement::new(
            PROPELLANT,
            Vec3::new(0.0, 0.0, axis + motor.grains().position_m),
            motor.propellant_initial_mass_kg(),
            self.propellant_inertia(),
        ))
        .stream(BodyStream::expel(
            EXHAUST,
            PROPELLANT,
            BodyRate::Law(RateLaw::Thrust {
                thrust_n: thrust,
                exhaust_speed_m_s: c,
            }),
            JetVelocity::Relative(Vec3::new(0.0, 0.0, -c)),
            nozzle,
        ))
        // Gravity at the centre of mass's height (V.63).
        .named_force(
            "gravity",
            Force::Custom(Arc::new(move |k: &Kinematics| {
                Vec3::new(
                    0.0,
                    0.0,
                    -k.mass_kg * gravity_env.gravity_m_s2(k.position_m.z),
                )
            })),
        )
        .rail(Rail {
            direction: self.rail_direction(),
            travel_m: self.rail_travel_m(),
        });
        // The rocket's axis z, about which it spins: its attitude in
        // non-rolling axes about it (V.84). Every point the flight's
        // functions read of the state (the centre of dry mass) is on it.
        if self.non_rolling {
            body = body.non_rolling(Vec3::new(0.0, 0.0, 1.0));
        }
        if self.earth_rotation {
            // −2 m Ω_E × v, Ω_E = Ω (0, cos φ, sin φ) in east-north-up (V.63).
            let latitude = self.environment.latitude_deg().to_radians();
            let omega = Vec3::new(0.0, latitude.cos(), latitude.sin()) * EARTH_ROTATION_RAD_S;
            body = body.named_force(
                "coriolis",
                Force::Custom(Arc::new(move |k: &Kinematics| {
                    -omega.cross(&k.velocity_m_s) * (2.0 * k.mass_kg)
                })),
            );
        }
        let air = Arc::new(RocketAir::new(
            self.rocket.aerodynamics.clone(),
            env.clone(),
            motor.thrust_curve().burn_end_s(),
        ));
        if self.aerodynamics_on {
            body = body.named_load(AERODYNAMICS, self.aerodynamic_load(air.clone()));
        }
        body = body.report(flight_report(ReportInputs {
            air,
            dry_centre_m: dry_centre,
        }));
        for chute in &self.parachutes {
            let density = Density::Atmosphere(env.site_atmosphere());
            // The canopy's drag in the wind at the rocket's height (V.66),
            // (V.47), as RocketPy's `u_dot_parachute`; a constant wind is
            // the cheaper `Force::Drag`.
            let drag = match (env.wind(), chute.added_mass) {
                (_, Some(added)) => self.canopy_with_added_mass(&env, chute.drag_area_m2, added),
                (Wind::Constant(w), None) => Force::Drag {
                    drag_coefficient: chute.drag_area_m2,
                    reference_area_m2: 1.0,
                    density,
                    wind_m_s: w.east_north_up_m_s(),
                },
                (wind, None) => Force::drag_in_wind(
                    chute.drag_area_m2,
                    1.0,
                    density,
                    SiteWind {
                        wind: wind.clone(),
                        elevation_m: env.elevation_m(),
                    },
                ),
            };
            body = body.named_force(&chute.name, drag).force_off(&chute.name);
        }
        let centre = dry_centre;
        // The watches read the centre of dry mass from the state alone
        // (`BodyCondition::State`): no frame, masses or centre of mass.
        let watch = |name: &str, stop, f: StateFunction| BodyWatch {
            name: name.to_string(),
            condition: BodyCondition::State {
                function: f,
                crossing: Crossing::Falling,
            },
            stop,
        };
        let height = move |y: &[f64]| dry_centre_height_m(centre.z, y);
        body = body
            .watch(watch(
                APOGEE,
                false,
                Arc::new(move |_, y| dry_centre_vertical_speed_m_s(centre.z, y)),
            ))
            .watch(watch(LANDING, true, Arc::new(move |_, y| height(y))));
        let mut triggers = Vec::new();
        let mut events = vec![ScenarioEvent::new(
            MAX_SPEED,
            EventTrigger::Extremum {
                function: Arc::new(DryCentreSpeed { centre }),
                extremum: Extremum::Maximum,
            },
        )];
        for chute in &self.parachutes {
            let name = format!("{} trigger", chute.name);
            let followed = match &chute.trigger {
                ParachuteTrigger::Apogee => APOGEE.to_string(),
                ParachuteTrigger::HeightOnDescent { height_m } => {
                    let height_m = *height_m;
                    body = body.watch(watch(
                        &name,
                        false,
                        Arc::new(move |_, y| height(y) - height_m),
                    ));
                    name
                }
                ParachuteTrigger::After { event, delay_s } => {
                    events.push(
                        ScenarioEvent::new(
                            &name,
                            EventTrigger::After {
                                event: event.clone(),
                                delay_s: *delay_s,
                            },
                        )
                        .limit(1),
                    );
                    name
                }
                ParachuteTrigger::When { function, crossing } => {
                    events.push(
                        ScenarioEvent::new(
                            &name,
                            EventTrigger::Zero {
                                function: function.clone(),
                                crossing: *crossing,
                            },
                        )
                        .limit(1),
                    );
                    name
                }
            };
            triggers.push((chute.name.clone(), followed.clone()));
            let mut actions = vec![Action::Model(ModelAction::HoldAttitude)];
            if self.aerodynamics_on {
                actions.push(factor(AERODYNAMICS, 0.0));
            }
            for other in &self.parachutes {
                let on = if other.name == chute.name { 1.0 } else { 0.0 };
                actions.push(factor(&other.name, on));
            }
            events.push(
                ScenarioEvent::new(
                    &chute.name,
                    EventTrigger::After {
                        event: followed,
                        delay_s: chute.lag_s,
                    },
                )
                .actions(actions)
                .limit(1),
            );
        }
        Ok(Flight {
            model: Augmented::new(body.build()?, Vec::new(), events)?,
            dry_centre_m: dry_centre,
            parachutes: triggers,
            elevation_m: self.environment.elevation_m(),
        })
    }

    /// The aerodynamic load (V.64): every surface's lift at its centre of
    /// pressure with the local stream (v + ω × r − wind) and the axial drag
    /// C_d(Mach), power-on until burn-out, all at the air of the centre of
    /// mass's height; force in body axes, moment about the centre of mass.
    fn aerodynamic_load(&self, air: Arc<RocketAir>) -> BodyLoad {
        BodyLoad::Custom(Arc::new(move |k: &BodyKinematics<'_>| {
            let load = air.load(k);
            (load.force_n, load.moment_n_m)
        }))
    }
}

/// The speed of the centre of dry mass, m/s, from the state alone: the
/// `max_speed` extremum's function. It reads no model quantity, so the
/// driver skips evaluating them when it probes its rate.
struct DryCentreSpeed {
    /// The centre of dry mass, body axes, m.
    centre: Vec3,
}

impl ScalarFunction for DryCentreSpeed {
    fn value(&self, values: &[f64]) -> f64 {
        let y = &values[1..];
        let omega = Vec3::new(y[10], y[11], y[12]);
        (Vec3::new(y[3], y[4], y[5]) + Flight::rotation(y) * omega.cross(&self.centre)).norm()
    }

    fn reads_quantities(&self) -> bool {
        false
    }
}

fn factor(name: &str, factor: f64) -> Action {
    Action::Model(ModelAction::SetForceFactor {
        name: name.to_string(),
        factor,
    })
}
