//! numpy ⇄ nalgebra for fixed-size vectors and matrices, with shape checks.
//!
//! Inputs are anything `numpy.asarray(x, dtype=float64)` accepts (arrays of any real dtype,
//! lists, tuples); what it cannot convert, and any shape other than the one expected, raise
//! `TypeError` naming the argument and both shapes. Outputs are fresh float64 arrays.

use crate::errors::type_error;
use nalgebra::{SMatrix, SVector};
use numpy::ndarray::{Array1, Array2};
use numpy::{AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArrayLikeDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;

/// Two matrices, e.g. (A, B).
pub(crate) type MatrixPair<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>);
/// Two vectors, e.g. (q, q̇).
pub(crate) type VectorPair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// A float64 view of an array-like argument.
pub(crate) type ArrayArg<'py> = PyArrayLikeDyn<'py, f64, AllowTypeChange>;

/// `(4,)`, `(8, 8)`: Python's spelling of a shape.
pub(crate) fn shape_str(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!("({})", shape.iter().map(usize::to_string).collect::<Vec<_>>().join(", ")),
    }
}

/// Converts an array-like argument to float64 (TypeError if numpy cannot).
pub(crate) fn array<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<ArrayArg<'py>> {
    obj.extract::<ArrayArg<'py>>().map_err(|e| {
        let ty = obj.get_type().name().map(|n| n.to_string()).unwrap_or_default();
        type_error(format!("{name} must be an array of real numbers, got {ty}: {e}"))
    })
}

/// The shape of an array argument.
pub(crate) fn shape_of(a: &ArrayArg<'_>) -> Vec<usize> {
    a.shape().to_vec()
}

/// An argument of shape exactly `expected`, or TypeError.
pub(crate) fn expect_shape(a: &ArrayArg<'_>, name: &str, expected: &[usize]) -> PyResult<()> {
    let shape = a.shape();
    if shape == expected {
        Ok(())
    } else {
        Err(type_error(format!(
            "{name} must have shape {}, got {}",
            shape_str(expected),
            shape_str(shape)
        )))
    }
}

/// A vector argument of shape (N,).
pub(crate) fn vector<const N: usize>(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<SVector<f64, N>> {
    let a = array(obj, name)?;
    expect_shape(&a, name, &[N])?;
    let view = a.as_array();
    Ok(SVector::<f64, N>::from_fn(|i, _| view[[i]]))
}

/// A matrix argument of shape (R, C).
pub(crate) fn matrix<const R: usize, const C: usize>(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<SMatrix<f64, R, C>> {
    let a = array(obj, name)?;
    expect_shape(&a, name, &[R, C])?;
    Ok(matrix_from(&a))
}

/// An (R, C) matrix from an argument whose shape was already checked.
pub(crate) fn matrix_from<const R: usize, const C: usize>(a: &ArrayArg<'_>) -> SMatrix<f64, R, C> {
    let view = a.as_array();
    SMatrix::<f64, R, C>::from_fn(|i, j| view[[i, j]])
}

/// A 1-D float64 array from any argument that converts (for sequences of samples).
pub(crate) fn samples(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
    let a = array(obj, name)?;
    if a.ndim() != 1 {
        return Err(type_error(format!("{name} must be one-dimensional, got shape {}", shape_str(a.shape()))));
    }
    Ok(a.as_array().iter().copied().collect())
}

/// A fixed-size vector as a new (N,) array.
pub(crate) fn to_vector<'py, const N: usize>(py: Python<'py>, v: &SVector<f64, N>) -> Bound<'py, PyArray1<f64>> {
    Array1::from_iter(v.iter().copied()).into_pyarray(py)
}

/// A fixed-size matrix as a new (R, C) array.
pub(crate) fn to_matrix<'py, const R: usize, const C: usize>(
    py: Python<'py>,
    m: &SMatrix<f64, R, C>,
) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((R, C), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// Rows of fixed-size vectors as a new (n, N) array.
pub(crate) fn to_rows<'py, const N: usize>(py: Python<'py>, rows: &[SVector<f64, N>]) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((rows.len(), N), |(i, j)| rows[i][j]).into_pyarray(py)
}

/// A slice as a new 1-D array.
pub(crate) fn to_array1<'py, T: numpy::Element + Copy>(py: Python<'py>, v: Vec<T>) -> Bound<'py, PyArray1<T>> {
    Array1::from_vec(v).into_pyarray(py)
}
