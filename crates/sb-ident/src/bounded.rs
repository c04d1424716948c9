//! Bounded least squares as a QP in Clarabel: the same weighted, column-scaled problem as
//! [`crate::least_squares`], with positive inertias and stall torques and non-negative damping
//! and friction.
//!
//! In scaled variables z = D x (D the column norms): minimise ½ zᵀ(ÃᵀÃ)z − (Ãᵀb̃)ᵀz subject to
//! z_j ≥ D_j ℓ_j, written for Clarabel as −z + s = −D ℓ, s ≥ 0 (the nonnegative cone). P = ÃᵀÃ
//! is passed as its upper triangle in CSC form, as Clarabel requires.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus};

/// Solves min ‖W(A x − b)‖² s.t. x ≥ `lower`, with row weights `w` and column scales `scale`.
///
/// # Errors
/// A message when Clarabel fails or does not converge.
pub fn solve(
    a: &[Vec<f64>],
    b: &[f64],
    w: &[f64],
    scale: &[f64],
    lower: &[f64],
) -> Result<Vec<f64>, String> {
    let n = b.len();
    let p = scale.len();
    // Normal equations in scaled variables.
    let mut ata = vec![vec![0.0; p]; p];
    let mut atb = vec![0.0; p];
    for i in 0..n {
        let wi2 = w[i] * w[i];
        for j in 0..p {
            let aij = a[i][j] / scale[j];
            atb[j] += aij * b[i] * wi2;
            for k in j..p {
                ata[j][k] += aij * a[i][k] / scale[k] * wi2;
            }
        }
    }
    // Upper triangle, column by column.
    let mut colptr = vec![0];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for k in 0..p {
        for (j, row) in ata.iter().enumerate().take(k + 1) {
            rowval.push(j);
            nzval.push(row[k]);
        }
        colptr.push(rowval.len());
    }
    let pm = CscMatrix::new(p, p, colptr, rowval, nzval);
    let q: Vec<f64> = atb.iter().map(|v| -v).collect();
    let am = CscMatrix::new(p, p, (0..=p).collect(), (0..p).collect(), vec![-1.0; p]);
    let bc: Vec<f64> = (0..p).map(|j| -lower[j] * scale[j]).collect();
    let cones = [NonnegativeConeT(p)];
    let settings = DefaultSettings {
        verbose: false,
        ..DefaultSettings::default()
    };
    let mut solver = DefaultSolver::new(&pm, &q, &am, &bc, &cones, settings)
        .map_err(|e| format!("clarabel setup: {e:?}"))?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => Ok((0..p)
            .map(|j| (solver.solution.x[j] / scale[j]).max(lower[j]))
            .collect()),
        s => Err(format!("clarabel did not solve the bounded fit: {s:?}")),
    }
}
