//! Physical parameters: Table I of the paper, plus gravity and the tread length.
//!
//! Table I's figures live in exactly one place, the `define_params!` table below. Every value is
//! validated when a [`Params`] is built, so code downstream can rely on positive masses, lengths,
//! inertias and stall torques, non-negative friction, damping and edge radius, and finite numbers.
//!
//! The paper prints the total mass m = 5.580 kg; it is not an independent parameter here but the
//! sum m_S + m_T + m_C ([`Params::m`]), which a test checks against the printed figure.

use crate::Real;
use core::fmt;

/// Which normal force the tread friction of eq (2) uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum NormalForce {
    /// The paper's expression m g / sin α (eq 2), which is what the paper simulated with and tuned
    /// its compensator to. The friction torque is μ_k m g r / sin α.
    #[default]
    Paper,
    /// The static normal force on the tread at an equilibrium, m g sin α: the weight's component
    /// along the tread normal n = (−cos α, sin α). The friction torque is μ_k m g r sin α.
    Static,
}

/// Smallest |sin α| used in the paper's 1/sin α factor (eqs 2, 3, 20).
///
/// The paper's normal force m g / sin α diverges as the tread assembly approaches vertical
/// (α → 0 or π). We evaluate it with max(|sin α|, 0.05), i.e. the factor is capped at 20
/// (α within 2.87° of vertical), and we take |sin α| so that friction stays dissipative for an
/// inverted robot (α outside (0, π)). Robots are never balanced near α = 0 on a step edge, so the
/// cap only keeps a falling simulation finite.
pub const MIN_SIN_ALPHA: f64 = 0.05;

/// A parameter failed validation when a [`Params`] was built.
///
/// Every variant names the parameter and carries the rejected value. Handle it by correcting
/// the named value: nothing was built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamError {
    /// The value is NaN or infinite.
    NotFinite {
        /// Parameter name as in the paper (`m_C`, `L_T`, ...).
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A mass is zero or negative.
    NonPositiveMass {
        /// Parameter name.
        name: &'static str,
        /// The rejected value \[kg\].
        value: f64,
    },
    /// A length (L_C, L_T, r, tread length) is zero or negative.
    NonPositiveLength {
        /// Parameter name.
        name: &'static str,
        /// The rejected value \[m\].
        value: f64,
    },
    /// A rotational inertia is zero or negative.
    NonPositiveInertia {
        /// Parameter name.
        name: &'static str,
        /// The rejected value [kg·m²].
        value: f64,
    },
    /// A motor stall torque is zero or negative.
    NonPositiveStallTorque {
        /// Parameter name.
        name: &'static str,
        /// The rejected value [N·m].
        value: f64,
    },
    /// Gravity is zero or negative.
    NonPositiveGravity {
        /// The rejected value [m/s²].
        value: f64,
    },
    /// The step-edge radius ρ is negative (ρ = 0 is a sharp edge and allowed).
    NegativeEdgeRadius {
        /// The rejected value \[m\].
        value: f64,
    },
    /// A friction coefficient (μ_k, μ_s, c_T, c_s) is negative.
    NegativeFriction {
        /// Parameter name.
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A back-EMF damping coefficient is negative.
    NegativeDamping {
        /// Parameter name.
        name: &'static str,
        /// The rejected value [N·m·s].
        value: f64,
    },
    /// A name given to [`ParamsBuilder::set`] is not a parameter.
    UnknownName,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::NotFinite { name, value } => write!(f, "parameter {name} must be finite, got {value}"),
            Self::NonPositiveMass { name, value } => write!(f, "mass {name} must be positive, got {value} kg"),
            Self::NonPositiveLength { name, value } => write!(f, "length {name} must be positive, got {value} m"),
            Self::NonPositiveInertia { name, value } => {
                write!(f, "inertia {name} must be positive, got {value} kg·m²")
            }
            Self::NonPositiveStallTorque { name, value } => {
                write!(f, "stall torque {name} must be positive, got {value} N·m")
            }
            Self::NonPositiveGravity { value } => write!(f, "gravity g must be positive, got {value} m/s²"),
            Self::NegativeEdgeRadius { value } => write!(f, "edge radius rho must be non-negative, got {value} m"),
            Self::NegativeFriction { name, value } => write!(f, "friction {name} must be non-negative, got {value}"),
            Self::NegativeDamping { name, value } => {
                write!(f, "damping {name} must be non-negative, got {value} N·m·s")
            }
            Self::UnknownName => write!(f, "unknown parameter name"),
        }
    }
}

impl core::error::Error for ParamError {}

