//! `dlqe(A, G, C, QN, RN)`: the steady-state Kalman filter, python-control's convention, on
//! sb-control's Riccati code (the dual of `dlqr`).
//!
//! Any n ≤ 8 states, any number of noise inputs, ny ≤ 8 measurements: the problem is embedded
//! in the 8-state, 8-output one sb-control is compiled for, with the extra states at
//! A = 0 (stable, unseen, no noise) and the extra outputs at C = 0, RN = 1. Both decouple
//! exactly: the padded P, L are zero outside the n×n and n×ny blocks.

use nalgebra::{DMatrix, SMatrix};
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;

use crate::arrays::{array, shape_of, shape_str};
use crate::design::Triple;
use crate::errors::{self, type_error};

const MAX: usize = 8;

fn dmatrix(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<DMatrix<f64>> {
    let a = array(obj, name)?;
    let shape = shape_of(&a);
    let view = a.as_array();
    match shape.as_slice() {
        [r, c] => Ok(DMatrix::from_fn(*r, *c, |i, j| view[[i, j]])),
        _ => Err(type_error(format!("{name} must be a 2-D array, got shape {}", shape_str(&shape)))),
    }
}

fn to_py<'py>(py: Python<'py>, m: &DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// Steady-state Kalman filter, python-control's `dlqe`: for x[k+1] = A x[k] + B u[k] + G w[k],
/// y[k] = C x[k] + v[k], E{w wᵀ} = QN, E{v vᵀ} = RN, returns (L, P, E): the predictor gain L of
/// x̂[k+1] = A x̂[k] + B u[k] + L (y[k] − C x̂[k]), the a-priori error covariance P, and the
/// eigenvalues E of A − L C. n ≤ 8 states, ny ≤ 8 measurements.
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
    let nw = g.ncols();
    let want = |m: &DMatrix<f64>, name: &str, r: usize, cols: usize| {
        if m.shape() == (r, cols) {
            Ok(())
        } else {
            Err(type_error(format!("{name} must have shape {}, got {}", shape_str(&[r, cols]), shape_str(&[m.nrows(), m.ncols()]))))
        }
    };
    if !(1..=MAX).contains(&n) || a.ncols() != n {
        return Err(type_error(format!("A must be square with 1 to {MAX} states, got {}", shape_str(&[a.nrows(), a.ncols()]))));
    }
    if !(1..=MAX).contains(&ny) {
        return Err(type_error(format!("C must have 1 to {MAX} rows, got {ny}")));
    }
    want(&g, "G", n, nw)?;
    want(&c, "C", ny, n)?;
    want(&qn, "QN", nw, nw)?;
    want(&rn, "RN", ny, ny)?;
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
