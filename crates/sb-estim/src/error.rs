//! Configuration errors, shared by every settings struct of the crate.

use core::fmt;

/// A configuration value was rejected by a validating constructor.
///
/// **When:** a constructor such as [`crate::LowPass::new`], [`crate::EncoderConfig::new`] or
/// [`crate::sensor_model::EdgeGenerator::new`] got a value outside its domain.
/// **Handling:** a programming or calibration error; fix the value, there is nothing to retry.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConfigError {
    /// The named parameter must be finite and strictly positive (a cutoff, a step, a ratio, ...).
    NotPositive {
        /// Name of the parameter, as spelled in the settings struct.
        name: &'static str,
    },
    /// The named parameter must be finite and non-negative (a gain that may be switched off).
    Negative {
        /// Name of the parameter, as spelled in the settings struct.
        name: &'static str,
    },
    /// Encoder imperfections that would not give a valid quadrature sequence
    /// (the edges must come in the order A↑, B↑, A↓, B↓ within one cycle).
    InvalidQuadrature,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotPositive { name } => write!(f, "`{name}` must be finite and > 0"),
            Self::Negative { name } => write!(f, "`{name}` must be finite and >= 0"),
            Self::InvalidQuadrature => f.write_str(
                "duty cycles and phase do not give the edge order A rise, B rise, A fall, B fall",
            ),
        }
    }
}

impl core::error::Error for ConfigError {}

/// Checks that `value` is finite and > 0.
pub(crate) fn positive<T: crate::Real>(value: T, name: &'static str) -> Result<T, ConfigError> {
    if value.finite() && value > T::zero() {
        Ok(value)
    } else {
        Err(ConfigError::NotPositive { name })
    }
}

/// Checks that `value` is finite and >= 0.
pub(crate) fn non_negative<T: crate::Real>(value: T, name: &'static str) -> Result<T, ConfigError> {
    if value.finite() && value >= T::zero() {
        Ok(value)
    } else {
        Err(ConfigError::Negative { name })
    }
}
