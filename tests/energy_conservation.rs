//! Energy: with friction, back-EMF damping and inputs off, mode NS conserves T + V.
//!
//! A fine fixed-step RK4 (test-only) integrates eq (12) for 5 s from a state off the equilibrium
//! manifold, so the robot tips and swings through a wide range of poses. The constraint force of
//! the no-slip constraint does no work, so T + V must stay constant to the integrator's error.

use nalgebra::{SVector, Vector3, Vector4};
use switchblade::model::constraints::basis_columns;
use switchblade::model::friction::FrictionLaw;
use switchblade::model::{Mode, Params, horizontal_equilibrium, kinetic_energy, potential_energy, projected_dynamics};

type Y = SVector<f64, 8>;

fn split(y: &Y) -> (Vector4<f64>, Vector4<f64>) {
    (y.fixed_rows::<4>(0).into_owned(), y.fixed_rows::<4>(4).into_owned())
}

fn rhs(p: &Params<f64>, y: &Y) -> Y {
    let (q, qd) = split(y);
    let d = projected_dynamics(p, Mode::NoSlip, &q, &qd, &nalgebra::Vector2::zeros(), FrictionLaw::Off).unwrap();
    let mut out = Y::zeros();
    out.fixed_rows_mut::<4>(0).copy_from(&qd);
    out.fixed_rows_mut::<4>(4).copy_from(&d.qdd);
    out
}

fn energy(p: &Params<f64>, y: &Y) -> f64 {
    let (q, qd) = split(y);
    kinetic_energy(p, &q, &qd) + potential_energy(p, &q)
}

#[test]
fn ns_mode_conserves_energy_without_friction_damping_or_input() {
    let mut b = Params::<f64>::builder();
    b.zeta_s = 0.0;
    b.zeta_t = 0.0;
    let p: Params<f64> = b.build().unwrap();
    let e = horizontal_equilibrium(&p).unwrap();
    let mut q = e.coords();
    q[3] += 0.3; // chassis pitched 0.3 rad
    let qd = basis_columns(&p, Mode::NoSlip, false) * Vector3::new(2.0, -0.4, 0.7);
    let mut y = Y::zeros();
    y.fixed_rows_mut::<4>(0).copy_from(&q);
    y.fixed_rows_mut::<4>(4).copy_from(&qd);

    let e0 = energy(&p, &y);
    let h = 2.5e-4;
    let steps = (5.0 / h) as usize;
    let mut worst = 0.0f64;
    let mut swing = 0.0f64;
    let alpha0 = y[2];
    for _ in 0..steps {
        let k1 = rhs(&p, &y);
        let k2 = rhs(&p, &(y + k1 * (h / 2.0)));
        let k3 = rhs(&p, &(y + k2 * (h / 2.0)));
        let k4 = rhs(&p, &(y + k3 * h));
        y += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        worst = worst.max((energy(&p, &y) - e0).abs());
        swing = swing.max((y[2] - alpha0).abs());
    }
    let rel = worst / e0.abs();
    println!("E0 = {e0} J, max |ΔE| = {worst:e} J, relative {rel:e}, max |Δα| = {swing} rad");
    assert!(swing > 0.5, "the run should move far from the start (|Δα| = {swing})");
    assert!(rel < 1e-8, "relative energy drift {rel:e}");
    // The no-slip constraint still holds on the positions (it is holonomic).
    let res = switchblade::model::constraints::no_slip_residual(&p, &split(&y).0);
    assert!(res.abs() < 1e-9, "eq 7 residual {res}");
}