/// How a value is checked; one per physical kind.
#[derive(Clone, Copy)]
enum Kind {
    Mass,
    Length,
    Inertia,
    StallTorque,
    Gravity,
    EdgeRadius,
    Friction,
    Damping,
}

fn check(kind: Kind, name: &'static str, value: f64) -> Result<(), ParamError> {
    if !value.is_finite() {
        return Err(ParamError::NotFinite { name, value });
    }
    let positive = value > 0.0;
    let non_negative = value >= 0.0;
    match kind {
        Kind::Mass if !positive => Err(ParamError::NonPositiveMass { name, value }),
        Kind::Length if !positive => Err(ParamError::NonPositiveLength { name, value }),
        Kind::Inertia if !positive => Err(ParamError::NonPositiveInertia { name, value }),
        Kind::StallTorque if !positive => Err(ParamError::NonPositiveStallTorque { name, value }),
        Kind::Gravity if !positive => Err(ParamError::NonPositiveGravity { value }),
        Kind::EdgeRadius if !non_negative => Err(ParamError::NegativeEdgeRadius { value }),
        Kind::Friction if !non_negative => Err(ParamError::NegativeFriction { name, value }),
        Kind::Damping if !non_negative => Err(ParamError::NegativeDamping { name, value }),
        _ => Ok(()),
    }
}

