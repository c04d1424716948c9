//! The design path of sb-control (§III-C to §III-F): linearize, augment, c2d with discretized
//! weights, dlqr, Bryson weights, the whole design at one equilibrium, and the gain schedule.
//!
//! Sign conventions: [`dlqr`] returns python-control's triple (K, S, E) for u = −K x; a
//! [`PyDesign`]'s `K` is the paper's gain for ũ = K x̄ (the negative), `K_lqr` python-control's.

use crate::arrays::{MatrixPair, array, expect_shape, matrix, matrix_from, to_matrix, vector};
use crate::errors::{self, type_error, value};
use crate::model::PyEquilibrium;
use crate::params::PyParams;
use nalgebra::{Const, DimMin, Matrix2, SMatrix};
use numpy::ndarray::{Array1, Array3};
use numpy::{Complex64, IntoPyArray, PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;
use sb_control::augment::{AugA, AugB};
use sb_control::linearize::Linearization;
use sb_control::{Bryson, Climb, Design, DesignSettings, GainSchedule, Jacobian, NormRule, RiccatiMethod, RiccatiSettings};
use sb_model::{Equilibrium, Params};

// The signatures below spell the paper's defaults as literals so that Python shows them
// (`inspect.signature`); these keep them equal to sb-control's constants.
const _: () = assert!(sb_control::design::SAMPLE_TIME == 0.01);
const _: () = assert!(sb_control::schedule::PAPER_POINTS == 5);

/// Parses the Jacobian variant: "consistent" (default) or "paper" (§III-C).
fn parse_variant(variant: &str) -> PyResult<Jacobian> {
    match variant {
        "consistent" => Ok(Jacobian::Consistent),
        "paper" => Ok(Jacobian::Paper),
        other => Err(value(format!("variant must be \"consistent\" or \"paper\", got {other:?}"))),
    }
}

/// Parses the Riccati solver: "doubling" (default) or "recursion".
fn parse_method(method: &str) -> PyResult<RiccatiMethod> {
    match method {
        "doubling" => Ok(RiccatiMethod::Doubling),
        "recursion" => Ok(RiccatiMethod::Recursion),
        other => Err(value(format!("method must be \"doubling\" or \"recursion\", got {other:?}"))),
    }
}

pub(crate) fn riccati_settings(method: &str, tol: f64, max_iterations: usize) -> PyResult<RiccatiSettings> {
    Ok(RiccatiSettings { method: parse_method(method)?, tol, max_iterations })
}

/// The equilibrium named either by (φ*, α*) or by an `Equilibrium`; exactly one of the two.
fn resolve_equilibrium(
    params: &Params<f64>,
    phi: Option<f64>,
    alpha: Option<f64>,
    equilibrium: Option<&Bound<'_, PyEquilibrium>>,
) -> PyResult<Equilibrium<f64>> {
    match (phi, alpha, equilibrium) {
        (Some(phi), Some(alpha), None) => sb_model::equilibrium(params, phi, alpha).map_err(errors::equilibrium),
        (None, None, Some(e)) => Ok(e.get().inner),
        _ => Err(type_error("give either phi and alpha, or equilibrium=, not both")),
    }
}

/// Design settings from the keyword arguments shared by `design` and `schedule`.
#[allow(clippy::too_many_arguments)]
fn design_settings(
    h: f64,
    variant: &str,
    state_excursions: Option<&Bound<'_, PyAny>>,
    input_excursions: Option<&Bound<'_, PyAny>>,
    r_scale: f64,
    method: &str,
    tol: f64,
    max_iterations: usize,
) -> PyResult<DesignSettings<f64>> {
    let mut weights = Bryson::<f64>::default();
    if let Some(s) = state_excursions {
        weights.state = vector::<8>(s, "state_excursions")?;
    }
    if let Some(u) = input_excursions {
        weights.input = vector::<2>(u, "input_excursions")?;
    }
    Ok(DesignSettings {
        h,
        weights,
        r_scale,
        jacobian: parse_variant(variant)?,
        riccati: riccati_settings(method, tol, max_iterations)?,
    })
}

/// Linearization (A (6, 6), B (6, 2)) of the reduced NS dynamics at an equilibrium (§III-C).
#[pyfunction]
#[pyo3(signature = (params, phi = None, alpha = None, variant = "consistent", *, equilibrium = None))]
fn linearize<'py>(
    py: Python<'py>,
    params: &Bound<'py, PyParams>,
    phi: Option<f64>,
    alpha: Option<f64>,
    variant: &str,
    equilibrium: Option<&Bound<'py, PyEquilibrium>>,
) -> PyResult<MatrixPair<'py>> {
    let params = params.get().inner;
    let jacobian = parse_variant(variant)?;
    let eq = resolve_equilibrium(&params, phi, alpha, equilibrium)?;
    let lin = sb_control::linearize::linearize(&params, &eq, jacobian)
        .ok_or_else(|| errors::design(sb_control::DesignError::Singular))?;
    Ok((to_matrix(py, &lin.a), to_matrix(py, &lin.b)))
}

