//! Properties of the model over random states: M symmetric positive definite, T = ½ q̇ᵀ M q̇,
//! projected accelerations satisfy their constraints and do not depend on the basis, the
//! constraint forces close eq (8), and the inelastic impact keeps momentum and loses energy.

use nalgebra::{Matrix3, Matrix4, SMatrix, Vector4};
use proptest::prelude::*;
use sb_model::constraints::{
    basis_columns, chassis_row, impact, no_slip_row, project_with_basis, projected_dynamics_from, tread_row,
};
use sb_model::friction::FrictionLaw;
use sb_model::{Mode, Params, applied_force, kinetic_energy, mass_matrix};

fn state() -> impl Strategy<Value = (Vector4<f64>, Vector4<f64>, [f64; 2])> {
    (
        (-0.1..0.35f64, -10.0..10.0f64, 0.1..3.0f64, -3.0..3.0f64),
        (-2.0..2.0f64, -20.0..20.0f64, -5.0..5.0f64, -5.0..5.0f64),
        (-1.0..1.0f64, -1.0..1.0f64),
    )
        .prop_map(|(q, qd, u)| {
            (Vector4::new(q.0, q.1, q.2, q.3), Vector4::new(qd.0, qd.1, qd.2, qd.3), [u.0, u.1])
        })
}

/// The active constraint rows of a mode, as a 3×4 matrix with unused rows zero.
fn active_rows(p: &Params<f64>, mode: Mode) -> SMatrix<f64, 3, 4> {
    let mut a = SMatrix::<f64, 3, 4>::zeros();
    a.set_row(0, &no_slip_row(p));
    if mode.tread_stiction() {
        a.set_row(1, &tread_row());
    }
    if mode.chassis_stiction() {
        a.set_row(2, &chassis_row());
    }
    a
}

macro_rules! mass_matrix_spd {
    ($name:ident, $t:ty, $tol:expr) => {
        proptest! {
            #[test]
            fn $name((q, qd, _u) in state()) {
                let p = Params::<$t>::switchblade();
                let q = q.cast::<$t>();
                let qd = qd.cast::<$t>();
                let m = mass_matrix(&p, &q);
                prop_assert!((m - m.transpose()).amax() == 0.0);
                let eig = m.symmetric_eigenvalues();
                prop_assert!(eig.min() > 0.0, "eigenvalues {eig}");
                prop_assert!(m.cholesky().is_some());
                let t = kinetic_energy(&p, &q, &qd);
                let quad = (qd.transpose() * m * qd)[0] * 0.5;
                prop_assert!((t - quad).abs() <= $tol * (1.0 + t.abs()), "T = {t}, qᵀMq/2 = {quad}");
            }
        }
    };
}
mass_matrix_spd!(mass_matrix_spd_and_gives_kinetic_energy_f64, f64, 1e-12);
mass_matrix_spd!(mass_matrix_spd_and_gives_kinetic_energy_f32, f32, 1e-4);

