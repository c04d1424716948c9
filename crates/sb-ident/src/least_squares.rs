//! Unbounded least squares (faer QR), with the confidence intervals, the condition number and
//! the rank test.
//!
//! - **Scaling.** Columns are divided by their norms before anything else (the parameters span
//!   kg·m² to N·m), so the condition number and the rank test are about the *excitation*, not
//!   the units. The reported condition number is that of the weighted, column-scaled regressor.
//! - **Weighting.** Equation kinds differ in scale (a sprocket row carries ~0.1 N·m, a chassis
//!   row ~10 N·m). A first unweighted solve gives the residual RMS σ_k of each kind; the rows
//!   are then weighted by 1/σ_k and solved again (two-step feasible weighted least squares).
//! - **Rank.** The singular values s_i of the scaled, weighted regressor (faer SVD); a direction
//!   with s_i < `rank_tol` · s_max is unidentifiable. Its right singular vector, mapped back to
//!   the parameters, names the combination the data cannot tell apart; a column that is zero
//!   names a parameter the data never excites.
//! - **Confidence intervals.** Asymptotic: Cov(p̂) = σ̂² (AᵀWA)⁻¹ = σ̂² R⁻¹R⁻ᵀ (R from the QR
//!   of the weighted regressor), σ̂² = ‖W^{1/2} r‖²/(n − p). They treat the rows as independent
//!   and the regressor as exact, i.e. they ignore the correlation the differentiator and the
//!   estimators introduce between neighbouring windows and the noise in the regressor itself;
//!   they are printed as ±2σ.

use faer::Mat;
use faer::prelude::*;

/// The result of the unbounded fit.
#[derive(Clone, Debug, PartialEq)]
pub struct LeastSquares {
    /// Estimates of the free parameters (in the order of the columns passed).
    pub x: Vec<f64>,
    /// Their standard deviations (asymptotic).
    pub sigma: Vec<f64>,
    /// Row weights used (1/σ_k of the row's kind).
    pub weights: Vec<f64>,
    /// Residual RMS of each kind, after the weighted solve [N·m].
    pub kind_rms: Vec<f64>,
    /// Rows per kind.
    pub kind_rows: Vec<usize>,
    /// Singular values of the weighted, column-scaled regressor, largest first.
    pub singular_values: Vec<f64>,
    /// Column norms used for the scaling (of the weighted regressor).
    pub scale: Vec<f64>,
    /// Condition number s_max/s_min of the weighted, column-scaled regressor.
    pub condition_number: f64,
    /// Condition number of the weighted regressor without column scaling.
    pub condition_number_raw: f64,
}

/// A rank-deficiency found by [`solve`].
#[derive(Clone, Debug, PartialEq)]
pub struct Deficiency {
    /// Columns that are identically zero (never excited).
    pub zero_columns: Vec<usize>,
    /// Null directions over the remaining columns: (relative singular value, coefficients per
    /// column in scaled units, largest first).
    pub directions: Vec<(f64, Vec<(usize, f64)>)>,
}

fn weighted(a: &[Vec<f64>], b: &[f64], w: &[f64], scale: &[f64]) -> (Mat<f64>, Mat<f64>) {
    let n = b.len();
    let p = scale.len();
    let am = Mat::from_fn(n, p, |i, j| a[i][j] * w[i] / scale[j]);
    let bm = Mat::from_fn(n, 1, |i, _| b[i] * w[i]);
    (am, bm)
}

fn svd_values(m: &Mat<f64>) -> Vec<f64> {
    m.singular_values().unwrap_or_default()
}

