//! The Dormand–Prince 5(4) Butcher tableau and its continuous extension.
//!
//! Coefficients of the method RK5(4)7M of J. R. Dormand and P. J. Prince, "A family of embedded
//! Runge–Kutta formulae", J. Comput. Appl. Math. 6(1):19–26, 1980 (the paper's reference [24]),
//! in the FSAL form used by the `DOPRI5` code of E. Hairer, S. P. Nørsett and G. Wanner,
//! *Solving Ordinary Differential Equations I*, 2nd ed., Springer 1993, §II.5 and §II.6
//! (Table 5.2; the dense-output coefficients `d1..d7` are those of `DOPRI5`'s `CONTD5`).
//!
//! The 5th-order weights `b` equal the last row of `a` (stage 7 is evaluated at the new point,
//! First Same As Last), so the propagated solution is the 5th-order one (local extrapolation)
//! and the embedded 4th-order solution only serves the error estimate `e = b − b̂`.

// Exact rationals as printed; written as quotients so a reader can check them against the paper.
#![allow(clippy::excessive_precision)]

/// Nodes c₂..c₅ (c₁ = 0, c₆ = c₇ = 1).
pub(crate) const C2: f64 = 1.0 / 5.0;
/// Node c₃.
pub(crate) const C3: f64 = 3.0 / 10.0;
/// Node c₄.
pub(crate) const C4: f64 = 4.0 / 5.0;
/// Node c₅.
pub(crate) const C5: f64 = 8.0 / 9.0;

pub(crate) const A21: f64 = 1.0 / 5.0;

pub(crate) const A31: f64 = 3.0 / 40.0;
pub(crate) const A32: f64 = 9.0 / 40.0;

pub(crate) const A41: f64 = 44.0 / 45.0;
pub(crate) const A42: f64 = -56.0 / 15.0;
pub(crate) const A43: f64 = 32.0 / 9.0;

pub(crate) const A51: f64 = 19372.0 / 6561.0;
pub(crate) const A52: f64 = -25360.0 / 2187.0;
pub(crate) const A53: f64 = 64448.0 / 6561.0;
pub(crate) const A54: f64 = -212.0 / 729.0;

pub(crate) const A61: f64 = 9017.0 / 3168.0;
pub(crate) const A62: f64 = -355.0 / 33.0;
pub(crate) const A63: f64 = 46732.0 / 5247.0;
pub(crate) const A64: f64 = 49.0 / 176.0;
pub(crate) const A65: f64 = -5103.0 / 18656.0;

/// Row 7 of `a` = the 5th-order weights b₁..b₆ (b₂ = 0, b₇ = 0).
pub(crate) const A71: f64 = 35.0 / 384.0;
pub(crate) const A73: f64 = 500.0 / 1113.0;
pub(crate) const A74: f64 = 125.0 / 192.0;
pub(crate) const A75: f64 = -2187.0 / 6784.0;
pub(crate) const A76: f64 = 11.0 / 84.0;

/// Error weights e = b − b̂ (e₂ = 0); `h·Σ eᵢ kᵢ` is the local error estimate of the 4th-order
/// embedded solution.
pub(crate) const E1: f64 = 71.0 / 57600.0;
pub(crate) const E3: f64 = -71.0 / 16695.0;
pub(crate) const E4: f64 = 71.0 / 1920.0;
pub(crate) const E5: f64 = -17253.0 / 339200.0;
pub(crate) const E6: f64 = 22.0 / 525.0;
pub(crate) const E7: f64 = -1.0 / 40.0;

/// Dense-output coefficients d₁..d₇ (d₂ = 0) of the 4th-order continuous extension
/// (Hairer–Nørsett–Wanner, `DOPRI5`/`CONTD5`; Shampine's interpolant in Hermite form).
pub(crate) const D1: f64 = -12715105075.0 / 11282082432.0;
pub(crate) const D3: f64 = 87487479700.0 / 32700410799.0;
pub(crate) const D4: f64 = -10690763975.0 / 1880347072.0;
pub(crate) const D5: f64 = 701980252875.0 / 199316789632.0;
pub(crate) const D6: f64 = -1453857185.0 / 822651844.0;
pub(crate) const D7: f64 = 69997945.0 / 29380423.0;

/// Order of the propagated solution; the step-size controller uses the error exponent 1/5.
pub(crate) const ORDER: i32 = 5;

#[cfg(test)]
mod tests {
    use super::*;

    const B: [f64; 7] = [A71, 0.0, A73, A74, A75, A76, 0.0];
    const C: [f64; 7] = [0.0, C2, C3, C4, C5, 1.0, 1.0];
    const A: [[f64; 7]; 7] = [
        [0.0; 7],
        [A21, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [A31, A32, 0.0, 0.0, 0.0, 0.0, 0.0],
        [A41, A42, A43, 0.0, 0.0, 0.0, 0.0],
        [A51, A52, A53, A54, 0.0, 0.0, 0.0],
        [A61, A62, A63, A64, A65, 0.0, 0.0],
        [A71, 0.0, A73, A74, A75, A76, 0.0],
    ];

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-14
    }

    #[test]
    fn rows_sum_to_nodes() {
        for i in 0..7 {
            let s: f64 = A[i].iter().sum();
            assert!(close(s, C[i]), "row {i}: {s} vs {}", C[i]);
        }
    }

    #[test]
    fn fifth_order_conditions() {
        let ac = |v: [f64; 7]| -> [f64; 7] {
            let mut out = [0.0; 7];
            for i in 0..7 {
                out[i] = (0..7).map(|j| A[i][j] * v[j]).sum();
            }
            out
        };
        let dot = |u: [f64; 7], v: [f64; 7]| -> f64 { (0..7).map(|i| u[i] * v[i]).sum() };
        let pw = |k: i32| -> [f64; 7] { C.map(|c| c.powi(k)) };
        // Order conditions up to 5 for the quadrature part and the "bushy" trees.
        assert!(close(dot(B, [1.0; 7]), 1.0));
        for k in 1..5 {
            assert!(close(dot(B, pw(k)), 1.0 / f64::from(k + 1)), "b·c^{k}");
        }
        assert!(close(dot(B, ac(C)), 1.0 / 6.0));
        assert!(close(dot(B, ac(pw(2))), 1.0 / 12.0));
        assert!(close(dot(B, ac(ac(C))), 1.0 / 24.0));
        assert!(close(dot(B, ac(pw(3))), 1.0 / 20.0));
        // Embedded weights b̂ = b − e are a consistent 4th-order rule.
        let e = [E1, 0.0, E3, E4, E5, E6, E7];
        let bh: [f64; 7] = core::array::from_fn(|i| B[i] - e[i]);
        assert!(close(dot(bh, [1.0; 7]), 1.0));
        for k in 1..4 {
            assert!(close(dot(bh, pw(k)), 1.0 / f64::from(k + 1)), "b̂·c^{k}");
        }
        assert!(close(dot(bh, ac(C)), 1.0 / 6.0));
        assert!(close(dot(bh, ac(ac(C))), 1.0 / 24.0));
    }

    #[test]
    fn dense_coefficients_sum_to_zero() {
        // The d-weights multiply stage derivatives of a polynomial correction that vanishes for
        // y' = const, so they must sum to 0.
        let s = D1 + D3 + D4 + D5 + D6 + D7;
        assert!(s.abs() < 1e-12, "{s}");
    }
}
