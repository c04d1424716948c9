//! The model of sb-model: M(q), F(q, q̇), B, friction, energies, contact modes and projected
//! accelerations (eqs 1–12), reduced dynamics (eq 19), equilibrium manifold (eqs 13–17), poses.

use crate::arrays::{VectorPair, to_matrix, to_vector, vector};
use crate::errors::{self, value};
use crate::params::PyParams;
use nalgebra::{SMatrix, Vector2};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sb_model::constraints::{self, Mode};
use sb_model::friction::FrictionLaw;
use sb_model::{Coords, Equilibrium, Input, Params, State};

/// Parses a friction law name: "coulomb" (eq 3), "smooth" (tanh of `width`), "off". The
/// signatures' default width, 0.01 rad/s, is the bindings' own choice (sb-model has none).
pub(crate) fn parse_law(law: &str, width: f64) -> PyResult<FrictionLaw<f64>> {
    match law {
        "coulomb" => Ok(FrictionLaw::Coulomb),
        "off" => Ok(FrictionLaw::Off),
        "smooth" if width.is_finite() && width > 0.0 => Ok(FrictionLaw::Smooth { width }),
        "smooth" => Err(value(format!("smooth friction width must be positive and finite, got {width}"))),
        other => Err(value(format!("law must be \"coulomb\", \"smooth\" or \"off\", got {other:?}"))),
    }
}

/// Parses a contact mode: "NS", "T", "C", "TC" (the paper's names).
pub(crate) fn parse_mode(mode: &str) -> PyResult<Mode> {
    Mode::ALL
        .into_iter()
        .find(|m| m.name() == mode)
        .ok_or_else(|| value(format!("mode must be one of \"NS\", \"T\", \"C\", \"TC\", got {mode:?}")))
}

fn p(params: &Bound<'_, PyParams>) -> Params<f64> {
    params.get().inner
}

/// M(q), symmetric positive definite, (4, 4) [kg, kg·m, kg·m²], q = (w, φ, α, θ).
#[pyfunction]
fn mass_matrix<'py>(py: Python<'py>, params: &Bound<'py, PyParams>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let q: Coords<f64> = vector(q, "q")?;
    Ok(to_matrix(py, &sb_model::mass_matrix(&p(params), &q)))
}

/// F(q, q̇) of eq (1), (4,) [N, N·m]: Coriolis, centrifugal and gravity terms.
#[pyfunction]
fn bias_vector<'py>(
    py: Python<'py>,
    params: &Bound<'py, PyParams>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let (q, qd): (Coords<f64>, Coords<f64>) = (vector(q, "q")?, vector(qd, "qd")?);
    Ok(to_vector(py, &sb_model::bias_vector(&p(params), &q, &qd)))
}

/// B of eq (4), (4, 2).
#[pyfunction]
fn input_matrix(py: Python<'_>) -> Bound<'_, PyArray2<f64>> {
    to_matrix(py, &sb_model::input_matrix::<f64>())
}

/// Motor torques τ = Σu − Z(q̇) (eq 5), (2,) [N·m].
#[pyfunction]
fn motor_torque<'py>(
    py: Python<'py>,
    params: &Bound<'py, PyParams>,
    u: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let (u, qd): (Input<f64>, Coords<f64>) = (vector(u, "u")?, vector(qd, "qd")?);
    Ok(to_vector(py, &sb_model::motor_torque(&p(params), &u, &qd)))
}

/// Coulomb friction δP/δq̇ (eqs 2–3), (4,).
#[pyfunction]
#[pyo3(signature = (params, q, qd, law = "coulomb", width = 0.01))]
fn friction_force<'py>(
    py: Python<'py>,
    params: &Bound<'py, PyParams>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    law: &str,
    width: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let law = parse_law(law, width)?;
    let (q, qd): (Coords<f64>, Coords<f64>) = (vector(q, "q")?, vector(qd, "qd")?);
    Ok(to_vector(py, &sb_model::friction_force(&p(params), &q, &qd, law)))
}

