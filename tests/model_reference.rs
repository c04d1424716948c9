//! M(q), F(q, q̇), T and V against the independent sympy derivation of `tools/derive_model.py`
//! (30-digit arithmetic; fixture `tests/fixtures/model_reference.rs`), to 1e-12.

#[allow(dead_code)]
mod fixture {
    include!("fixtures/model_reference.rs");
}

use nalgebra::{Matrix4, Vector4};
use switchblade::model::{Params, bias_vector, kinetic_energy, mass_matrix, potential_energy};

#[test]
fn mass_matrix_bias_and_energies_match_the_symbolic_derivation() {
    assert!(fixture::MODEL_CASES.len() >= 8);
    assert!(fixture::MODEL_CASES.iter().any(|c| c.rho == 0.0), "a sharp-edge case is included");
    for (i, case) in fixture::MODEL_CASES.iter().enumerate() {
        let mut b = Params::<f64>::builder();
        b.rho = case.rho;
        let p: Params<f64> = b.build().unwrap();
        let q = Vector4::from(case.q);
        let qd = Vector4::from(case.qd);
        let m_ref = Matrix4::from_fn(|r, c| case.m[r][c]);
        let m = mass_matrix(&p, &q);
        let dm = (m - m_ref).amax();
        assert!(dm <= 1e-12 * m_ref.amax(), "case {i}: |M - M_ref| = {dm:e}");
        let f_ref = Vector4::from(case.f);
        let df = (bias_vector(&p, &q, &qd) - f_ref).amax();
        assert!(df <= 1e-12 * f_ref.amax().max(1.0), "case {i}: |F - F_ref| = {df:e}");
        let dt = (kinetic_energy(&p, &q, &qd) - case.kinetic).abs();
        assert!(dt <= 1e-12 * case.kinetic.abs().max(1.0), "case {i}: |T - T_ref| = {dt:e}");
        let dv = (potential_energy(&p, &q) - case.potential).abs();
        assert!(dv <= 1e-12 * case.potential.abs().max(1.0), "case {i}: |V - V_ref| = {dv:e}");
    }
}
