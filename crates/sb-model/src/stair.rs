//! The stair a climb goes up, and where the climb of one edge starts and ends (issue 14).
//!
//! The frame is that of [`crate::kinematics`]: XY at the centre of the edge circle (radius ρ,
//! [`Params::rho`]), Y up. The step's top face is the line y = ρ to the left of the edge (x ≤ 0),
//! its riser the line x = ρ below it; the lower floor is y = ρ − rise. The next riser up is at
//! x = ρ − run. Climbing, the tread points down and to the right of the edge (α ∈ (π/2, π),
//! d = (sin α, cos α)), the sprocket end above and to the left.
//!
//! The tread assembly is a belt around two sprockets of radius r whose centres are `tread_length`
//! apart along d: the driven one at p_S, the far one at p_F = p_S + tread_length · d. From the
//! positions of [`crate::kinematics::pose`], with R = r + ρ,
//!
//! - p_S = R n − w d, so x_S = −R cos α − w sin α and y_S = R sin α − w cos α;
//! - p_F = R n + (L − w) d, so x_F = −R cos α + (L − w) sin α, y_F = R sin α + (L − w) cos α,
//!
//! L = `tread_length`. The lowest point of the far end is y_F − r.
//!
//! **The climb of one edge** (our definition; the paper gives none):
//! - it *starts* where the successive-perching approach leaves the robot: the tread on the
//!   edge and the far end resting on the lower floor, y_F − r = ρ − rise. At tread angle α that
//!   is the contact point at [`Stair::start_w`]
//!   w_S(α) = L − (ρ − rise + r − R sin α) / cos α;
//! - it *ends* with the straight run over the edge, w = L − the end clearance, where the far
//!   end's arc reaches the edge and the transition to the top face (the whole-staircase issue)
//!   takes over.
//!
//! As w grows the far end rises (∂y_F/∂w = −cos α > 0), so the floor is only touched at the
//! start. A climb also needs the far end to rest on the step below, within its run
//! (x_F ≤ ρ + run at the start), and the sprocket end to stay in front of the next riser
//! (x_S − r ≥ ρ − run). The chassis is not checked against the stair.

use crate::{Params, Real};
use core::fmt;

/// A step: rise and run \[m\]. The edge radius is the robot model's ρ ([`Params::rho`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stair<T: Real> {
    /// Rise, the height of the step \[m\].
    pub rise: T,
    /// Run, the depth of the step's top face \[m\].
    pub run: T,
}

/// A stair that no climb of this robot can go up, whatever the path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StairError {
    /// Rise or run is NaN or infinite.
    NotFinite,
    /// The rise must be positive.
    NonPositiveRise {
        /// The rise given \[m\].
        rise: f64,
    },
    /// The run must be positive.
    NonPositiveRun {
        /// The run given \[m\].
        run: f64,
    },
    /// The rise is more than the tread can span even vertical (α = π): tread_length + r + ρ.
    RiseBeyondTread {
        /// The rise given \[m\].
        rise: f64,
        /// The largest rise the tread can span \[m\].
        reach: f64,
    },
}

impl fmt::Display for StairError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotFinite => write!(f, "the stair's rise and run must be finite"),
            Self::NonPositiveRise { rise } => write!(f, "the rise must be positive, got {rise} m"),
            Self::NonPositiveRun { run } => write!(f, "the run must be positive, got {run} m"),
            Self::RiseBeyondTread { rise, reach } => write!(
                f,
                "a rise of {rise} m is more than the tread can span even vertical (tread length + r + rho = {reach} m)"
            ),
        }
    }
}

impl core::error::Error for StairError {}

impl<T: Real> Stair<T> {
    /// A common residential step: 0.178 m rise (7 in), 0.279 m run (11 in).
    #[must_use]
    pub fn residential() -> Self {
        Self { rise: T::lit(0.178), run: T::lit(0.279) }
    }

    /// A validated stair for the robot `p`.
    ///
    /// # Errors
    /// [`StairError`] for a non-finite or non-positive rise or run, or a rise beyond the tread.
    pub fn new(p: &Params<T>, rise: T, run: T) -> Result<Self, StairError> {
        if !(rise.finite() && run.finite()) {
            return Err(StairError::NotFinite);
        }
        if rise <= T::zero() {
            return Err(StairError::NonPositiveRise { rise: rise.to_f64() });
        }
        if run <= T::zero() {
            return Err(StairError::NonPositiveRun { run: run.to_f64() });
        }
        let reach = p.tread_length() + p.r() + p.rho();
        if rise >= reach {
            return Err(StairError::RiseBeyondTread { rise: rise.to_f64(), reach: reach.to_f64() });
        }
        Ok(Self { rise, run })
    }

    /// Height of the far end's lowest point above the lower floor, y_F − r − (ρ − rise) \[m\]:
    /// zero where the climb starts, negative where the far end would be under the floor.
    #[must_use]
    pub fn far_end_clearance(&self, p: &Params<T>, w: T, alpha: T) -> T {
        let (sa, ca) = alpha.sin_cos();
        p.r_rho() * sa + (p.tread_length() - w) * ca - p.r() - p.rho() + self.rise
    }

    /// Horizontal distance left of the lower step's far edge, ρ + run − x_F \[m\]: negative when
    /// the far end is beyond the step below (it would rest on nothing).
    #[must_use]
    pub fn far_end_within_run(&self, p: &Params<T>, w: T, alpha: T) -> T {
        let (sa, ca) = alpha.sin_cos();
        let x_far = -p.r_rho() * ca + (p.tread_length() - w) * sa;
        p.rho() + self.run - x_far
    }

    /// Horizontal distance of the sprocket end's arc in front of the next riser,
    /// x_S − r − (ρ − run) \[m\]: negative when it would be inside the riser.
    #[must_use]
    pub fn upper_end_clearance(&self, p: &Params<T>, w: T, alpha: T) -> T {
        let (sa, ca) = alpha.sin_cos();
        let x_s = -p.r_rho() * ca - w * sa;
        x_s - p.r() - (p.rho() - self.run)
    }

    /// The contact position w_S(α) where the climb starts at tread angle α: the far end on the
    /// lower floor. `None` when the tread does not point down (cos α ≥ 0), where no contact
    /// position puts the far end on the floor below.
    #[must_use]
    pub fn start_w(&self, p: &Params<T>, alpha: T) -> Option<T> {
        let (sa, ca) = alpha.sin_cos();
        if !(ca < T::zero()) {
            return None;
        }
        Some(p.tread_length() - (p.rho() - self.rise + p.r() - p.r_rho() * sa) / ca)
    }
}
