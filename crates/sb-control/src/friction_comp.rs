//! The friction compensator of eq (20) (§III-B, Fig. 3).
//!
//! u_F = ( sat(ũ₁ a_S / b_S, a_S) / sin α,  sat(ũ₂ a_T / b_T, a_T) ),  sat(v, a) = min(max(v, −a), a):
//! a steep line through the origin, saturated at ±a. It is driven by the sign of the feedback
//! command ũ rather than by the relative velocity, which optical encoders measure poorly near zero
//! (§III-B). The paper bounds a_S ≤ μ_k m g r / σ_S and a_T ≤ c_T / σ_T
//! ([`FrictionCompensator::within_paper_bounds`]). sin α is guarded as in the model
//! ([`sb_model::friction::guarded_sin`]): |sin α| ≥ 0.05.

use nalgebra::Vector2;
use sb_model::friction::guarded_sin;
use sb_model::{Input, Params, Real};

/// Parameters a_S, b_S, a_T, b_T of eq (20).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrictionCompensator<T: Real> {
    a_s: T,
    b_s: T,
    a_t: T,
    b_t: T,
}

/// A compensator parameter was negative (a) or not positive (b), or not finite.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct InvalidCompensator {
    /// The parameter's name (`a_S`, `b_S`, `a_T`, `b_T`).
    pub name: &'static str,
}

impl core::fmt::Display for InvalidCompensator {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "friction compensator parameter {} must be finite, a >= 0 and b > 0", self.name)
    }
}

impl core::error::Error for InvalidCompensator {}

impl<T: Real> FrictionCompensator<T> {
    /// Builds the compensator.
    ///
    /// # Errors
    /// [`InvalidCompensator`] naming the first parameter that is non-finite, a negative a, or a
    /// non-positive b.
    pub fn new(a_s: T, b_s: T, a_t: T, b_t: T) -> Result<Self, InvalidCompensator> {
        let ok_a = |a: T| a.finite() && a >= T::zero();
        let ok_b = |b: T| b.finite() && b > T::zero();
        if !ok_a(a_s) {
            return Err(InvalidCompensator { name: "a_S" });
        }
        if !ok_b(b_s) {
            return Err(InvalidCompensator { name: "b_S" });
        }
        if !ok_a(a_t) {
            return Err(InvalidCompensator { name: "a_T" });
        }
        if !ok_b(b_t) {
            return Err(InvalidCompensator { name: "b_T" });
        }
        Ok(Self { a_s, b_s, a_t, b_t })
    }

    /// The paper's balancing experiment (§IV-D): a_S = 0.06, b_S = b_T = 0.04, a_T = 0.
    #[must_use]
    pub fn paper() -> Self {
        Self { a_s: T::lit(0.06), b_s: T::lit(0.04), a_t: T::zero(), b_t: T::lit(0.04) }
    }

    /// No compensation (a_S = a_T = 0; b as in [`Self::paper`]).
    #[must_use]
    pub fn off() -> Self {
        Self { a_s: T::zero(), ..Self::paper() }
    }

    /// (a_S, b_S, a_T, b_T).
    #[must_use]
    pub fn parameters(&self) -> (T, T, T, T) {
        (self.a_s, self.b_s, self.a_t, self.b_t)
    }

    /// Whether a_S ≤ μ_k m g r / σ_S and a_T ≤ c_T / σ_T (§III-B).
    #[must_use]
    pub fn within_paper_bounds(&self, p: &Params<T>) -> bool {
        self.a_s <= p.mu_k() * p.m() * p.g() * p.r() / p.sigma_s() && self.a_t <= p.c_t() / p.sigma_t()
    }

    /// u_F of eq (20) for feedback command ũ and tread angle α \[rad\]. Finite for finite input;
    /// a NaN component of ũ gives 0 in that component.
    #[must_use]
    pub fn compensate(&self, u_tilde: &Input<T>, alpha: T) -> Input<T> {
        let line = |u: T, a: T, b: T| {
            let v = u * a / b;
            if v > a {
                a
            } else if v < -a {
                -a
            } else if v.partial_cmp(&v).is_some() {
                v
            } else {
                T::zero()
            }
        };
        Vector2::new(line(u_tilde[0], self.a_s, self.b_s) / guarded_sin(alpha), line(u_tilde[1], self.a_t, self.b_t))
    }
}
