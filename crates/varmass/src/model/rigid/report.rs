//! Quantities a rigid body publishes on behalf of whoever built it: named
//! values computed from its kinematics (the flight's Mach number, angle of
//! attack, static margin, ...), appended to the body's own quantities
//! ([`Model::quantities`](crate::model::Model::quantities)). They are
//! evaluated only when the quantities are (output samples, events,
//! formulas that read them), never in the right-hand side otherwise.

use std::fmt;
use std::sync::Arc;

use super::kinematics::BodyKinematics;
use crate::model::QuantitySpec;

/// The values of a report from the body's kinematics, written into a slice
/// as long as its names, in their order. With flags (one per name), only
/// the flagged values need be written (a reader of some of them, such as a
/// summary's maxima at every step); the others may be left as they are.
pub type ReportFunction =
    Arc<dyn Fn(&BodyKinematics<'_>, &mut [f64], Option<&[bool]>) + Send + Sync>;

/// A set of named quantities of the kinematics.
#[derive(Clone)]
pub struct BodyReport {
    /// Names and units, in the order the function writes them.
    pub specs: Vec<QuantitySpec>,
    /// Writes the values (one per spec; it must not allocate when called
    /// from an event check).
    pub function: ReportFunction,
}

impl fmt::Debug for BodyReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("BodyReport")
            .field("specs", &self.specs)
            .finish_non_exhaustive()
    }
}
