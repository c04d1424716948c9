//! The eleven identified parameters of Table I and their physical bounds.
//!
//! The equations of motion (eq 6, with the no-slip or fixture constraints) are linear in these
//! once the accelerations are known: the inertias enter M(q) additively with constant
//! coefficients (see [`crate::regressor`]), the motor constants enter B[Σu − Z q̇] and the
//! friction coefficients enter δP/δq̇. Masses, lengths, ρ and g are *measured* and known.

use sb_model::ParamsBuilder;

/// Number of identified parameters.
pub const COUNT: usize = 11;

/// One identified parameter, in the (and the regressor's column) order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Unknown {
    /// σ_S, sprocket-motor stall torque [N·m].
    SigmaS,
    /// ζ_S, sprocket-motor back-EMF damping [N·m·s].
    ZetaS,
    /// σ_T, tread-assembly-motor stall torque [N·m].
    SigmaT,
    /// ζ_T, tread-assembly-motor back-EMF damping [N·m·s].
    ZetaT,
    /// J_SM, sprocket-motor coil inertia [kg·m²].
    JSm,
    /// J_TM, tread-assembly-motor coil inertia [kg·m²].
    JTm,
    /// J_C, chassis inertia [kg·m²].
    JC,
    /// J_T, tread-assembly inertia [kg·m²].
    JT,
    /// J_S, sprocket inertia [kg·m²].
    JS,
    /// μ_k, tread kinetic friction coefficient [-].
    MuK,
    /// c_T, chassis-joint Coulomb friction torque [N·m].
    CT,
}

/// What the physical bound of a parameter is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bound {
    /// Strictly positive (inertias, stall torques): the bounded fit keeps it ≥ [`POSITIVE_FLOOR`]
    /// so that the result passes [`ParamsBuilder::build`].
    Positive,
    /// Non-negative (damping, friction).
    NonNegative,
}

/// Smallest value the bounded fit gives a [`Bound::Positive`] parameter, in SI units
/// (1e-9 kg·m² or N·m: far below any real motor or body, but positive so the file validates).
pub const POSITIVE_FLOOR: f64 = 1e-9;

impl Unknown {
    /// All eleven, in column order.
    pub const ALL: [Unknown; COUNT] = [
        Self::SigmaS,
        Self::ZetaS,
        Self::SigmaT,
        Self::ZetaT,
        Self::JSm,
        Self::JTm,
        Self::JC,
        Self::JT,
        Self::JS,
        Self::MuK,
        Self::CT,
    ];

    /// Column index.
    #[must_use]
    pub fn index(self) -> usize {
        self as usize
    }

    /// The paper's name, as in [`ParamsBuilder::NAMES`].
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::SigmaS => "sigma_S",
            Self::ZetaS => "zeta_S",
            Self::SigmaT => "sigma_T",
            Self::ZetaT => "zeta_T",
            Self::JSm => "J_SM",
            Self::JTm => "J_TM",
            Self::JC => "J_C",
            Self::JT => "J_T",
            Self::JS => "J_S",
            Self::MuK => "mu_k",
            Self::CT => "c_T",
        }
    }

    /// Unit, for tables.
    #[must_use]
    pub fn unit(self) -> &'static str {
        match self {
            Self::SigmaS | Self::SigmaT | Self::CT => "N·m",
            Self::ZetaS | Self::ZetaT => "N·m·s",
            Self::JSm | Self::JTm | Self::JC | Self::JT | Self::JS => "kg·m²",
            Self::MuK => "-",
        }
    }

    /// The physical bound.
    #[must_use]
    pub fn bound(self) -> Bound {
        match self {
            Self::SigmaS
            | Self::SigmaT
            | Self::JSm
            | Self::JTm
            | Self::JC
            | Self::JT
            | Self::JS => Bound::Positive,
            Self::ZetaS | Self::ZetaT | Self::MuK | Self::CT => Bound::NonNegative,
        }
    }

    /// Whether this is a rotational inertia.
    #[must_use]
    pub fn is_inertia(self) -> bool {
        matches!(self, Self::JSm | Self::JTm | Self::JC | Self::JT | Self::JS)
    }

    /// Parses a paper name (`"sigma_S"`, `"J_C"`, ...).
    #[must_use]
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|u| u.name() == name)
    }

    /// The value in a builder.
    #[must_use]
    pub fn get(self, b: &ParamsBuilder) -> f64 {
        b.get(self.name()).unwrap_or(f64::NAN)
    }

    /// Sets the value in a builder.
    pub fn set(self, b: &mut ParamsBuilder, v: f64) {
        // Every name above is in ParamsBuilder::NAMES (tested).
        let _ = b.set(self.name(), v);
    }
}

/// The eleven values of a builder, in column order.
#[must_use]
pub fn vector_of(b: &ParamsBuilder) -> [f64; COUNT] {
    Unknown::ALL.map(|u| u.get(b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_parameters() {
        let b = ParamsBuilder::default();
        for u in Unknown::ALL {
            assert!(b.get(u.name()).is_some(), "{}", u.name());
            assert_eq!(Unknown::parse(u.name()), Some(u));
            assert_eq!(Unknown::ALL[u.index()], u);
        }
    }
}
