//! # sb-ident — in-situ parameter identification (issue 8, paper §IV-A)
//!
//! The paper determined its stall torques, back-EMF damping, rotational inertias and friction
//! coefficients "empirically with an in situ characterization ... a least squares algorithm".
//! This crate does that for any robot of the same shape: log a few excitation runs (MCAP, the
//! channels of `sb_sim::log`), give the measured masses and lengths, get Table I's other eleven
//! figures — σ_S, ζ_S, σ_T, ζ_T, J_SM, J_TM, J_C, J_T, J_S, μ_k, c_T — with confidence
//! intervals, as a parameter file every command reads (`--params`).
//!
//! ## Identifiability (why two setups)
//! The equations of motion are linear in the eleven unknowns once the accelerations are known
//! ([`regressor`]). From torque-free data only ratios of inertias and torques would follow;
//! **gravity fixes the scale**: m, L and g are measured, and the gravity torques in F(q) (and on
//! the edge the known translational inertia m and the no-slip coupling) enter every equation
//! with known coefficients.
//! - **Supported** (fixture: tread assemblies clamped at α = A, sprocket axis fixed, treads off
//!   the ground, chassis free to swing on the pivot — a driven pendulum): two equations, the
//!   sprocket (φ) and the chassis (θ). They give σ_S, ζ_S, J_SM, J_S (sprocket loop), σ_T, ζ_T,
//!   c_T and only the **sum** J_C + J_TM (with α̇ = 0 both multiply θ̈). J_T never appears (α is
//!   clamped) and neither does μ_k: with the treads unloaded the tread normal force is zero (our
//!   modelling assumption, see [`regressor`]).
//! - **Edge** (balancing on a step edge under the paper's controller, with a multisine added to
//!   the feedforward): the no-slip projections give the spin, roll and chassis equations. α̈
//!   and θ̈ move independently, which separates J_T, J_TM and J_C, and the treads slide both
//!   ways under the normal force m g / sin α, which gives μ_k.
//!
//! Together every parameter is excited; either alone is rank-deficient, and the rank test says
//! which combinations are missing ([`IdentError::Unidentifiable`]).
//!
//! ## Stiction
//! Samples in stiction are not thrown away and not modelled with an unknown force: a contact's
//! friction enters a window's equations only if the contact slides one way throughout the window;
//! otherwise its force is eliminated by projecting onto the null space of its constraint row,
//! which is valid whether it sticks or slides ([`regressor`]).
//!
//! ## Module map
//! - [`unknowns`]: the eleven parameters, names, units, bounds.
//! - [`recording`]: MCAP → segments of (t, q, q̇, u) with their setup ([`json`] reads messages).
//! - [`differentiator`]: the Savitzky–Golay smoothing differentiator.
//! - [`regressor`]: window-integrated, projected equations A p = b.
//! - [`least_squares`]: faer QR, weights, ±2σ, condition number, rank test.
//! - [`bounded`]: the same problem with physical bounds as a Clarabel QP.
//! - [`mod@identify`]: the pipeline and the table / parameter file.
//! - [`rig`]: the supported robot's reduced hybrid plant (chassis stick/slip).
//! - [`excitation`]: multisines and the `excite` runs (fixture, then edge) and their log.
//! - [`cli`]: `switchblade excite` and `switchblade ident`.
#![warn(missing_docs)]

pub mod bounded;
pub mod cli;
pub mod differentiator;
pub mod excitation;
pub mod identify;
pub mod json;
pub mod least_squares;
pub mod recording;
pub mod regressor;
pub mod rig;
pub mod unknowns;

pub use identify::{IdentSettings, Identification, identify};
pub use recording::{Sample, Segment, Setup, Source};
pub use regressor::{Differentiator, RegressorSettings};
pub use unknowns::Unknown;

/// Why an identification could not be made.
#[derive(Clone, Debug, PartialEq)]
pub enum IdentError {
    /// A log could not be read or has no usable samples. Check the file and its channels.
    Log(String),
    /// The base parameters (masses, lengths) are invalid.
    Param(sb_model::ParamError),
    /// There are no complete windows.
    NoData(String),
    /// The data do not excite every free parameter: `unexcited` never appear; each combination
    /// is a direction the data cannot tell apart (relative singular value, coefficients in
    /// column-scaled units). Record a richer excitation (both setups, both motors), or hold
    /// parameters fixed (`--fix NAME`).
    Unidentifiable {
        /// Parameters whose regressor column is zero.
        unexcited: Vec<&'static str>,
        /// (relative singular value, "+0.71·sigma_T -0.71·c_T").
        combinations: Vec<(f64, String)>,
        /// Rows in the regressor.
        rows: usize,
    },
    /// The bounded fit failed.
    Solver(String),
}

impl core::fmt::Display for IdentError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Log(m) => write!(f, "{m}"),
            Self::Param(e) => write!(f, "invalid base parameters: {e}"),
            Self::NoData(m) => write!(f, "{m}"),
            Self::Unidentifiable {
                unexcited,
                combinations,
                rows,
            } => {
                write!(
                    f,
                    "too little excitation: the {rows} rows cannot identify every parameter."
                )?;
                if !unexcited.is_empty() {
                    write!(f, "\n  never excited: {}", unexcited.join(", "))?;
                }
                for (rel, c) in combinations {
                    write!(
                        f,
                        "\n  not separable (singular value {rel:.1e} of the largest): {c}"
                    )?;
                }
                write!(
                    f,
                    "\n  record an excitation run with both setups and both motors driven (switchblade excite), or hold parameters with --fix NAME"
                )
            }
            Self::Solver(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for IdentError {}
