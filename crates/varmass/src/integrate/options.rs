//! Integrator settings: the method, tolerances, step limits and the step-size
//! controller.

/// The integration method: explicit Runge–Kutta, or the linearly implicit
/// Rosenbrock method RODAS for stiff problems.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Dormand & Prince's 8(5,3) pair with its 7th-order dense output
    /// (Hairer, Nørsett & Wanner, *Solving ODEs I*, II.10). The default.
    #[default]
    Dop853,
    /// Dormand & Prince's 5(4) pair with its 4th-order dense output (ibid. II.5).
    Dopri5,
    /// The classical 4th-order Runge–Kutta method, fixed step only; its dense
    /// output is the cubic Hermite interpolant of the step's end values and
    /// slopes (3rd order).
    Rk4,
    /// Hairer & Wanner's RODAS, a Rosenbrock method of order 4 with an
    /// embedded 3rd-order estimate, stiffly accurate and L-stable, with its
    /// 3rd-order dense output (HNW II, VI.4, the code `rodas.f`; theory
    /// §10, (V.77)–(V.82)). Each step solves linear systems with
    /// W = I − hγJ, J a finite-difference Jacobian: for stiff problems.
    Rodas,
}

impl Method {
    /// Order of the propagated solution.
    pub fn order(self) -> u32 {
        match self {
            Method::Dop853 => 8,
            Method::Dopri5 => 5,
            Method::Rk4 | Method::Rodas => 4,
        }
    }

    /// The stage that holds f(t + h, y_new) after an accepted step (FSAL).
    pub(crate) fn derivative_slot(self) -> usize {
        match self {
            Method::Dop853 => 12,
            Method::Dopri5 => 6,
            Method::Rk4 => 4,
            Method::Rodas => super::rodas::DERIVATIVE_SLOT,
        }
    }
}

/// How the step size is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepControl {
    /// Error-controlled steps (not available for [`Method::Rk4`]).
    Adaptive,
    /// Every step of length `step_s` (the last one before a stop time is
    /// shortened to land on it).
    Fixed {
        /// The step, s (> 0; its sign follows the direction of integration).
        step_s: f64,
    },
}

/// Hairer's step-size controller with PI stabilisation (HNW I, II.4 and the
/// codes DOP853/DOPRI5): h_new = h / clamp(err^e / err_old^beta / safety,
/// 1 / max_factor, 1 / min_factor), with e = 1/8 - beta/5 (DOP853) or
/// 1/5 - 3 beta/4 (DOPRI5). RODAS takes e = 1/4 and beta = 0, and after an
/// accepted step also Gustafsson's predictive step (V.82), as `rodas.f`.
/// Unset fields take the defaults of Hairer's codes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Controller {
    /// Safety factor, in (1e-4, 1) (default 0.9).
    pub safety: Option<f64>,
    /// Smallest allowed h_new / h, in (0, 1] (DOP853 1/3, DOPRI5 and RODAS 0.2).
    pub min_factor: Option<f64>,
    /// Largest allowed h_new / h, at least 1 (DOP853 and RODAS 6, DOPRI5 10).
    pub max_factor: Option<f64>,
    /// PI stabilisation parameter beta, in [0, 0.2] (DOP853 and RODAS 0,
    /// DOPRI5 0.04).
    pub beta: Option<f64>,
}

/// The resolved controller constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ControllerConstants {
    pub safety: f64,
    /// 1 / min_factor (Hairer's FACC1).
    pub inverse_min_factor: f64,
    /// 1 / max_factor (Hairer's FACC2).
    pub inverse_max_factor: f64,
    pub beta: f64,
    /// Exponent of err in the controller (Hairer's EXPO1).
    pub exponent: f64,
}

impl Controller {
    pub(crate) fn resolve(&self, method: Method) -> ControllerConstants {
        let (min_factor, max_factor, beta, exponent_base, beta_weight) = match method {
            Method::Dop853 => (1.0 / 3.0, 6.0, 0.0, 1.0 / 8.0, 0.2),
            // rodas.f: 0.2 <= h_new/h <= 6, err^(1/4).
            Method::Rodas => (0.2, 6.0, 0.0, 0.25, 0.0),
            Method::Dopri5 | Method::Rk4 => (0.2, 10.0, 0.04, 0.2, 0.75),
        };
        let beta = self.beta.unwrap_or(beta);
        ControllerConstants {
            safety: self.safety.unwrap_or(0.9),
            inverse_min_factor: 1.0 / self.min_factor.unwrap_or(min_factor),
            inverse_max_factor: 1.0 / self.max_factor.unwrap_or(max_factor),
            beta,
            exponent: exponent_base - beta * beta_weight,
        }
    }
}