/// The integral augmentation of eq (21): (𝒜 (8, 8), ℬ (8, 2)) from (A (6, 6), B (6, 2)).
#[pyfunction]
#[pyo3(name = "augment", signature = (A, B))]
#[allow(non_snake_case)]
fn augment_py<'py>(
    py: Python<'py>,
    A: &Bound<'py, PyAny>,
    B: &Bound<'py, PyAny>,
) -> PyResult<MatrixPair<'py>> {
    let lin = Linearization { a: matrix::<6, 6>(A, "A")?, b: matrix::<6, 2>(B, "B")? };
    let (aa, bb) = sb_control::augment::augment(&lin);
    Ok((to_matrix(py, &aa), to_matrix(py, &bb)))
}

type Five<'py> = (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
);

/// Zero-order-hold discretization with discretized weights (§III-E), Van Loan's method:
/// (F, G, Q_D, R_D, N_D) of the 8-state, 2-input augmented system over step h [s].
#[pyfunction]
#[pyo3(signature = (A, B, Qc, Rc, h))]
#[allow(non_snake_case)]
fn c2d<'py>(
    py: Python<'py>,
    A: &Bound<'py, PyAny>,
    B: &Bound<'py, PyAny>,
    Qc: &Bound<'py, PyAny>,
    Rc: &Bound<'py, PyAny>,
    h: f64,
) -> PyResult<Five<'py>> {
    let a: AugA<f64> = matrix(A, "A")?;
    let b: AugB<f64> = matrix(B, "B")?;
    let qc: AugA<f64> = matrix(Qc, "Qc")?;
    let rc: Matrix2<f64> = matrix(Rc, "Rc")?;
    let d = sb_control::c2d::c2d(&a, &b, &qc, &rc, h)
        .ok_or_else(|| value("c2d needs a positive, finite h and finite matrices"))?;
    Ok((to_matrix(py, &d.f), to_matrix(py, &d.g), to_matrix(py, &d.q), to_matrix(py, &d.r), to_matrix(py, &d.n)))
}

/// Eigenvalues of a fixed-size square matrix (real Schur form), complex.
fn eigenvalues<const N: usize>(m: &SMatrix<f64, N, N>) -> PyResult<Vec<Complex64>> {
    if !m.iter().all(|v| v.is_finite()) {
        return Err(errors::design(sb_control::DesignError::Singular));
    }
    // Dynamic size: nalgebra's Schur for a const-generic N needs typenum bounds.
    eigenvalues_dyn(nalgebra::DMatrix::from_fn(N, N, |i, j| m[(i, j)]))
}

/// Eigenvalues of a square dynamic matrix (real Schur form), complex.
pub(crate) fn eigenvalues_dyn(m: nalgebra::DMatrix<f64>) -> PyResult<Vec<Complex64>> {
    let schur = nalgebra::linalg::Schur::try_new(m, f64::EPSILON, 10_000)
        .ok_or_else(|| value("eigenvalue (Schur) iteration did not converge"))?;
    Ok(schur.complex_eigenvalues().iter().map(|z| Complex64::new(z.re, z.im)).collect())
}

/// (gain, Riccati solution, closed-loop eigenvalues): what dlqr and dlqe return.
pub(crate) type Triple<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<Complex64>>);