macro_rules! define_params {
    ($( $(#[doc = $doc:literal])* $field:ident, $name:literal, $kind:ident, $default:expr; )*) => {
        /// The robot's physical parameters (Table I), gravity and tread length, validated.
        ///
        /// Build with [`Params::switchblade`] (Table I) or [`Params::builder`]; read with the
        /// accessor named after the paper's symbol (`m_c()` for m_C, ...).
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Params<T> {
            $( $field: T, )*
            normal_force: NormalForce,
        }

        /// Unvalidated parameter values in `f64`, starting from Table I; [`ParamsBuilder::build`]
        /// validates them.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct ParamsBuilder {
            $( $(#[doc = $doc])* pub $field: f64, )*
            /// Normal-force model for the tread friction (eq 2).
            pub normal_force: NormalForce,
        }

        impl Default for ParamsBuilder {
            /// Table I of the paper, g = 9.81 m/s², tread length 2 L_T, μ_s = μ_k, c_s = c_T.
            fn default() -> Self {
                Self { $( $field: $default, )* normal_force: NormalForce::Paper }
            }
        }

        impl ParamsBuilder {
            /// Names of every scalar parameter, in the paper's spelling (`m_C`, `sigma_S`, ...).
            pub const NAMES: &'static [&'static str] = &[$( $name, )*];

            /// Sets a parameter by its paper name (`"m_C"`, `"L_T"`, `"rho"`, ...).
            ///
            /// # Errors
            /// [`ParamError::UnknownName`] if `name` is not in [`Self::NAMES`].
            pub fn set(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
                match name {
                    $( $name => { self.$field = value; Ok(()) } )*
                    _ => Err(ParamError::UnknownName),
                }
            }

            /// Reads a parameter by its paper name; `None` if there is no such parameter.
            #[must_use]
            pub fn get(&self, name: &str) -> Option<f64> {
                match name {
                    $( $name => Some(self.$field), )*
                    _ => None,
                }
            }

            /// Validates every value and builds the parameters in scalar type `T`.
            ///
            /// # Errors
            /// The first value that fails its check, as a typed [`ParamError`].
            pub fn build<T: Real>(&self) -> Result<Params<T>, ParamError> {
                // Check the value as it will be stored, so that an f64 too large for f32 is
                // rejected as not finite rather than becoming inf.
                $( check(Kind::$kind, $name, T::lit(self.$field).to_f64())?; )*
                Ok(Params { $( $field: T::lit(self.$field), )* normal_force: self.normal_force })
            }
        }

        impl<T: Real> Params<T> {
            $(
                $(#[doc = $doc])*
                #[must_use]
                #[inline]
                pub fn $field(&self) -> T { self.$field }
            )*

            /// Back to an editable builder (values converted to `f64`).
            #[must_use]
            pub fn to_builder(&self) -> ParamsBuilder {
                ParamsBuilder { $( $field: self.$field.to_f64(), )* normal_force: self.normal_force }
            }
        }
    };
}

define_params! {
    /// m_C, chassis mass \[kg\] (Table I: 3.662).
    m_c, "m_C", Mass, 3.662;
    /// m_T, mass of the combined tread assemblies \[kg\] (Table I: 1.828).
    m_t, "m_T", Mass, 1.828;
    /// m_S, mass of the combined tread sprockets \[kg\] (Table I: 0.090).
    m_s, "m_S", Mass, 0.090;
    /// L_C, distance from the chassis centre of mass to its pivot \[m\] (Table I: 0.122).
    l_c, "L_C", Length, 0.122;
    /// L_T, distance from the tread-assembly centre of mass to the pivot \[m\] (Table I: 0.126).
    l_t, "L_T", Length, 0.126;
    /// r, sprocket radius (sprocket axis to tread surface) \[m\] (Table I: 0.066).
    r, "r", Length, 0.066;
    /// ρ, radius of curvature of the step edge \[m\] (Table I: 0.011; 0 is a sharp edge).
    rho, "rho", EdgeRadius, 0.011;
    /// μ_k, kinetic friction coefficient between treads and tread assemblies (Table I: 0.216).
    mu_k, "mu_k", Friction, 0.216;
    /// μ_s, static counterpart of μ_k: the stiction bound of the treads. Not in the paper;
    /// defaults to μ_k.
    mu_s, "mu_s", Friction, 0.216;
    /// c_T, Coulomb friction torque between chassis and tread assemblies [N·m] (Table I: 2.261).
    c_t, "c_T", Friction, 2.261;
    /// c_s, static counterpart of c_T: the chassis stiction bound [N·m]. Not in the paper;
    /// defaults to c_T.
    c_s, "c_s", Friction, 2.261;
    /// σ_S, stall torque of the sprocket motors [N·m] (Table I: 4.127).
    sigma_s, "sigma_S", StallTorque, 4.127;
    /// ζ_S, back-EMF damping of the sprocket motors [N·m·s] (Table I: 0.187).
    zeta_s, "zeta_S", Damping, 0.187;
    /// σ_T, stall torque of the tread-assembly motors [N·m] (Table I: 31.595).
    sigma_t, "sigma_T", StallTorque, 31.595;
    /// ζ_T, back-EMF damping of the tread-assembly motors [N·m·s] (Table I: 13.478).
    zeta_t, "zeta_T", Damping, 13.478;
    /// J_SM, effective inertia of the sprocket motor coils [kg·m²] (Table I: 0.002).
    j_sm, "J_SM", Inertia, 0.002;
    /// J_TM, effective inertia of the tread-assembly motor coils [kg·m²] (Table I: 0.645).
    j_tm, "J_TM", Inertia, 0.645;
    /// J_C, chassis inertia [kg·m²] (Table I: 0.065).
    j_c, "J_C", Inertia, 0.065;
    /// J_T, tread-assembly inertia [kg·m²] (Table I: 0.022).
    j_t, "J_T", Inertia, 0.022;
    /// J_S, sprocket inertia [kg·m²] (Table I: 0.001).
    j_s, "J_S", Inertia, 0.001;
    /// g, gravitational acceleration [m/s²] (not in Table I; 9.81).
    g, "g", Gravity, 9.81;
    /// Length of the tread run a contact point can traverse, from the sprocket end \[m\]. The paper
    /// gives none; 2 L_T = 0.252 m puts the tread centre of mass at mid-tread and fits the
    /// paper's remark that a full traverse needs α* near 150°.
    tread_length, "tread_length", Length, 0.252;
}

/// Table I's printed total mass m \[kg\], kept only to check that the parts add up to it.
pub const TABLE_I_TOTAL_MASS: f64 = 5.580;

impl<T: Real> Params<T> {
    /// Table I of the paper (with g = 9.81 m/s², tread length 2 L_T, paper normal force).
    #[must_use]
    pub fn switchblade() -> Self {
        ParamsBuilder::default()
            .build()
            .unwrap_or_else(|_| unreachable!("Table I passes validation (tested)"))
    }

    /// A builder preloaded with Table I.
    #[must_use]
    pub fn builder() -> ParamsBuilder {
        ParamsBuilder::default()
    }

    /// Normal-force model of the tread friction (eq 2).
    #[must_use]
    pub fn normal_force(&self) -> NormalForce {
        self.normal_force
    }

    /// Total mass m = m_S + m_T + m_C \[kg\].
    #[must_use]
    #[inline]
    pub fn m(&self) -> T {
        self.m_s + self.m_t + self.m_c
    }

    /// r + ρ, distance from the edge centre to the sprocket axis along the tread normal \[m\].
    #[must_use]
    #[inline]
    pub fn r_rho(&self) -> T {
        self.r + self.rho
    }

    /// The same parameters in another scalar type (e.g. `f64` design → `f32` firmware).
    ///
    /// # Errors
    /// [`ParamError::NotFinite`] when a value does not fit the target type.
    pub fn cast<U: Real>(&self) -> Result<Params<U>, ParamError> {
        self.to_builder().build()
    }
}
