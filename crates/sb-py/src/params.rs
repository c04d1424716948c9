//! `Params`: Table I of the paper, overridable by keyword, validated by sb-model.

use crate::errors::{self, type_error, value};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use sb_model::{NormalForce, Params, ParamsBuilder};

/// The normal-force model's Python spelling.
fn normal_force_name(n: NormalForce) -> &'static str {
    match n {
        NormalForce::Paper => "paper",
        NormalForce::Static => "static",
    }
}

pub(crate) fn parse_normal_force(s: &str) -> PyResult<NormalForce> {
    match s {
        "paper" => Ok(NormalForce::Paper),
        "static" => Ok(NormalForce::Static),
        other => Err(value(format!("normal_force must be \"paper\" or \"static\", got {other:?}"))),
    }
}

/// Applies keyword overrides to a builder: names as in `ParamsBuilder::NAMES`, values numbers.
fn apply(builder: &mut ParamsBuilder, overrides: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
    let Some(overrides) = overrides else { return Ok(()) };
    for (key, val) in overrides.iter() {
        let name: String = key.extract().map_err(|_| type_error("parameter names must be strings"))?;
        if name == "normal_force" {
            let s: String = val.extract().map_err(|_| type_error("normal_force must be a string"))?;
            builder.normal_force = parse_normal_force(&s)?;
            continue;
        }
        if val.is_instance_of::<pyo3::types::PyBool>() || val.is_instance_of::<pyo3::types::PyString>() {
            let ty = val.get_type().name()?.to_string();
            return Err(type_error(format!("parameter {name} must be a real number, got {ty}")));
        }
        let x: f64 = val.extract().map_err(|_| {
            let ty = val.get_type().name().map(|n| n.to_string()).unwrap_or_default();
            type_error(format!("parameter {name} must be a real number, got {ty}"))
        })?;
        builder.set(&name, x).map_err(|e| errors::param(e, &name))?;
    }
    Ok(())
}

/// The robot's physical parameters (Table I), gravity and tread length, validated.
#[pyclass(module = "switchblade", name = "Params", frozen, eq)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PyParams {
    pub(crate) inner: Params<f64>,
}

impl PyParams {
    fn get(&self, name: &str) -> f64 {
        // Every getter name is in ParamsBuilder::NAMES (checked when the module loads).
        self.inner.to_builder().get(name).unwrap_or(f64::NAN)
    }

    fn overrides_dict<'py>(&self, py: Python<'py>, only_changed: bool) -> PyResult<Bound<'py, PyDict>> {
        let b = self.inner.to_builder();
        let defaults = ParamsBuilder::default();
        let d = PyDict::new(py);
        for &name in ParamsBuilder::NAMES {
            let v = b.get(name).unwrap_or(f64::NAN);
            if !only_changed || defaults.get(name).map(f64::to_bits) != Some(v.to_bits()) {
                d.set_item(name, v)?;
            }
        }
        if !only_changed || b.normal_force != defaults.normal_force {
            d.set_item("normal_force", normal_force_name(b.normal_force))?;
        }
        Ok(d)
    }
}