fn dlqr_n<'py, const N: usize>(
    py: Python<'py>,
    args: [&crate::arrays::ArrayArg<'py>; 4],
    n: Option<&crate::arrays::ArrayArg<'py>>,
    settings: &RiccatiSettings,
) -> PyResult<Triple<'py>>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let [f, g, q, r] = args;
    expect_shape(g, "B", &[N, 2])?;
    expect_shape(q, "Q", &[N, N])?;
    expect_shape(r, "R", &[2, 2])?;
    let f: SMatrix<f64, N, N> = matrix_from(f);
    let g: SMatrix<f64, N, 2> = matrix_from(g);
    let q: SMatrix<f64, N, N> = matrix_from(q);
    let r: Matrix2<f64> = matrix_from(r);
    let n: SMatrix<f64, N, 2> = match n {
        Some(n) => {
            expect_shape(n, "N", &[N, 2])?;
            matrix_from(n)
        }
        None => SMatrix::zeros(),
    };
    let settings = *settings;
    let lqr = py
        .detach(move || sb_control::dlqr(&f, &g, &q, &r, &n, &settings))
        .map_err(errors::design)?;
    let e = eigenvalues(&(f - g * lqr.k))?;
    Ok((to_matrix(py, &lqr.k), to_matrix(py, &lqr.p), Array1::from_vec(e).into_pyarray(py)))
}

/// Discrete LQR with cross term by Riccati iteration, python-control's convention:
/// returns (K, S, E) with u = −K x, S the stabilizing DARE solution, E the eigenvalues of
/// A − B K. Any number of states and inputs (6 or 8 states with 2 inputs on the design path's
/// fixed-size solver, where `method="recursion"` is also available). TypeError for a wrong
/// shape; DesignError naming the cause: a non-finite entry, R not positive definite, Q − N R⁻¹ Nᵀ
/// not positive semidefinite, (A, B) not stabilizable, (Q, A) not detectable, no convergence.
#[pyfunction]
#[pyo3(signature = (A, B, Q, R, N = None, *, method = "doubling", tol = 1e-12, max_iterations = 200_000))]
#[allow(non_snake_case, clippy::too_many_arguments)]
fn dlqr<'py>(
    py: Python<'py>,
    A: &Bound<'py, PyAny>,
    B: &Bound<'py, PyAny>,
    Q: &Bound<'py, PyAny>,
    R: &Bound<'py, PyAny>,
    N: Option<&Bound<'py, PyAny>>,
    method: &str,
    tol: f64,
    max_iterations: usize,
) -> PyResult<Triple<'py>> {
    let settings = riccati_settings(method, tol, max_iterations)?;
    // Any size: every check of sb-control's dense design first, so the error names the cause.
    let (a, b, q_d, r_d) = (
        crate::riccati::dmatrix(A, "A")?,
        crate::riccati::dmatrix(B, "B")?,
        crate::riccati::dmatrix(Q, "Q")?,
        crate::riccati::dmatrix(R, "R")?,
    );
    let n_d = N.map(|n| crate::riccati::dmatrix(n, "N")).transpose()?;
    // 6 or 8 states with 2 inputs: the fixed-size solver of the design path (doubling or
    // recursion, bit for bit what `design` uses), after the dense module's checks; any other
    // size: the dense doubling, which checks the same.
    if matches!(a.shape(), (8, 8) | (6, 6)) && b.ncols() == 2 {
        sb_control::dense::check_dlqr(&a, &b, &q_d, &r_d, n_d.as_ref()).map_err(crate::riccati::error)?;
        let (f, g, q, r) = (array(A, "A")?, array(B, "B")?, array(Q, "Q")?, array(R, "R")?);
        let n = N.map(|n| array(n, "N")).transpose()?;
        return if a.nrows() == 8 {
            dlqr_n::<8>(py, [&f, &g, &q, &r], n.as_ref(), &settings)
        } else {
            dlqr_n::<6>(py, [&f, &g, &q, &r], n.as_ref(), &settings)
        };
    }
    if method != "doubling" {
        sb_control::dense::check_dlqr(&a, &b, &q_d, &r_d, n_d.as_ref()).map_err(crate::riccati::error)?;
        return Err(errors::DesignError::new_err(format!(
            "method '{method}' is available for 6 or 8 states with 2 inputs; at {} states and {} inputs dlqr uses doubling",
            a.nrows(),
            b.ncols()
        )));
    }
    let (k, x, e) = py
        .detach(move || sb_control::dense::dlqr(&a, &b, &q_d, &r_d, n_d.as_ref()))
        .map_err(crate::riccati::error)?;
    Ok((crate::riccati::to_py(py, &k), crate::riccati::to_py(py, &x), crate::riccati::to_py_complex(py, &e)))
}