/// All settings of a solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// The method (default DOP853).
    pub method: Method,
    /// The method an adaptive solve of a system that may turn stiff
    /// ([`OdeSystem::stiff`](super::OdeSystem::stiff)) switches to from an
    /// explicit `method` once Hairer's test finds its steps held by
    /// stability (theory (V.81)); `None` keeps `method` throughout
    /// (default [`Method::Rodas`]).
    pub stiff_method: Option<Method>,
    /// Adaptive or fixed steps (default adaptive).
    pub step_control: StepControl,
    /// Relative tolerance, applied to every component unless per-component
    /// tolerances are set on the solver (default 1e-6; at least
    /// [`MIN_RTOL`] = 10 ε, as Hairer's codes require).
    pub rtol: f64,
    /// Absolute tolerance, in each component's unit (default 1e-6).
    pub atol: f64,
    /// First step, s; `None` picks it automatically (Hairer's HINIT, one extra
    /// right-hand-side evaluation).
    pub initial_step_s: Option<f64>,
    /// Largest step, s (default unbounded).
    pub max_step_s: f64,
    /// Smallest step, s, the controller may choose: a solve whose error
    /// control asks for less fails with `StepSizeTooSmall` (default 0: only
    /// the round-off limit applies). Steps shortened to land on a stop (the
    /// end of the span or a time event) may be shorter, and the automatic
    /// first step is raised to it.
    pub min_step_s: f64,
    /// Most steps (accepted and rejected) in one solve (default 100 000).
    pub max_steps: u64,
    /// Step-size controller.
    pub controller: Controller,
    /// Events are located to |dt| <= event_tolerance · max(1, |t|) (default 1e-14: Brent converges fast, so the tighter default costs no
    /// right-hand-side evaluation and about one more event evaluation).
    pub event_tolerance: f64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            method: Method::Dop853,
            stiff_method: Some(Method::Rodas),
            step_control: StepControl::Adaptive,
            rtol: 1e-6,
            atol: 1e-6,
            initial_step_s: None,
            max_step_s: f64::INFINITY,
            min_step_s: 0.0,
            max_steps: 100_000,
            controller: Controller::default(),
            event_tolerance: 1e-14,
        }
    }
}

impl Options {
    /// Default options with the given method and tolerances.
    pub fn new(method: Method, rtol: f64, atol: f64) -> Self {
        Self {
            method,
            rtol,
            atol,
            ..Self::default()
        }
    }

    /// Default options with DOP853 (adaptive), to refine with the builder
    /// methods: `Options::dop853().rtol(1e-10).atol(1e-10)`.
    pub fn dop853() -> Self {
        Self::new(Method::Dop853, 1e-6, 1e-6)
    }

    /// Default options with RODAS (adaptive), for stiff problems.
    pub fn rodas() -> Self {
        Self::new(Method::Rodas, 1e-6, 1e-6)
    }

    /// Sets the method the solves of systems that may turn stiff switch
    /// to (`None`: `method` throughout).
    pub fn stiff_method(mut self, method: Option<Method>) -> Self {
        self.stiff_method = method;
        self
    }

    /// Default options with DOPRI5 (adaptive).
    pub fn dopri5() -> Self {
        Self::new(Method::Dopri5, 1e-6, 1e-6)
    }

    /// Fixed steps of `step_s` with the classical RK4.
    pub fn rk4(step_s: f64) -> Self {
        Self::fixed(Method::Rk4, step_s)
    }

    /// Sets the relative tolerance.
    pub fn rtol(mut self, rtol: f64) -> Self {
        self.rtol = rtol;
        self
    }

    /// Sets the absolute tolerance (in each component's unit).
    pub fn atol(mut self, atol: f64) -> Self {
        self.atol = atol;
        self
    }

    /// Sets the largest step, s.
    pub fn max_step(mut self, max_step_s: f64) -> Self {
        self.max_step_s = max_step_s;
        self
    }

    /// Sets the first step, s.
    pub fn initial_step(mut self, initial_step_s: f64) -> Self {
        self.initial_step_s = Some(initial_step_s);
        self
    }

    /// Sets the most steps of one solve.
    pub fn max_steps(mut self, max_steps: u64) -> Self {
        self.max_steps = max_steps;
        self
    }

    /// Makes any method fixed-step, with steps of `step_s`.
    pub fn fixed_step(mut self, step_s: f64) -> Self {
        self.step_control = StepControl::Fixed { step_s };
        self
    }

    /// Default options for a fixed-step solve.
    pub fn fixed(method: Method, step_s: f64) -> Self {
        Self {
            method,
            step_control: StepControl::Fixed { step_s },
            ..Self::default()
        }
    }

