//! Hairer's test for stiffness in the explicit methods (HNW I, IV.2 and
//! the codes DOP853/DOPRI5; theory (V.81)): after an accepted step, the
//! last two evaluations at t + h, f(t + h, y_new) and the last stage's
//! f(t + h, Y), estimate the step's h·λ of the Jacobian's dominant
//! eigenvalue,
//!
//! |h λ| ≈ |h| ‖f(t + h, y_new) − f(t + h, Y)‖ / ‖y_new − Y‖,
//!
//! which a step held at the edge of the stability region keeps near its
//! boundary on the negative real axis (6.1 for DOP853, 3.25 for DOPRI5).
//! As in Hairer's codes, the test runs every 1000 accepted steps, and at
//! every step once it has seen one stiff-looking step; 15 stiff-looking
//! steps make the problem look stiff, 6 in a row that do not reset the
//! count and the verdict. The solver keeps the verdict, to say so if the solve
//! fails for lack of steps; and for a system that declares it may turn stiff
//! it tests every step, and after [`SWITCH_STEPS`] stiff-looking steps
//! ([`StiffnessTest::switch_due`]) goes on with the stiff method.

use super::options::Method;
use super::stages::Work;
use super::state::State;

/// Hairer's NSTIFF: the test's period in accepted steps, until a stiff-looking step.
const PERIOD: u64 = 1000;
/// Stiff-looking steps that make the problem look stiff.
const STIFF_STEPS: u32 = 15;
/// Steps in a row that do not look stiff and reset the count.
const NON_STIFF_STEPS: u32 = 6;
/// Stiff-looking steps after which a solve that may switch to a stiff
/// method does.
const SWITCH_STEPS: u32 = 3;

/// The test's counts through one solve.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct StiffnessTest {
    /// Stiff-looking steps (Hairer's IASTI).
    stiff_steps: u32,
    /// Non-stiff-looking steps since the last stiff-looking one (NONSTI).
    non_stiff_steps: u32,
    /// The problem has looked stiff (15 stiff-looking steps).
    pub looks_stiff: bool,
}

impl StiffnessTest {
    /// Whether a solve that may switch to the stiff method should now.
    #[inline]
    pub fn switch_due(&self) -> bool {
        self.stiff_steps >= SWITCH_STEPS
    }

    /// After the accepted step `accepted` (counting from 1) of length `h`
    /// by `method`, with its stages in `w` and f(t + h, y_new) in place
    /// (the FSAL stage).
    /// With `every_step`, the test runs after every step (a solve that
    /// may switch to a stiff method).
    #[inline]
    pub fn after_step<S: State>(
        &mut self,
        method: Method,
        accepted: u64,
        h: f64,
        w: &Work<S>,
        every_step: bool,
    ) {
        if !every_step && accepted % PERIOD != 0 && self.stiff_steps == 0 {
            return;
        }
        // The last stage's slot and argument (y_stage still holds it), the
        // new point's derivative, and the stability boundary.
        let (stage, end, boundary) = match method {
            Method::Dop853 => (11, 12, 6.1),
            Method::Dopri5 => (5, 6, 3.25),
            Method::Rk4 | Method::Rodas => return,
        };
        let (f_stage, f_end) = (w.k[stage].as_slice(), w.k[end].as_slice());
        let (y_stage, y_end) = (w.y_stage.as_slice(), w.y_new.as_slice());
        let mut numerator = 0.0;
        let mut denominator = 0.0;
        for i in 0..y_end.len() {
            numerator += (f_end[i] - f_stage[i]) * (f_end[i] - f_stage[i]);
            denominator += (y_end[i] - y_stage[i]) * (y_end[i] - y_stage[i]);
        }
        if denominator.is_nan() || denominator <= 0.0 {
            return;
        }
        let h_lambda = h.abs() * (numerator / denominator).sqrt();
        if h_lambda > boundary {
            self.non_stiff_steps = 0;
            self.stiff_steps += 1;
            if self.stiff_steps >= STIFF_STEPS {
                self.looks_stiff = true;
            }
        } else {
            self.non_stiff_steps += 1;
            if self.non_stiff_steps == NON_STIFF_STEPS {
                self.stiff_steps = 0;
                self.looks_stiff = false;
            }
        }
    }
}