/// Q = B τ + δP/δq̇ − F(q, q̇) (eq 6), (4,): M q̈ = Q (+ Aᵀλ).
#[pyfunction]
#[pyo3(signature = (params, q, qd, u, law = "coulomb", width = 0.01))]
fn applied_force<'py>(
    py: Python<'py>,
    params: &Bound<'py, PyParams>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    u: &Bound<'py, PyAny>,
    law: &str,
    width: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let law = parse_law(law, width)?;
    let (q, qd, u): (Coords<f64>, Coords<f64>, Input<f64>) = (vector(q, "q")?, vector(qd, "qd")?, vector(u, "u")?);
    Ok(to_vector(py, &sb_model::applied_force(&p(params), &q, &qd, &u, law)))
}

/// Kinetic energy T(q, q̇) [J].
#[pyfunction]
fn kinetic_energy(params: &Bound<'_, PyParams>, q: &Bound<'_, PyAny>, qd: &Bound<'_, PyAny>) -> PyResult<f64> {
    let (q, qd): (Coords<f64>, Coords<f64>) = (vector(q, "q")?, vector(qd, "qd")?);
    Ok(sb_model::kinetic_energy(&p(params), &q, &qd))
}

/// Potential energy V(q) [J].
#[pyfunction]
fn potential_energy(params: &Bound<'_, PyParams>, q: &Bound<'_, PyAny>) -> PyResult<f64> {
    let q: Coords<f64> = vector(q, "q")?;
    Ok(sb_model::potential_energy(&p(params), &q))
}

/// Projected accelerations (eq 12) and constraint forces (eq 8) in one contact mode.
#[pyfunction]
#[pyo3(signature = (params, mode, q, qd, u, law = "coulomb", width = 0.01, normalised = false))]
#[allow(clippy::too_many_arguments)]
fn projected_dynamics<'py>(
    py: Python<'py>,
    params: &Bound<'py, PyParams>,
    mode: &str,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    u: &Bound<'py, PyAny>,
    law: &str,
    width: f64,
    normalised: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let mode = parse_mode(mode)?;
    let law = parse_law(law, width)?;
    let (q, qd, u): (Coords<f64>, Coords<f64>, Input<f64>) = (vector(q, "q")?, vector(qd, "qd")?, vector(u, "u")?);
    let params = p(params);
    let m = sb_model::mass_matrix(&params, &q);
    let force = sb_model::applied_force(&params, &q, &qd, &u, law);
    let d = constraints::projected_dynamics_from(&params, mode, &m, &force, normalised)
        .ok_or_else(|| value("projected dynamics undefined: the state is not finite"))?;
    let out = PyDict::new(py);
    out.set_item("qdd", to_vector(py, &d.qdd))?;
    out.set_item("no_slip_force", d.no_slip_force)?;
    out.set_item("tread_force", d.tread_force)?;
    out.set_item("chassis_force", d.chassis_force)?;
    Ok(out)
}

/// A null-space basis S_β of the mode's constraints, (4, dof); `normalised=True` gives the
/// paper's printed columns (eq 9).
#[pyfunction]
#[pyo3(signature = (params, mode, normalised = false))]
fn null_space_basis<'py>(py: Python<'py>, params: &Bound<'py, PyParams>, mode: &str, normalised: bool) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let mode = parse_mode(mode)?;
    let s: SMatrix<f64, 4, 3> = constraints::basis_columns(&p(params), mode, normalised);
    let dof = mode.dof();
    let cols = numpy::ndarray::Array2::from_shape_fn((4, dof), |(i, j)| s[(i, j)]);
    Ok(numpy::IntoPyArray::into_pyarray(cols, py))
}

/// Residual of the no-slip constraint (eq 7) [m].
#[pyfunction]
fn no_slip_residual(params: &Bound<'_, PyParams>, q: &Bound<'_, PyAny>) -> PyResult<f64> {
    let q: Coords<f64> = vector(q, "q")?;
    Ok(constraints::no_slip_residual(&p(params), &q))
}

/// Velocity after an inelastic re-entry into `mode` (§III-G), (4,).
#[pyfunction]
fn impact<'py>(
    py: Python<'py>,
    params: &Bound<'py, PyParams>,
    mode: &str,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let mode = parse_mode(mode)?;
    let (q, qd): (Coords<f64>, Coords<f64>) = (vector(q, "q")?, vector(qd, "qd")?);
    let v = constraints::impact(&p(params), mode, &q, &qd).ok_or_else(|| value("impact undefined: the state is not finite"))?;
    Ok(to_vector(py, &v))
}

