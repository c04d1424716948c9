//! Errors of the design path.

use core::fmt;
use sb_model::EquilibriumError;

/// Why a controller design failed. Nothing is half-built: handle the error and retry with
/// corrected inputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DesignError {
    /// The requested equilibrium does not exist (eq 17 has no solution).
    Equilibrium(EquilibriumError),
    /// The Riccati iteration did not reach its tolerance within the iteration bound.
    RiccatiDidNotConverge {
        /// Iterations run.
        iterations: usize,
        /// Relative change of P at the last iteration.
        last_change: f64,
    },
    /// A matrix that must be invertible was singular, or a result was not finite.
    Singular,
    /// An input (weight, step, bound) was not finite or not positive where it must be.
    InvalidSetting {
        /// What was wrong.
        what: &'static str,
    },
    /// A weight scale that keeps ‖K‖ at its target does not exist in the searched range.
    GainNormUnreachable {
        /// Scheduled point index.
        point: usize,
        /// ‖K‖_F reached at the closest end of the search.
        closest: f64,
        /// The target ‖K‖_F.
        target: f64,
    },
}

impl fmt::Display for DesignError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Equilibrium(e) => write!(f, "{e}"),
            Self::RiccatiDidNotConverge { iterations, last_change } => write!(
                f,
                "Riccati iteration did not converge in {iterations} iterations (last relative change {last_change:e})"
            ),
            Self::Singular => write!(f, "singular matrix or non-finite result in the design"),
            Self::InvalidSetting { what } => write!(f, "invalid design setting: {what}"),
            Self::GainNormUnreachable { point, closest, target } => write!(
                f,
                "at schedule point {point} no weight scale gives |K| = {target} (closest {closest})"
            ),
        }
    }
}

impl core::error::Error for DesignError {}

impl From<EquilibriumError> for DesignError {
    fn from(e: EquilibriumError) -> Self {
        Self::Equilibrium(e)
    }
}