/// Declares the getters, one per parameter name, and the rest of the methods in the same
/// `#[pymethods]` block (pyo3 allows one block per class without `multiple-pymethods`).
macro_rules! params_methods {
    (getters: [$($(#[doc = $doc:literal])* $name:ident),* $(,)?]; $($methods:tt)*) => {
        /// The getter names, checked against `ParamsBuilder::NAMES` at import.
        pub(crate) const GETTERS: &[&str] = &[$(stringify!($name)),*];

        #[pymethods]
        impl PyParams {
            $(
                $(#[doc = $doc])*
                #[getter($name)]
                #[allow(non_snake_case)]
                fn $name(&self) -> f64 {
                    self.get(stringify!($name))
                }
            )*
            $($methods)*
        }
    };
}

params_methods! {
    getters: [
        /// Chassis mass [kg] (Table I: 3.662).
        m_C,
        /// Mass of the combined tread assemblies [kg] (Table I: 1.828).
        m_T,
        /// Mass of the combined tread sprockets [kg] (Table I: 0.090).
        m_S,
        /// Chassis centre of mass to its pivot [m] (Table I: 0.122).
        L_C,
        /// Tread-assembly centre of mass to the pivot [m] (Table I: 0.126).
        L_T,
        /// Sprocket radius [m] (Table I: 0.066).
        r,
        /// Radius of the step edge [m] (Table I: 0.011; 0 is a sharp edge).
        rho,
        /// Kinetic friction coefficient, treads on tread assemblies (Table I: 0.216).
        mu_k,
        /// Static counterpart of mu_k, the tread stiction bound (not in the paper; mu_k).
        mu_s,
        /// Coulomb friction torque, chassis on tread assemblies [N·m] (Table I: 2.261).
        c_T,
        /// Static counterpart of c_T, the chassis stiction bound [N·m] (not in the paper; c_T).
        c_s,
        /// Stall torque of the sprocket motors [N·m] (Table I: 4.127).
        sigma_S,
        /// Back-EMF damping of the sprocket motors [N·m·s] (Table I: 0.187).
        zeta_S,
        /// Stall torque of the tread-assembly motors [N·m] (Table I: 31.595).
        sigma_T,
        /// Back-EMF damping of the tread-assembly motors [N·m·s] (Table I: 13.478).
        zeta_T,
        /// Effective inertia of the sprocket motor coils [kg·m²] (Table I: 0.002).
        J_SM,
        /// Effective inertia of the tread-assembly motor coils [kg·m²] (Table I: 0.645).
        J_TM,
        /// Chassis inertia [kg·m²] (Table I: 0.065).
        J_C,
        /// Tread-assembly inertia [kg·m²] (Table I: 0.022).
        J_T,
        /// Sprocket inertia [kg·m²] (Table I: 0.001).
        J_S,
        /// Gravitational acceleration [m/s²] (9.81).
        g,
        /// Tread run a contact point can traverse from the sprocket end [m] (2 L_T = 0.252).
        tread_length,
    ];

    /// `Params(**overrides)`: Table I with the given values replaced, validated.
    #[new]
    #[pyo3(signature = (**overrides))]
    fn new(overrides: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut b = ParamsBuilder::default();
        apply(&mut b, overrides)?;
        let inner = b.build::<f64>().map_err(|e| errors::param(e, ""))?;
        Ok(Self { inner })
    }

    /// Parameters from a file (the TOML subset that `switchblade ident` writes; missing keys keep
    /// Table I), validated.
    #[staticmethod]
    fn from_file(path: std::path::PathBuf) -> PyResult<Self> {
        let b = sb_sim::params_file::read(&path, ParamsBuilder::default()).map_err(errors::value)?;
        let inner = b.build::<f64>().map_err(|e| errors::param(e, ""))?;
        Ok(Self { inner })
    }

    /// Writes these parameters as a file that `from_file` and the CLI's `--params` read.
    #[pyo3(signature = (path, header = ""))]
    fn to_file(&self, path: std::path::PathBuf, header: &str) -> PyResult<()> {
        let text = sb_sim::params_file::format(&self.inner.to_builder(), header);
        std::fs::write(&path, text).map_err(|e| errors::value(format!("cannot write {}: {e}", path.display())))
    }

    /// The scalar parameter names, in the paper's spelling.
    #[staticmethod]
    fn names() -> Vec<&'static str> {
        ParamsBuilder::NAMES.to_vec()
    }

    /// A copy with some values replaced (validated again).
    #[pyo3(signature = (**overrides))]
    fn replace(&self, overrides: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut b = self.inner.to_builder();
        apply(&mut b, overrides)?;
        let inner = b.build::<f64>().map_err(|e| errors::param(e, ""))?;
        Ok(Self { inner })
    }

    /// Every value by name, plus `normal_force`.
    #[allow(clippy::wrong_self_convention)]
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.overrides_dict(py, false)
    }

    /// Normal-force model of the tread friction (eq 2): "paper" (m g / sin α) or "static".
    #[getter]
    fn normal_force(&self) -> &'static str {
        normal_force_name(self.inner.normal_force())
    }

    /// Total mass m = m_S + m_T + m_C [kg].
    #[getter]
    fn m(&self) -> f64 {
        self.inner.m()
    }

    /// r + ρ [m].
    #[getter]
    fn r_rho(&self) -> f64 {
        self.inner.r_rho()
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let d = self.overrides_dict(py, true)?;
        let mut parts = Vec::new();
        for (k, v) in d.iter() {
            parts.push(format!("{}={}", k.str()?, v.repr()?));
        }
        Ok(format!("Params({})", parts.join(", ")))
    }

    /// Pickle support: rebuilt from its keyword arguments.
    fn __getnewargs_ex__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyTuple>, Bound<'py, PyDict>)> {
        Ok((PyTuple::empty(py), self.overrides_dict(py, false)?))
    }
}

/// Checks that the getters cover `ParamsBuilder::NAMES` exactly, in order.
pub(crate) fn check_names() -> PyResult<()> {
    if GETTERS == ParamsBuilder::NAMES {
        Ok(())
    } else {
        Err(pyo3::exceptions::PyRuntimeError::new_err(format!(
            "switchblade bindings out of date: Params getters {GETTERS:?} != sb-model names {:?}",
            ParamsBuilder::NAMES
        )))
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    check_names()?;
    m.add_class::<PyParams>()
}