/// f(x), f_l(x) (eq 19) and Γ(x) in mode NS for the reduced state x = (φ, α, θ, φ̇, α̇, θ̇).
#[pyfunction]
#[pyo3(signature = (params, x, law = "coulomb", width = 0.01))]
fn reduced_dynamics<'py>(
    py: Python<'py>,
    params: &Bound<'py, PyParams>,
    x: &Bound<'py, PyAny>,
    law: &str,
    width: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let law = parse_law(law, width)?;
    let x: State<f64> = vector(x, "x")?;
    let r = sb_model::reduced_dynamics(&p(params), &x, law).ok_or_else(|| value("reduced dynamics undefined: the state is not finite"))?;
    let out = PyDict::new(py);
    out.set_item("f", to_vector(py, &r.f))?;
    out.set_item("f_l", to_vector(py, &r.f_l))?;
    out.set_item("gamma", to_matrix(py, &r.gamma))?;
    Ok(out)
}

/// (q, q̇) of a reduced state, w and ẇ from eq (7).
#[pyfunction]
fn full_state<'py>(
    py: Python<'py>,
    params: &Bound<'py, PyParams>,
    x: &Bound<'py, PyAny>,
) -> PyResult<VectorPair<'py>> {
    let x: State<f64> = vector(x, "x")?;
    let (q, qd) = sb_model::full_state(&p(params), &x);
    Ok((to_vector(py, &q), to_vector(py, &qd)))
}

/// w from the no-slip constraint (eq 7) [m].
#[pyfunction]
fn tread_position(params: &Bound<'_, PyParams>, phi: f64, alpha: f64) -> f64 {
    sb_model::reduced::tread_position(&p(params), phi, alpha)
}

/// Positions of the points of interest at q (Fig. 2) [m]: a dict of (2,) arrays.
#[pyfunction]
fn pose<'py>(py: Python<'py>, params: &Bound<'py, PyParams>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
    let q: Coords<f64> = vector(q, "q")?;
    let s = sb_model::pose(&p(params), &q);
    let out = PyDict::new(py);
    let items: [(&str, Vector2<f64>); 7] = [
        ("sprocket", s.sprocket),
        ("tread_com", s.tread_com),
        ("chassis_com", s.chassis_com),
        ("com", s.com),
        ("contact", s.contact),
        ("tread_start", s.tread_start),
        ("tread_end", s.tread_end),
    ];
    for (k, v) in items {
        out.set_item(k, to_vector(py, &v))?;
    }
    Ok(out)
}

/// A point of the equilibrium manifold (eqs 15–17): pose and feedforward commands.
#[pyclass(module = "switchblade", name = "Equilibrium", frozen)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PyEquilibrium {
    pub(crate) inner: Equilibrium<f64>,
}

#[pymethods]
impl PyEquilibrium {
    /// w* [m] (eq 7).
    #[getter]
    fn w(&self) -> f64 {
        self.inner.w
    }
    /// φ* [rad].
    #[getter]
    fn phi(&self) -> f64 {
        self.inner.phi
    }
    /// α* [rad].
    #[getter]
    fn alpha(&self) -> f64 {
        self.inner.alpha
    }
    /// θ* [rad] (eq 17).
    #[getter]
    fn theta(&self) -> f64 {
        self.inner.theta
    }
    /// u₁* (eq 15), unsaturated.
    #[getter]
    fn u1(&self) -> f64 {
        self.inner.u[0]
    }
    /// u₂* (eq 16), unsaturated.
    #[getter]
    fn u2(&self) -> f64 {
        self.inner.u[1]
    }
    /// u* = (u₁*, u₂*), (2,).
    #[getter]
    fn u<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_vector(py, &self.inner.u)
    }
    /// x* = (φ*, α*, θ*, 0, 0, 0), (6,).
    #[getter]
    fn x<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_vector(py, &self.inner.state())
    }
    /// q* = (w*, φ*, α*, θ*), (4,).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_vector(py, &self.inner.coords())
    }
    /// Whether |u₁*|, |u₂*| ≤ 1.
    #[getter]
    fn within_torque_limits(&self) -> bool {
        self.inner.within_torque_limits()
    }
    fn __repr__(&self) -> String {
        let e = &self.inner;
        format!(
            "Equilibrium(w={:?}, phi={:?}, alpha={:?}, theta={:?}, u1={:?}, u2={:?})",
            e.w, e.phi, e.alpha, e.theta, e.u[0], e.u[1]
        )
    }
}