/// Solves A x ≈ b (rows `a`, kinds `kind` with `kinds` kinds).
///
/// # Errors
/// [`Deficiency`] when the scaled regressor is rank-deficient at `rank_tol`.
pub fn solve(
    a: &[Vec<f64>],
    b: &[f64],
    kind: &[usize],
    kinds: usize,
    rank_tol: f64,
) -> Result<LeastSquares, Deficiency> {
    let n = b.len();
    let p = a.first().map_or(0, Vec::len);
    let mut w = vec![1.0; n];
    let column_norms = |w: &[f64]| -> Vec<f64> {
        (0..p)
            .map(|j| (0..n).map(|i| (a[i][j] * w[i]).powi(2)).sum::<f64>().sqrt())
            .collect()
    };
    // Rank test on the unweighted, scaled regressor (weights cannot create rank).
    let norms = column_norms(&w);
    let max_norm = norms.iter().cloned().fold(0.0, f64::max);
    let zero_columns: Vec<usize> = (0..p)
        .filter(|&j| !(norms[j] > 1e-12 * max_norm.max(1e-300)))
        .collect();
    if !zero_columns.is_empty() || n < p {
        let live: Vec<usize> = (0..p).filter(|j| !zero_columns.contains(j)).collect();
        let directions = null_directions(a, b, &w, &norms, &live, rank_tol);
        return Err(Deficiency {
            zero_columns,
            directions,
        });
    }
    let all: Vec<usize> = (0..p).collect();
    let directions = null_directions(a, b, &w, &norms, &all, rank_tol);
    if !directions.is_empty() {
        return Err(Deficiency {
            zero_columns,
            directions,
        });
    }
    let mut x = vec![0.0; p];
    let mut kind_rms = vec![0.0; kinds];
    let mut kind_rows = vec![0usize; kinds];
    for pass in 0..2 {
        let scale = column_norms(&w);
        let (am, bm) = weighted(a, b, &w, &scale);
        let sol = am.qr().solve_lstsq(&bm);
        x = (0..p).map(|j| sol[(j, 0)] / scale[j]).collect();
        // Residual RMS per kind (unweighted residuals).
        let mut ss = vec![0.0; kinds];
        kind_rows = vec![0; kinds];
        for i in 0..n {
            let r: f64 = (0..p).map(|j| a[i][j] * x[j]).sum::<f64>() - b[i];
            ss[kind[i]] += r * r;
            kind_rows[kind[i]] += 1;
        }
        let pooled = (ss.iter().sum::<f64>() / n.max(1) as f64).sqrt();
        kind_rms = (0..kinds)
            .map(|k| {
                if kind_rows[k] > 0 {
                    (ss[k] / kind_rows[k] as f64).sqrt()
                } else {
                    0.0
                }
            })
            .collect();
        if pass == 0 {
            let floor = 1e-9 * pooled.max(1e-300);
            for i in 0..n {
                // Few rows of a kind: trust the pooled RMS more than their own.
                let k = kind[i];
                let s = if kind_rows[k] >= 20 {
                    kind_rms[k]
                } else {
                    pooled
                };
                w[i] = 1.0 / s.max(floor);
            }
        }
    }
    let scale = column_norms(&w);
    let (am, bm) = weighted(a, b, &w, &scale);
    let resid: f64 = (0..n)
        .map(|i| {
            let r: f64 = (0..p).map(|j| am[(i, j)] * x[j] * scale[j]).sum::<f64>() - bm[(i, 0)];
            r * r
        })
        .sum();
    let dof = (n - p).max(1) as f64;
    let s2 = resid / dof;
    // Cov(z) = s² (RᵀR)⁻¹ in scaled units: invert R, then Rinv Rinvᵀ.
    let qr = am.qr();
    let r = qr.thin_R();
    let mut rinv = Mat::<f64>::identity(p, p);
    r.solve_upper_triangular_in_place(rinv.as_mut());
    let sigma = (0..p)
        .map(|j| {
            let v: f64 = (0..p).map(|k| rinv[(j, k)].powi(2)).sum();
            (s2 * v).sqrt() / scale[j]
        })
        .collect();
    let sv = svd_values(&am);
    let condition_number = sv.first().copied().unwrap_or(0.0) / sv.last().copied().unwrap_or(0.0);
    let raw = Mat::from_fn(n, p, |i, j| a[i][j] * w[i]);
    let sv_raw = svd_values(&raw);
    let condition_number_raw =
        sv_raw.first().copied().unwrap_or(0.0) / sv_raw.last().copied().unwrap_or(0.0);
    Ok(LeastSquares {
        x,
        sigma,
        weights: w,
        kind_rms,
        kind_rows,
        singular_values: sv,
        scale,
        condition_number,
        condition_number_raw,
    })
}

fn null_directions(
    a: &[Vec<f64>],
    b: &[f64],
    w: &[f64],
    norms: &[f64],
    live: &[usize],
    rank_tol: f64,
) -> Vec<(f64, Vec<(usize, f64)>)> {
    let n = b.len();
    if live.is_empty() {
        return Vec::new();
    }
    let m = Mat::from_fn(n.max(live.len()), live.len(), |i, j| {
        if i < n {
            a[i][live[j]] * w[i] / norms[live[j]]
        } else {
            0.0
        }
    });
    let Ok(svd) = m.thin_svd() else {
        return Vec::new();
    };
    let s = svd.S().column_vector();
    let smax = s[0];
    let v = svd.V();
    let mut out = Vec::new();
    for k in 0..live.len() {
        let rel = s[k] / smax;
        if rel < rank_tol {
            let mut coeffs: Vec<(usize, f64)> = (0..live.len())
                .map(|j| (live[j], v[(j, k)]))
                .filter(|(_, c)| c.abs() > 0.05)
                .collect();
            coeffs.sort_by(|x, y| y.1.abs().total_cmp(&x.1.abs()));
            out.push((rel, coeffs));
        }
    }
    out
}
