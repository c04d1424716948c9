//! `dlqe(A, G, C, QN, RN)`: the steady-state Kalman filter, python-control's convention, on
//! sb-control's Riccati code (the dual of `dlqr`).
//!
//! Every size is checked by sb-control's `dense` module first (the error names the cause). Up to
//! 8 states and 8 measurements the problem is embedded in the 8-state, 8-output one the
//! fixed-size solver is compiled for, with the extra states at A = 0 (stable, unseen, no noise)
//! and the extra outputs at C = 0, RN = 1 (both decouple exactly: the padded P, L are zero
//! outside the n×n and n×ny blocks); larger problems go to the dense doubling.

use nalgebra::{DMatrix, SMatrix};
use numpy::ndarray::Array1;
use numpy::IntoPyArray;
use pyo3::prelude::*;

use crate::design::Triple;
use crate::errors;

const MAX: usize = 8;

use crate::riccati::{dmatrix, to_py};

/// Steady-state Kalman filter, python-control's `dlqe`: for x[k+1] = A x[k] + B u[k] + G w[k],
/// y[k] = C x[k] + v[k], E{w wᵀ} = QN, E{v vᵀ} = RN, returns (L, P, E): the predictor gain L of
/// x̂[k+1] = A x̂[k] + B u[k] + L (y[k] − C x̂[k]), the a-priori error covariance P, and the
/// eigenvalues E of A − L C. Any size. TypeError for a wrong shape; DesignError naming the
/// cause: non-finite, QN or RN not symmetric, RN not positive definite, (C, A) not detectable,
/// (A, G) not stabilizable by the noise, no convergence.
#[pyfunction]
#[pyo3(signature = (A, G, C, QN, RN, *, method = "doubling", tol = 1e-12, max_iterations = 200_000))]
#[allow(non_snake_case, clippy::too_many_arguments)]
fn dlqe<'py>(
    py: Python<'py>,
    A: &Bound<'py, PyAny>,
    G: &Bound<'py, PyAny>,
    C: &Bound<'py, PyAny>,
    QN: &Bound<'py, PyAny>,
    RN: &Bound<'py, PyAny>,
    method: &str,
    tol: f64,
    max_iterations: usize,
) -> PyResult<Triple<'py>> {
    let settings = crate::design::riccati_settings(method, tol, max_iterations)?;
    let (a, g, c, qn, rn) = (dmatrix(A, "A")?, dmatrix(G, "G")?, dmatrix(C, "C")?, dmatrix(QN, "QN")?, dmatrix(RN, "RN")?);
    let n = a.nrows();
    let ny = c.nrows();
    if n > MAX || ny > MAX {
        // The dense dlqe checks what it solves; a method it lacks is named after the checks.
        if method != "doubling" {
            sb_control::dense::check_dlqe(&a, &g, &c, &qn, &rn).map_err(crate::riccati::error)?;
            return Err(errors::DesignError::new_err(format!(
                "method '{method}' is available up to {MAX} states and {MAX} measurements; dlqe uses doubling at {n} and {ny}"
            )));
        }
        let (l, p, e) = py
            .detach(move || sb_control::dense::dlqe(&a, &g, &c, &qn, &rn))
            .map_err(crate::riccati::error)?;
        return Ok((to_py(py, &l), to_py(py, &p), crate::riccati::to_py_complex(py, &e)));
    }
    // Every check of sb-control's dense design first, so the error names the cause.
    sb_control::dense::check_dlqe(&a, &g, &c, &qn, &rn).map_err(crate::riccati::error)?;
    let w = &g * &qn * g.transpose();
    let mut ap = SMatrix::<f64, MAX, MAX>::zeros();
    let mut wp = SMatrix::<f64, MAX, MAX>::zeros();
    let mut cp = SMatrix::<f64, MAX, MAX>::zeros();
    let mut rp = SMatrix::<f64, MAX, MAX>::identity();
    for i in 0..n {
        for j in 0..n {
            ap[(i, j)] = a[(i, j)];
            wp[(i, j)] = w[(i, j)];
        }
    }
    for i in 0..ny {
        for j in 0..n {
            cp[(i, j)] = c[(i, j)];
        }
        for j in 0..ny {
            rp[(i, j)] = rn[(i, j)];
        }
    }
    let id = SMatrix::<f64, MAX, MAX>::identity();
    let k = py
        .detach(move || sb_control::dlqe(&ap, &id, &cp, &wp, &rp, &settings))
        .map_err(errors::design)?;
    let l = DMatrix::from_fn(n, ny, |i, j| k.l[(i, j)]);
    let p = DMatrix::from_fn(n, n, |i, j| k.p[(i, j)]);
    let e = crate::design::eigenvalues_dyn(&a - &l * &c)?;
    Ok((to_py(py, &l), to_py(py, &p), Array1::from_vec(e).into_pyarray(py)))
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(dlqe, m)?)?;
    Ok(())
}