/// The equilibrium at (φ*, α*) (eqs 15–17), w* from eq (7).
#[pyfunction]
fn equilibrium(params: &Bound<'_, PyParams>, phi: f64, alpha: f64) -> PyResult<PyEquilibrium> {
    sb_model::equilibrium(&p(params), phi, alpha).map(|inner| PyEquilibrium { inner }).map_err(errors::equilibrium)
}

/// The equilibrium at tread position w* and angle α*.
#[pyfunction]
fn equilibrium_at_w(params: &Bound<'_, PyParams>, w: f64, alpha: f64) -> PyResult<PyEquilibrium> {
    sb_model::equilibrium::equilibrium_at_w(&p(params), w, alpha)
        .map(|inner| PyEquilibrium { inner })
        .map_err(errors::equilibrium)
}

/// The horizontal equilibrium α* = θ* = π/2 (§III-D).
#[pyfunction]
fn horizontal_equilibrium(params: &Bound<'_, PyParams>) -> PyResult<PyEquilibrium> {
    sb_model::horizontal_equilibrium(&p(params)).map(|inner| PyEquilibrium { inner }).map_err(errors::equilibrium)
}

/// sin θ*, the arcsin argument of eq (17).
#[pyfunction]
fn sin_theta_star(params: &Bound<'_, PyParams>, w: f64, alpha: f64) -> f64 {
    sb_model::equilibrium::sin_theta_star(&p(params), w, alpha)
}

/// Horizontal offset of the centre of mass from the contact point [m]; 0 at equilibrium.
#[pyfunction]
fn com_offset(params: &Bound<'_, PyParams>, q: &Bound<'_, PyAny>) -> PyResult<f64> {
    let q: Coords<f64> = vector(q, "q")?;
    Ok(sb_model::equilibrium::com_offset(&p(params), &q))
}

/// The reachable interval (w_lo, w_hi) ⊂ [0, tread_length] at α*, or None.
#[pyfunction]
#[pyo3(signature = (params, alpha, samples = 1001))]
fn feasible_w_range(params: &Bound<'_, PyParams>, alpha: f64, samples: usize) -> Option<(f64, f64)> {
    sb_control::trajectory::feasible_w_range(&p(params), alpha, samples)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyEquilibrium>()?;
    m.add_function(wrap_pyfunction!(mass_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(bias_vector, m)?)?;
    m.add_function(wrap_pyfunction!(input_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(motor_torque, m)?)?;
    m.add_function(wrap_pyfunction!(friction_force, m)?)?;
    m.add_function(wrap_pyfunction!(applied_force, m)?)?;
    m.add_function(wrap_pyfunction!(kinetic_energy, m)?)?;
    m.add_function(wrap_pyfunction!(potential_energy, m)?)?;
    m.add_function(wrap_pyfunction!(projected_dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(null_space_basis, m)?)?;
    m.add_function(wrap_pyfunction!(no_slip_residual, m)?)?;
    m.add_function(wrap_pyfunction!(impact, m)?)?;
    m.add_function(wrap_pyfunction!(reduced_dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(full_state, m)?)?;
    m.add_function(wrap_pyfunction!(tread_position, m)?)?;
    m.add_function(wrap_pyfunction!(pose, m)?)?;
    m.add_function(wrap_pyfunction!(equilibrium, m)?)?;
    m.add_function(wrap_pyfunction!(equilibrium_at_w, m)?)?;
    m.add_function(wrap_pyfunction!(horizontal_equilibrium, m)?)?;
    m.add_function(wrap_pyfunction!(sin_theta_star, m)?)?;
    m.add_function(wrap_pyfunction!(com_offset, m)?)?;
    m.add_function(wrap_pyfunction!(feasible_w_range, m)?)?;
    Ok(())
}