/// Bryson's rule (§III-D): (Q_C (8, 8), R_C (2, 2)) from the largest acceptable excursions
/// (default: the paper's).
#[pyfunction]
#[pyo3(signature = (state_excursions = None, input_excursions = None))]
fn bryson_weights<'py>(
    py: Python<'py>,
    state_excursions: Option<&Bound<'py, PyAny>>,
    input_excursions: Option<&Bound<'py, PyAny>>,
) -> PyResult<MatrixPair<'py>> {
    let mut w = Bryson::<f64>::default();
    if let Some(s) = state_excursions {
        w.state = vector::<8>(s, "state_excursions")?;
    }
    if let Some(u) = input_excursions {
        w.input = vector::<2>(u, "input_excursions")?;
    }
    if !w.is_valid() {
        return Err(errors::design(sb_control::DesignError::InvalidSetting {
            what: "Bryson excursions must be positive and finite",
        }));
    }
    Ok((to_matrix(py, &w.q()), to_matrix(py, &w.r())))
}

/// A design at one equilibrium and everything that produced it.
#[pyclass(module = "switchblade", name = "Design", frozen)]
#[derive(Clone, Copy, Debug)]
pub struct PyDesign {
    inner: Design<f64>,
    h: f64,
}

#[pymethods]
#[allow(non_snake_case)]
impl PyDesign {
    /// The paper's gain K (2, 8) for ũ = K x̄, x̄ = (φ, α, θ, φ̇, α̇, θ̇, ξ₁, ξ₂) − reference.
    #[getter]
    fn K<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_matrix(py, &self.inner.k_paper())
    }
    /// python-control's gain (2, 8) for u = −K x: the negative of `K`.
    #[getter]
    fn K_lqr<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_matrix(py, &self.inner.lqr.k)
    }
    /// The equilibrium designed at.
    #[getter]
    fn equilibrium(&self) -> PyEquilibrium {
        PyEquilibrium { inner: self.inner.equilibrium }
    }
    /// A (6, 6) of §III-C.
    #[getter]
    fn A<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_matrix(py, &self.inner.linear.a)
    }
    /// B (6, 2) of §III-C.
    #[getter]
    fn B<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_matrix(py, &self.inner.linear.b)
    }
    /// 𝒜 (8, 8) of eq (21).
    #[getter]
    fn A_aug<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_matrix(py, &self.inner.a_aug)
    }
    /// ℬ (8, 2) of eq (21).
    #[getter]
    fn B_aug<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_matrix(py, &self.inner.b_aug)
    }
    /// Q_C (8, 8) used.
    #[getter]
    fn Qc<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_matrix(py, &self.inner.qc)
    }
    /// R_C (2, 2) used (after r_scale).
    #[getter]
    fn Rc<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_matrix(py, &self.inner.rc)
    }
    /// F (8, 8).
    #[getter]
    fn F<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_matrix(py, &self.inner.discrete.f)
    }
    /// G (8, 2).
    #[getter]
    fn G<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_matrix(py, &self.inner.discrete.g)
    }
    /// Q_D (8, 8).
    #[getter]
    fn Qd<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_matrix(py, &self.inner.discrete.q)
    }
    /// R_D (2, 2).
    #[getter]
    fn Rd<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_matrix(py, &self.inner.discrete.r)
    }
    /// N_D (8, 2).
    #[getter]
    fn Nd<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_matrix(py, &self.inner.discrete.n)
    }
    /// The DARE solution P (8, 8).
    #[getter]
    fn P<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_matrix(py, &self.inner.lqr.p)
    }
    /// Sample time h [s].
    #[getter]
    fn h(&self) -> f64 {
        self.h
    }
    /// Riccati iterations run.
    #[getter]
    fn iterations(&self) -> usize {
        self.inner.lqr.iterations
    }
    /// Spectral radius of F − G K_lqr (< 1).
    #[getter]
    fn spectral_radius(&self) -> f64 {
        self.inner.spectral_radius
    }
    /// Relative DARE residual of P.
    #[getter]
    fn dare_residual(&self) -> f64 {
        self.inner.dare_residual
    }
    /// Closed-loop eigenvalues of F − G K_lqr, complex (8,).
    #[getter]
    fn closed_loop_eigenvalues<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
        let d = &self.inner.discrete;
        let e = eigenvalues(&(d.f - d.g * self.inner.lqr.k))?;
        Ok(Array1::from_vec(e).into_pyarray(py))
    }
    fn __repr__(&self) -> String {
        let e = &self.inner.equilibrium;
        format!(
            "Design(phi={:?}, alpha={:?}, theta={:?}, h={:?}, spectral_radius={:?})",
            e.phi, e.alpha, e.theta, self.h, self.inner.spectral_radius
        )
    }
}

