//! The friction compensator of eq (20) (§III-B, Fig. 3).

use crate::arrays::{array, shape_str};
use crate::errors::{self, type_error};
use crate::params::PyParams;
use nalgebra::Vector2;
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sb_control::FrictionCompensator;

/// u_F = (sat(ũ₁ a_S / b_S, a_S) / sin α, sat(ũ₂ a_T / b_T, a_T)) (eq 20).
#[pyclass(module = "switchblade", name = "FrictionCompensator", frozen, eq)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PyFrictionCompensator {
    pub(crate) inner: FrictionCompensator<f64>,
}

#[pymethods]
#[allow(non_snake_case)]
impl PyFrictionCompensator {
    /// Defaults: the paper's balancing experiment (§IV-D), a_S = 0.06, b_S = b_T = 0.04, a_T = 0.
    #[new]
    #[pyo3(signature = (a_S = 0.06, b_S = 0.04, a_T = 0.0, b_T = 0.04))]
    fn new(a_S: f64, b_S: f64, a_T: f64, b_T: f64) -> PyResult<Self> {
        FrictionCompensator::new(a_S, b_S, a_T, b_T).map(|inner| Self { inner }).map_err(errors::config)
    }
    /// The paper's compensator (§IV-D).
    #[staticmethod]
    fn paper() -> Self {
        Self { inner: FrictionCompensator::paper() }
    }
    /// No compensation (a_S = a_T = 0).
    #[staticmethod]
    fn off() -> Self {
        Self { inner: FrictionCompensator::off() }
    }
    #[getter]
    fn a_S(&self) -> f64 {
        self.inner.parameters().0
    }
    #[getter]
    fn b_S(&self) -> f64 {
        self.inner.parameters().1
    }
    #[getter]
    fn a_T(&self) -> f64 {
        self.inner.parameters().2
    }
    #[getter]
    fn b_T(&self) -> f64 {
        self.inner.parameters().3
    }
    /// {"a_S", "b_S", "a_T", "b_T"}.
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (a_s, b_s, a_t, b_t) = self.inner.parameters();
        let d = PyDict::new(py);
        d.set_item("a_S", a_s)?;
        d.set_item("b_S", b_s)?;
        d.set_item("a_T", a_t)?;
        d.set_item("b_T", b_t)?;
        Ok(d)
    }
    /// Whether a_S ≤ μ_k m g r / σ_S and a_T ≤ c_T / σ_T (§III-B).
    fn within_paper_bounds(&self, params: &Bound<'_, PyParams>) -> bool {
        self.inner.within_paper_bounds(&params.get().inner)
    }
    /// The paper's upper bounds (μ_k m g r / σ_S, c_T / σ_T) on (a_S, a_T).
    #[staticmethod]
    fn paper_bounds(params: &Bound<'_, PyParams>) -> (f64, f64) {
        let p = params.get().inner;
        (p.mu_k() * p.m() * p.g() * p.r() / p.sigma_s(), p.c_t() / p.sigma_t())
    }
    /// u_F for feedback command(s) ũ and tread angle(s) α [rad]: ũ (2,) with a scalar α gives
    /// (2,); ũ (n, 2) with α scalar or (n,) gives (n, 2).
    fn compensate<'py>(&self, py: Python<'py>, u_tilde: &Bound<'py, PyAny>, alpha: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let u = array(u_tilde, "u_tilde")?;
        let a = array(alpha, "alpha")?;
        let (us, ashape) = (u.shape().to_vec(), a.shape().to_vec());
        let uv = u.as_array();
        let av = a.as_array();
        let comp = |i: Option<usize>, alpha: f64| -> Vector2<f64> {
            let ut = match i {
                None => Vector2::new(uv[[0]], uv[[1]]),
                Some(i) => Vector2::new(uv[[i, 0]], uv[[i, 1]]),
            };
            self.inner.compensate(&ut, alpha)
        };
        match (us.as_slice(), ashape.as_slice()) {
            ([2], []) => {
                let v = comp(None, av[[]]);
                Ok(Array1::from_vec(vec![v[0], v[1]]).into_pyarray(py).into_any())
            }
            ([n, 2], []) => {
                let alpha = av[[]];
                let rows: Vec<Vector2<f64>> = (0..*n).map(|i| comp(Some(i), alpha)).collect();
                Ok(Array2::from_shape_fn((*n, 2), |(i, j)| rows[i][j]).into_pyarray(py).into_any())
            }
            ([n, 2], [m]) if n == m => {
                let rows: Vec<Vector2<f64>> = (0..*n).map(|i| comp(Some(i), av[[i]])).collect();
                Ok(Array2::from_shape_fn((*n, 2), |(i, j)| rows[i][j]).into_pyarray(py).into_any())
            }
            _ => Err(type_error(format!(
                "u_tilde must have shape (2,) with a scalar alpha, or (n, 2) with alpha scalar or (n,); got {} and {}",
                shape_str(&us),
                shape_str(&ashape)
            ))),
        }
    }
    fn __repr__(&self) -> String {
        let (a_s, b_s, a_t, b_t) = self.inner.parameters();
        format!("FrictionCompensator(a_S={a_s:?}, b_S={b_s:?}, a_T={a_t:?}, b_T={b_t:?})")
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyFrictionCompensator>()
}
