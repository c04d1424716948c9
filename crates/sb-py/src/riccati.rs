//! `dare(A, B, Q, R, S=None, E=None)` at any size, python-control's convention, on sb-control's
//! `dense` module, and the pieces `dlqr` and `dlqe` share with it: dynamic matrices in and out,
//! and the Riccati errors as Python exceptions (a wrong shape is a TypeError, every other cause
//! a DesignError, a ValueError, with the cause named).

use nalgebra::DMatrix;
use numpy::ndarray::{Array1, Array2};
use numpy::{Complex64, IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::arrays::{array, shape_of, shape_str};
use crate::errors::{self, type_error};
use sb_control::dense::DareError;

/// A 2-D array argument as a dynamic matrix.
pub(crate) fn dmatrix(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<DMatrix<f64>> {
    let a = array(obj, name)?;
    let shape = shape_of(&a);
    let view = a.as_array();
    match shape.as_slice() {
        [r, c] => Ok(DMatrix::from_fn(*r, *c, |i, j| view[[i, j]])),
        _ => Err(type_error(format!("{name} must be a 2-D array, got shape {}", shape_str(&shape)))),
    }
}

/// A dynamic matrix as a NumPy array.
pub(crate) fn to_py<'py>(py: Python<'py>, m: &DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// Complex eigenvalues as a NumPy array.
pub(crate) fn to_py_complex<'py>(py: Python<'py>, e: &[nalgebra::Complex<f64>]) -> Bound<'py, PyArray1<Complex64>> {
    Array1::from_iter(e.iter().map(|z| Complex64::new(z.re, z.im))).into_pyarray(py)
}

/// A Riccati error as the Python exception for its cause.
pub(crate) fn error(e: DareError) -> PyErr {
    match e {
        DareError::Shape { .. } => type_error(e.to_string()),
        other => errors::DesignError::new_err(other.to_string()),
    }
}

/// Discrete algebraic Riccati equation, python-control's `dare(A, B, Q, R, S)`: returns
/// (X, L, G) with X the stabilizing solution of X = AᵀXA − (AᵀXB + S)(BᵀXB + R)⁻¹(BᵀXA + Sᵀ) + Q,
/// L the closed-loop eigenvalues of A − B G and G = (BᵀXB + R)⁻¹(BᵀXA + Sᵀ). Any number of
/// states and inputs. E must be None or the identity (the generalized equation is not
/// supported). TypeError for a wrong shape; DesignError (a ValueError) naming the cause for a
/// non-finite entry, R not positive definite, Q − S R⁻¹ Sᵀ not positive semidefinite, (A, B) not
/// stabilizable, (Q, A) not detectable, or no convergence.
#[pyfunction]
#[pyo3(signature = (A, B, Q, R, S = None, E = None))]
#[allow(non_snake_case)]
#[allow(clippy::type_complexity)]
fn dare<'py>(
    py: Python<'py>,
    A: &Bound<'py, PyAny>,
    B: &Bound<'py, PyAny>,
    Q: &Bound<'py, PyAny>,
    R: &Bound<'py, PyAny>,
    S: Option<&Bound<'py, PyAny>>,
    E: Option<&Bound<'py, PyAny>>,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<Complex64>>, Bound<'py, PyArray2<f64>>)> {
    let (a, b, q, r) = (dmatrix(A, "A")?, dmatrix(B, "B")?, dmatrix(Q, "Q")?, dmatrix(R, "R")?);
    let s = S.map(|s| dmatrix(s, "S")).transpose()?;
    if let Some(e) = E {
        let e = dmatrix(e, "E")?;
        if e.shape() != a.shape() || (&e - DMatrix::identity(a.nrows(), a.ncols())).amax() != 0.0 {
            return Err(errors::DesignError::new_err("E must be None or the identity: the generalized DARE is not supported"));
        }
    }
    let sol = py.detach(move || sb_control::dense::dare(&a, &b, &q, &r, s.as_ref())).map_err(error)?;
    Ok((to_py(py, &sol.x), to_py_complex(py, &sol.eigenvalues), to_py(py, &sol.g)))
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(dare, m)?)?;
    Ok(())
}