/// The whole design path at one equilibrium (linearize, augment, c2d, dlqr).
#[pyfunction]
#[pyo3(signature = (
    params, phi = None, alpha = None, *, equilibrium = None, h = 0.01,
    variant = "consistent", state_excursions = None, input_excursions = None, r_scale = 1.0,
    method = "doubling", tol = 1e-12, max_iterations = 200_000
))]
#[allow(clippy::too_many_arguments)]
fn design(
    py: Python<'_>,
    params: &Bound<'_, PyParams>,
    phi: Option<f64>,
    alpha: Option<f64>,
    equilibrium: Option<&Bound<'_, PyEquilibrium>>,
    h: f64,
    variant: &str,
    state_excursions: Option<&Bound<'_, PyAny>>,
    input_excursions: Option<&Bound<'_, PyAny>>,
    r_scale: f64,
    method: &str,
    tol: f64,
    max_iterations: usize,
) -> PyResult<PyDesign> {
    let params = params.get().inner;
    let settings = design_settings(h, variant, state_excursions, input_excursions, r_scale, method, tol, max_iterations)?;
    let eq = resolve_equilibrium(&params, phi, alpha, equilibrium)?;
    let inner = py.detach(move || sb_control::design(&params, &eq, &settings)).map_err(errors::design)?;
    Ok(PyDesign { inner, h })
}

/// Runs `$body` with `$n` bound to a const generic in 2..=12.
macro_rules! with_points {
    ($points:expr, $n:ident => $body:expr) => {
        match $points {
            2 => { const $n: usize = 2; $body }
            3 => { const $n: usize = 3; $body }
            4 => { const $n: usize = 4; $body }
            5 => { const $n: usize = 5; $body }
            6 => { const $n: usize = 6; $body }
            7 => { const $n: usize = 7; $body }
            8 => { const $n: usize = 8; $body }
            9 => { const $n: usize = 9; $body }
            10 => { const $n: usize = 10; $body }
            11 => { const $n: usize = 11; $body }
            12 => { const $n: usize = 12; $body }
            other => Err(value(format!("a schedule has 2 to 12 points, got {other}"))),
        }
    };
}

/// A gain schedule (§III-F): gains at evenly spaced φ* along a climb, interpolated by φ*.
#[pyclass(module = "switchblade", name = "GainSchedule", frozen)]
#[derive(Clone, Debug)]
pub struct PyGainSchedule {
    phi: Vec<f64>,
    k: Vec<SMatrix<f64, 2, 8>>,
    designs: Vec<PyDesign>,
    alpha: f64,
    w_range: (f64, f64),
}

#[pymethods]
#[allow(non_snake_case)]
impl PyGainSchedule {
    /// Scheduled φ* [rad], ascending, (n,).
    #[getter]
    fn phi<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        Array1::from_vec(self.phi.clone()).into_pyarray(py)
    }
    /// The paper-convention gains (n, 2, 8), in the order of `phi`.
    #[getter]
    fn K<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        Array3::from_shape_fn((self.k.len(), 2, 8), |(i, r, c)| self.k[i][(r, c)]).into_pyarray(py)
    }
    /// The designs in path order (from w_start to w_end).
    #[getter]
    fn designs(&self) -> Vec<PyDesign> {
        self.designs.clone()
    }
    /// α* of the climb [rad].
    #[getter]
    fn alpha(&self) -> f64 {
        self.alpha
    }
    /// (w_start, w_end) of the climb [m].
    #[getter]
    fn w_range(&self) -> (f64, f64) {
        self.w_range
    }
    /// K (2, 8) at reference φ*: linear interpolation, held beyond the ends.
    fn gain_at<'py>(&self, py: Python<'py>, phi: f64) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let k = with_points!(self.phi.len(), N => {
            let table = GainSchedule::<f64, N> {
                phi: core::array::from_fn(|i| self.phi[i]),
                k: core::array::from_fn(|i| self.k[i]),
            };
            Ok(table.gain_at(phi))
        })?;
        Ok(to_matrix(py, &k))
    }
    fn __len__(&self) -> usize {
        self.phi.len()
    }
    fn __repr__(&self) -> String {
        format!("GainSchedule(points={}, alpha={:?}, w_range={:?})", self.phi.len(), self.alpha, self.w_range)
    }
}