    /// Checks every setting, naming the first bad one.
    pub fn validate(&self) -> Result<(), OptionsError> {
        let positive = |name: &'static str, value: f64| {
            if value > 0.0 && value.is_finite() {
                Ok(())
            } else {
                Err(OptionsError::NotPositive { name, value })
            }
        };
        match self.step_control {
            StepControl::Adaptive => {
                if self.method == Method::Rk4 || self.stiff_method == Some(Method::Rk4) {
                    return Err(OptionsError::NoErrorEstimate);
                }
                check_rtol(self.rtol)?;
                positive("atol", self.atol)?;
            }
            StepControl::Fixed { step_s } => positive("step_s", step_s)?,
        }
        if let Some(h) = self.initial_step_s {
            positive("initial_step_s", h)?;
            if h < self.min_step_s {
                return Err(OptionsError::OutOfRange {
                    name: "initial_step_s",
                    value: h,
                    expected: "initial_step_s >= min_step_s",
                });
            }
        }
        if self.max_step_s.is_nan() || self.max_step_s <= 0.0 {
            return Err(OptionsError::NotPositive {
                name: "max_step_s",
                value: self.max_step_s,
            });
        }
        if !(self.min_step_s >= 0.0 && self.min_step_s <= self.max_step_s) {
            return Err(OptionsError::OutOfRange {
                name: "min_step_s",
                value: self.min_step_s,
                expected: "0 <= min_step_s <= max_step_s",
            });
        }
        if self.max_steps == 0 {
            return Err(OptionsError::NotPositive {
                name: "max_steps",
                value: 0.0,
            });
        }
        positive("event_tolerance", self.event_tolerance)?;
        let c = &self.controller;
        // The ranges of Hairer's codes: a safety factor in (1e-4, 1), and a
        // step that may shrink (min_factor <= 1) on rejection and grow
        // (max_factor >= 1) on acceptance.
        let in_range = |name: &'static str, value: Option<f64>, ok: bool, expected| match value {
            Some(value) if !ok => Err(OptionsError::OutOfRange {
                name,
                value,
                expected,
            }),
            _ => Ok(()),
        };
        let safety = c.safety.unwrap_or(0.9);
        in_range(
            "controller.safety",
            c.safety,
            safety > 1e-4 && safety < 1.0,
            "1e-4 < safety < 1",
        )?;
        let min_factor = c.min_factor.unwrap_or(0.2);
        in_range(
            "controller.min_factor",
            c.min_factor,
            min_factor > 0.0 && min_factor <= 1.0,
            "0 < min_factor <= 1",
        )?;
        let max_factor = c.max_factor.unwrap_or(6.0);
        in_range(
            "controller.max_factor",
            c.max_factor,
            (1.0..f64::INFINITY).contains(&max_factor),
            "1 <= max_factor < infinity",
        )?;
        if let Some(beta) = c.beta {
            if !(0.0..=0.2).contains(&beta) {
                return Err(OptionsError::OutOfRange {
                    name: "controller.beta",
                    value: beta,
                    expected: "0 <= beta <= 0.2",
                });
            }
        }
        Ok(())
    }
}

/// The smallest relative tolerance a solve accepts: 10 ε (ε = 2.2e-16,
/// [`f64::EPSILON`]), the floor of Hairer's codes (`dop853.f`, `dopri5.f`,
/// `rodas.f` stop with "TOLERANCES ARE TOO SMALL" when RTOL ≤ 10 UROUND).
/// A tighter one asks the error control for less than the round-off of
/// the solution's own digits: the steps shrink until they fail, or the
/// error norm overflows.
pub const MIN_RTOL: f64 = 10.0 * f64::EPSILON;

/// Checks a relative tolerance: finite and at least [`MIN_RTOL`].
pub(crate) fn check_rtol(rtol: f64) -> Result<(), OptionsError> {
    if !(rtol > 0.0 && rtol.is_finite()) {
        return Err(OptionsError::NotPositive {
            name: "rtol",
            value: rtol,
        });
    }
    if rtol < MIN_RTOL {
        return Err(OptionsError::OutOfRange {
            name: "rtol",
            value: rtol,
            expected: "rtol >= 2.2e-15 (10 ε: f64 cannot honour a tighter relative tolerance)",
        });
    }
    Ok(())
}

/// A setting that cannot be used.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OptionsError {
    /// A setting that must be positive and finite is not.
    #[error("{name} must be positive and finite, got {value}")]
    NotPositive {
        /// The setting.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A setting outside its range.
    #[error("{name} = {value} is out of range: expected {expected}")]
    OutOfRange {
        /// The setting.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The range.
        expected: &'static str,
    },
    /// RK4 was asked for adaptive steps.
    #[error("RK4 has no error estimate: give it a fixed step")]
    NoErrorEstimate,
    /// Per-component tolerances of another length than the state.
    #[error("per-component tolerances have {given} components, the state has {expected}")]
    ToleranceLength {
        /// Length of the tolerance vectors.
        given: usize,
        /// Length of the state.
        expected: usize,
    },
}