proptest! {
    #[test]
    fn projected_accelerations_satisfy_constraints_and_are_basis_invariant(
        (q, qd, u) in state(),
        mix in prop::array::uniform9(-1.0..1.0f64),
        rho in 0.0..0.05f64,
    ) {
        let mut b = Params::<f64>::builder();
        b.rho = rho;
        let p: Params<f64> = b.build().unwrap();
        let u = nalgebra::Vector2::new(u[0], u[1]);
        let m = mass_matrix(&p, &q);
        let force = applied_force(&p, &q, &qd, &u, FrictionLaw::Coulomb);
        // A well-conditioned random change of basis T = I + 0.3 X.
        let t = Matrix3::identity() + Matrix3::from_row_slice(&mix) * 0.3;
        prop_assume!(t.determinant().abs() > 0.2);
        for mode in Mode::ALL {
            let dyn_default = projected_dynamics_from(&p, mode, &m, &force, false).unwrap();
            let dyn_paper = projected_dynamics_from(&p, mode, &m, &force, true).unwrap();
            let scale = 1.0 + dyn_default.qdd.amax();
            // A q̈ = 0 for every active row.
            let residual = active_rows(&p, mode) * dyn_default.qdd;
            prop_assert!(residual.amax() < 1e-12 * scale, "{} A q̈ = {residual}", mode.name());
            // The paper's normalised (non-orthogonal) basis gives the same q̈.
            prop_assert!((dyn_default.qdd - dyn_paper.qdd).amax() < 1e-11 * scale);
            // So does any other basis S T.
            let k = mode.dof();
            let s = basis_columns(&p, mode, false);
            let other = match k {
                3 => project_with_basis(&m, &force, &(s * t)).unwrap(),
                2 => {
                    let s2 = s.fixed_columns::<2>(0) * t.fixed_view::<2, 2>(0, 0);
                    prop_assume!(t.fixed_view::<2, 2>(0, 0).determinant().abs() > 0.2);
                    project_with_basis(&m, &force, &s2).unwrap()
                }
                _ => project_with_basis(&m, &force, &(s.fixed_columns::<1>(0) * 2.5)).unwrap(),
            };
            prop_assert!((other - dyn_default.qdd).amax() < 1e-11 * scale, "{}", mode.name());
            // Eq (8): M q̈ = Q + Aᵀ λ with the reported multipliers (inactive ones zero).
            let lambda = nalgebra::Vector3::new(dyn_default.no_slip_force, dyn_default.tread_force, dyn_default.chassis_force);
            let closure = m * dyn_default.qdd - force - active_rows(&p, mode).transpose() * lambda;
            prop_assert!(closure.amax() < 1e-10 * (1.0 + force.amax()), "{} eq 8 residual {closure}", mode.name());
        }
    }

    #[test]
    fn impact_removes_constrained_velocity_keeps_momentum_and_loses_energy((q, qd, _u) in state()) {
        let p = Params::<f64>::switchblade();
        // Start from a velocity that satisfies no-slip (mode NS), as in the simulator.
        let s_ns = basis_columns(&p, Mode::NoSlip, false);
        let qd = s_ns * nalgebra::Vector3::new(qd[1], qd[2], qd[3]);
        let m: Matrix4<f64> = mass_matrix(&p, &q);
        let t_before = kinetic_energy(&p, &q, &qd);
        for mode in [Mode::Tread, Mode::Chassis, Mode::TreadChassis] {
            let after = impact(&p, mode, &q, &qd).unwrap();
            let rates = active_rows(&p, mode) * after;
            prop_assert!(rates.amax() < 1e-12 * (1.0 + qd.amax()));
            let s = basis_columns(&p, mode, false);
            let momentum_gap = s.transpose() * m * (after - qd);
            prop_assert!(momentum_gap.amax() < 1e-10 * (1.0 + (m * qd).amax()));
            prop_assert!(kinetic_energy(&p, &q, &after) <= t_before * (1.0 + 1e-12) + 1e-15);
        }
    }
}

proptest! {
    #[test]
    fn chassis_acceleration_is_the_derivative_of_its_velocity((q, qd, _u) in state(), qdd in prop::array::uniform4(-5.0..5.0f64)) {
        let p = Params::<f64>::switchblade();
        let qdd = Vector4::from(qdd);
        let a = sb_model::kinematics::chassis_acceleration(&p, &q, &qd, &qdd);
        let dt = 1e-6;
        let v = |s: f64| sb_model::kinematics::body_velocities(&p, &(q + qd * s + qdd * (0.5 * s * s)), &(qd + qdd * s)).2;
        let numeric = (v(dt) - v(-dt)) / (2.0 * dt);
        prop_assert!((numeric - a).amax() < 1e-6 * (1.0 + a.amax()), "{numeric} vs {a}");
    }
}