/// Designs the gain schedule of §III-F for the climb at α* from w_start to w_end (default the
/// tread length), at `points` evenly spaced φ*. `norm="none"` (the default, as in the scenarios
/// and the CLI) keeps the weights; `norm="constant"` (the paper's §III-F rule) scales R_C per
/// point to keep ‖K‖_F at `target` (default: the middle point's). See sb-control `schedule` for
/// why the default is not the paper's.
#[pyfunction]
#[pyo3(signature = (
    params, alpha, *, w_start = 0.0, w_end = None, points = 5,
    norm = "none", target = None, checks = 101, h = 0.01,
    variant = "consistent", state_excursions = None, input_excursions = None, r_scale = 1.0,
    method = "doubling", tol = 1e-12, max_iterations = 200_000
))]
#[allow(clippy::too_many_arguments)]
fn schedule(
    py: Python<'_>,
    params: &Bound<'_, PyParams>,
    alpha: f64,
    w_start: f64,
    w_end: Option<f64>,
    points: usize,
    norm: &str,
    target: Option<f64>,
    checks: usize,
    h: f64,
    variant: &str,
    state_excursions: Option<&Bound<'_, PyAny>>,
    input_excursions: Option<&Bound<'_, PyAny>>,
    r_scale: f64,
    method: &str,
    tol: f64,
    max_iterations: usize,
) -> PyResult<PyGainSchedule> {
    let params = params.get().inner;
    let settings = design_settings(h, variant, state_excursions, input_excursions, r_scale, method, tol, max_iterations)?;
    let rule = match (norm, target) {
        ("constant", target) => NormRule::ConstantFrobenius { target },
        ("none", None) => NormRule::None,
        ("none", Some(_)) => return Err(type_error("target is only used with norm=\"constant\"")),
        (other, _) => return Err(value(format!("norm must be \"constant\" or \"none\", got {other:?}"))),
    };
    let w_end = w_end.unwrap_or(params.tread_length());
    let climb = Climb::between(&params, alpha, w_start, w_end, checks).map_err(errors::infeasible)?;
    let (phi, k, designs) = with_points!(points, N => {
        py.detach(move || sb_control::schedule::<f64, N>(&params, &climb, &settings, rule))
            .map(|(table, designs)| (table.phi.to_vec(), table.k.to_vec(), designs.to_vec()))
            .map_err(errors::design)
    })?;
    let designs = designs.into_iter().map(|inner| PyDesign { inner, h }).collect();
    Ok(PyGainSchedule { phi, k, designs, alpha, w_range: (w_start, w_end) })
}

/// A constant integral-output matrix C of eq (21), (2, 6) (handy for simulations in Python).
#[pyfunction]
fn integral_output(py: Python<'_>) -> Bound<'_, PyArray2<f64>> {
    to_matrix(py, &sb_control::augment::integral_output::<f64>())
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyDesign>()?;
    m.add_class::<PyGainSchedule>()?;
    m.add_function(wrap_pyfunction!(linearize, m)?)?;
    m.add_function(wrap_pyfunction!(augment_py, m)?)?;
    m.add_function(wrap_pyfunction!(c2d, m)?)?;
    m.add_function(wrap_pyfunction!(dlqr, m)?)?;
    m.add_function(wrap_pyfunction!(bryson_weights, m)?)?;
    m.add_function(wrap_pyfunction!(design, m)?)?;
    m.add_function(wrap_pyfunction!(schedule, m)?)?;
    m.add_function(wrap_pyfunction!(integral_output, m)?)?;
    Ok(())
}
