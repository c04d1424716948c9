//! Linearization of the reduced dynamics at an equilibrium (§III-C).
//!
//! The paper writes A = ∂f_l/∂x̃ at x̃ = 0 and B = Γ(x*). Since ẋ = f_l(x) + Γ(x) u and u* ≠ 0
//! (u₂* = −g m_C L_C / σ_T at the horizontal pose), the consistent Jacobian of the plant at the
//! equilibrium is A = ∂[f_l(x) + Γ(x) u*]/∂x; the paper's drops (∂Γ/∂x) u*. Both are offered
//! ([`Jacobian`]); [`Jacobian::Consistent`] is the default. At the horizontal equilibrium they
//! differ only in the position columns, by up to 2.6 (tools/reference_design.py).
//!
//! Derivatives are central differences with one Richardson extrapolation,
//! D = (4 D(δ/2) − D(δ)) / 3, error O(δ⁴); with δ = 10⁻³ the truncation is ~10⁻¹² and roundoff
//! ~10⁻¹³ (f64). The tests check the result against the symbolic Jacobian of
//! `tools/reference_design.py` (sympy, cross-checked there by complex step) to 10⁻⁷ relative.

use nalgebra::{Matrix6, Matrix6x2};
use sb_model::friction::FrictionLaw;
use sb_model::{Equilibrium, Params, Real, State, reduced_dynamics};

/// Which Jacobian to take for A (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Jacobian {
    /// A = ∂[f_l(x) + Γ(x) u*]/∂x: the plant's true linearization. Default.
    #[default]
    Consistent,
    /// A = ∂f_l/∂x, as printed in §III-C.
    Paper,
}

/// The linear model ẋ̃ = A x̃ + B ũ of §III-C.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Linearization<T: Real> {
    /// A [1/s, 1/s²].
    pub a: Matrix6<T>,
    /// B = Γ(x*).
    pub b: Matrix6x2<T>,
}

/// Linearizes the reduced NS dynamics at `eq`. `None` if the model cannot be evaluated there
/// (non-finite equilibrium).
#[must_use]
pub fn linearize<T: Real>(p: &Params<T>, eq: &Equilibrium<T>, jacobian: Jacobian) -> Option<Linearization<T>> {
    let x0 = eq.state();
    let u_star = eq.u;
    let g = |x: &State<T>| -> Option<State<T>> {
        let r = reduced_dynamics(p, x, FrictionLaw::Off)?;
        Some(match jacobian {
            Jacobian::Consistent => r.f_l + r.gamma * u_star,
            Jacobian::Paper => r.f_l,
        })
    };
    let delta = T::lit(1e-3);
    let two = T::lit(2.0);
    let central = |j: usize, d: T| -> Option<State<T>> {
        let mut plus = x0;
        let mut minus = x0;
        plus[j] += d;
        minus[j] -= d;
        Some((g(&plus)? - g(&minus)?) / (two * d))
    };
    let mut a = Matrix6::zeros();
    for j in 0..6 {
        let coarse = central(j, delta)?;
        let fine = central(j, delta / two)?;
        a.set_column(j, &((fine * T::lit(4.0) - coarse) / T::lit(3.0)));
    }
    let b = reduced_dynamics(p, &x0, FrictionLaw::Off)?.gamma;
    if !(a.iter().chain(b.iter()).all(|v| v.finite())) {
        return None;
    }
    Some(Linearization { a, b })
}
