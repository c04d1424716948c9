//! Global accuracy of the Dormand–Prince integrator on problems with known solutions, the
//! convergence order, the dense output between steps, and energy drift.
//!
//! The bound used throughout: ‖y − y_exact‖∞ ≤ C·(rtol·‖y_exact‖∞ + atol) with C = `C_GLOBAL`.
//! The measured ratios (printed with `--nocapture`) are well below it.

use std::f64::consts::PI;

use nalgebra::{SVector, Vector1, Vector2};
use proptest::prelude::*;
use sb_sim::integrator::{Dopri5, Integrator, Stats, Tolerances};

/// Constant of the global-error bound ‖e‖∞ ≤ C·(rtol·‖y‖∞ + atol).
const C_GLOBAL: f64 = 50.0;

fn tol(rtol: f64, atol: f64) -> Tolerances {
    Tolerances::new(rtol, atol).unwrap()
}

fn inf_norm<const N: usize>(v: &SVector<f64, N>) -> f64 {
    v.amax()
}

/// The error of y against the exact value, in units of the tolerance (≤ C_GLOBAL passes).
fn tol_ratio<const N: usize>(y: &SVector<f64, N>, exact: &SVector<f64, N>, t: &Tolerances) -> f64 {
    inf_norm(&(y - exact)) / (t.rtol * inf_norm(exact) + t.atol)
}

/// A problem with its exact solution.
struct Problem<const N: usize> {
    name: &'static str,
    f: fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
    exact: fn(f64) -> SVector<f64, N>,
    t0: f64,
    t_end: f64,
}

impl<const N: usize> Problem<N> {
    /// Integrates with `tol` and returns (absolute error, error / tolerance, stats).
    fn solve(&self, tol: &Tolerances) -> (f64, f64, Stats) {
        let mut integrator = Integrator::new(*tol).unwrap();
        let mut f = self.f;
        let y0 = (self.exact)(self.t0);
        let y = integrator
            .integrate(&mut f, self.t0, &y0, self.t_end)
            .unwrap();
        let exact = (self.exact)(self.t_end);
        (
            inf_norm(&(y - exact)),
            tol_ratio(&y, &exact, tol),
            integrator.stats(),
        )
    }

    /// Asserts the bound at three tolerances and the tolerance proportionality.
    fn check(&self) {
        let mut errors = Vec::new();
        for rtol in [1e-6, 1e-9, 1e-12] {
            let t = tol(rtol, rtol * 1e-3);
            let (err, ratio, stats) = self.solve(&t);
            println!(
                "{:<12} rtol {rtol:.0e}: |err| = {err:.3e}, err/tol = {ratio:.3}, steps {}, rejected {}, f evals {}",
                self.name, stats.steps, stats.rejected, stats.rhs_evals
            );
            assert!(
                ratio <= C_GLOBAL,
                "{}: error {err:e} is {ratio} tolerances at rtol {rtol:e}",
                self.name
            );
            errors.push(err);
        }
        for pair in errors.windows(2) {
            let gain = pair[0] / pair[1];
            println!("{:<12} error gain per 1000x rtol: {gain:.0}", self.name);
            assert!(
                gain > 100.0,
                "{}: tightening rtol 1000x only gained {gain}",
                self.name
            );
        }
    }
}

fn decay() -> Problem<1> {
    Problem {
        name: "decay",
        f: |_, y| -y,
        exact: |t| Vector1::new((-t).exp()),
        t0: 0.0,
        t_end: 5.0,
    }
}

/// y' = λy with λ = a + ib as a real 2-vector: y' = [[a, −b], [b, a]] y.
fn complex_lambda() -> Problem<2> {
    const A: f64 = -0.3;
    const B: f64 = 2.0;
    Problem {
        name: "complex λ",
        f: |_, y| Vector2::new(A * y[0] - B * y[1], B * y[0] + A * y[1]),
        exact: |t| Vector2::new((A * t).exp() * (B * t).cos(), (A * t).exp() * (B * t).sin()),
        t0: 0.0,
        t_end: 10.0,
    }
}

const OMEGA: f64 = 2.0 * PI;

/// x'' = −ω²x, y = (x, ẋ), 10 periods.
fn oscillator() -> Problem<2> {
    Problem {
        name: "oscillator",
        f: |_, y| Vector2::new(y[1], -OMEGA * OMEGA * y[0]),
        exact: |t| Vector2::new((OMEGA * t).cos(), -OMEGA * (OMEGA * t).sin()),
        t0: 0.0,
        t_end: 10.0,
    }
}

/// y' = y², y(0) = 1: y = 1/(1 − t), to 0.9 (y = 10).
fn riccati() -> Problem<1> {
    Problem {
        name: "y' = y²",
        f: |_, y| y.component_mul(y),
        exact: |t| Vector1::new(1.0 / (1.0 - t)),
        t0: 0.0,
        t_end: 0.9,
    }
}

/// Logistic y' = r y (1 − y), r = 2, y(0) = 0.1.
fn logistic() -> Problem<1> {
    Problem {
        name: "logistic",
        f: |_, y| Vector1::new(2.0 * y[0] * (1.0 - y[0])),
        exact: |t| Vector1::new(1.0 / (1.0 + 9.0 * (-2.0 * t).exp())),
        t0: 0.0,
        t_end: 6.0,
    }
}

#[test]
fn decay_meets_tolerance() {
    decay().check();
}

#[test]
fn complex_lambda_meets_tolerance() {
    complex_lambda().check();
}

#[test]
fn oscillator_meets_tolerance() {
    oscillator().check();
}

#[test]
fn riccati_meets_tolerance() {
    riccati().check();
}

#[test]
fn logistic_meets_tolerance() {
    logistic().check();
}

/// Global error at `t_end` with the controller out of the way (h_init = h_max = h, loose
/// tolerances): a fixed-step RK.
fn fixed_step_error<const N: usize>(problem: &Problem<N>, h: f64) -> f64 {
    let t = Tolerances {
        rtol: 1.0,
        atol: 1.0,
        h_init: Some(h),
        h_max: h,
        ..Tolerances::default()
    };
    let mut integrator = Integrator::new(t).unwrap();
    let mut f = problem.f;
    let y = integrator
        .integrate(
            &mut f,
            problem.t0,
            &(problem.exact)(problem.t0),
            problem.t_end,
        )
        .unwrap();
    let stats = integrator.stats();
    assert_eq!(
        stats.steps as f64,
        ((problem.t_end - problem.t0) / h).round(),
        "steps at h = {h}"
    );
    assert_eq!(stats.rejected, 0);
    inf_norm(&(y - (problem.exact)(problem.t_end)))
}

/// Halving a fixed step divides the global error by ≈ 2⁵ = 32 (order 5). On problems whose error
/// is in its asymptotic regime at these steps: y' = y² changes the sign of its error near
/// h = 1/40 and the oscillator over whole periods shows order 6, so neither is used here.
fn assert_order_five(name: &str, errors: [f64; 3]) {
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        println!(
            "{name}: fixed-step observed order {order:.3} (errors {:.3e} -> {:.3e})",
            pair[0], pair[1]
        );
        assert!(
            (4.7..5.5).contains(&order),
            "{name}: observed order {order}"
        );
    }
}

#[test]
fn fixed_step_convergence_order_is_five() {
    let decay = Problem {
        t_end: 2.0,
        ..decay()
    };
    assert_order_five(
        "decay",
        [16.0, 32.0, 64.0].map(|n| fixed_step_error(&decay, 2.0 / n)),
    );
    let logistic = Problem {
        t_end: 3.0,
        ..logistic()
    };
    assert_order_five(
        "logistic",
        [32.0, 64.0, 128.0].map(|n| fixed_step_error(&logistic, 3.0 / n)),
    );
}

/// Runs a stepper over the problem and returns the worst dense-output error, in tolerances, at
/// `per_step` interior points of every step, plus the number of steps.
fn dense_worst<const N: usize>(
    problem: &Problem<N>,
    t: &Tolerances,
    per_step: usize,
) -> (f64, f64, usize) {
    let mut f = problem.f;
    let mut stepper = Dopri5::new(
        &mut f,
        problem.t0,
        &(problem.exact)(problem.t0),
        problem.t_end,
        t,
        None,
    )
    .unwrap();
    let (mut worst_ratio, mut worst_abs) = (0.0f64, 0.0f64);
    while !stepper.is_finished() {
        let dense = *stepper.step(&mut f).unwrap();
        // The interpolant passes through both ends of its step.
        let gap = inf_norm(&(dense.eval(dense.t_end()) - stepper.y()));
        assert!(
            gap <= 1e-14 * inf_norm(stepper.y()).max(1.0),
            "end gap {gap:e} at {}",
            dense.t_end()
        );
        for j in 1..per_step {
            let s =
                dense.t_start() + (dense.t_end() - dense.t_start()) * j as f64 / per_step as f64;
            let exact = (problem.exact)(s);
            let y = dense.eval(s);
            worst_ratio = worst_ratio.max(tol_ratio(&y, &exact, t));
            worst_abs = worst_abs.max(inf_norm(&(y - exact)));
        }
    }
    (worst_ratio, worst_abs, stepper.stats().steps)
}

#[test]
fn dense_output_matches_exact_solution_between_steps() {
    for rtol in [1e-6, 1e-9] {
        let t = tol(rtol, rtol * 1e-3);
        let (r1, a1, n1) = dense_worst(&oscillator(), &t, 20);
        let (r2, a2, n2) = dense_worst(&riccati(), &t, 20);
        let (r3, a3, n3) = dense_worst(&complex_lambda(), &t, 20);
        println!(
            "dense rtol {rtol:.0e}: oscillator {a1:.2e} ({r1:.2} tol, {n1} steps), y' = y² {a2:.2e} ({r2:.2} tol, {n2} steps), complex λ {a3:.2e} ({r3:.2} tol, {n3} steps)"
        );
        for (name, r) in [("oscillator", r1), ("riccati", r2), ("complex", r3)] {
            assert!(
                r <= C_GLOBAL,
                "{name}: dense output off by {r} tolerances at rtol {rtol:e}"
            );
        }
    }
}

/// The interpolant is 4th order: with fixed steps its worst interior error (local part
/// O(h⁵) on top of the O(h⁵) global error of the nodes) falls by ≥ 2⁴ per halving.
#[test]
fn dense_output_converges_with_fixed_steps() {
    let mut worst = Vec::new();
    for h in [1.0 / 16.0, 1.0 / 32.0, 1.0 / 64.0] {
        let t = Tolerances {
            rtol: 1.0,
            atol: 1.0,
            h_init: Some(h),
            h_max: h,
            ..Tolerances::default()
        };
        let (_, abs, steps) = dense_worst(
            &Problem {
                t_end: 1.0,
                ..oscillator()
            },
            &t,
            16,
        );
        assert_eq!(steps as f64, 1.0 / h);
        worst.push(abs);
    }
    for pair in worst.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        println!(
            "dense fixed-step observed order: {order:.3} ({:.3e} -> {:.3e})",
            pair[0], pair[1]
        );
        assert!(order > 4.0, "dense output order {order}");
    }
}

#[test]
fn oscillator_energy_drift_after_100_periods() {
    let t = tol(1e-10, 1e-12);
    let energy = |y: &Vector2<f64>| 0.5 * (y[1] * y[1] + OMEGA * OMEGA * y[0] * y[0]);
    let mut f = oscillator().f;
    let y0 = Vector2::new(1.0, 0.0);
    let e0 = energy(&y0);
    let mut stepper = Dopri5::new(&mut f, 0.0, &y0, 100.0, &t, None).unwrap();
    let mut worst = 0.0f64;
    while !stepper.is_finished() {
        stepper.step(&mut f).unwrap();
        worst = worst.max((energy(stepper.y()) - e0).abs() / e0);
    }
    let end = (energy(stepper.y()) - e0).abs() / e0;
    println!(
        "energy drift after 100 periods at rtol 1e-10: end {end:.3e}, worst {worst:.3e}, {} steps",
        stepper.stats().steps
    );
    assert_eq!(stepper.t(), 100.0);
    assert!(worst < 1e-6, "relative energy drift {worst:e}");
}

#[test]
fn stats_count_six_evaluations_per_attempt() {
    let problem = riccati();
    for h_init in [None, Some(1e-3)] {
        let t = Tolerances {
            h_init,
            ..Tolerances::default()
        };
        let (_, _, s) = problem.solve(&t);
        let extra = if h_init.is_none() { 2 } else { 1 };
        assert_eq!(s.rhs_evals, 6 * (s.steps + s.rejected) + extra, "{s:?}");
        assert!(s.steps > 0);
    }
}

/// A second call continues with the step the first proposed: no heuristic evaluation, and the
/// cumulative counters add up.
#[test]
fn integrator_carries_the_step_across_calls() {
    let mut integrator = Integrator::new(Tolerances::default()).unwrap();
    let mut f = oscillator().f;
    let y1 = integrator
        .integrate(&mut f, 0.0, &Vector2::new(1.0, 0.0), 0.5)
        .unwrap();
    let first = integrator.stats();
    let hint = integrator.step_hint().unwrap();
    assert!(hint > 0.0 && hint.is_finite());
    let y2 = integrator.integrate(&mut f, 0.5, &y1, 1.0).unwrap();
    let second = integrator.stats();
    assert_eq!(
        second.rhs_evals - first.rhs_evals,
        6 * (second.steps + second.rejected - first.steps - first.rejected) + 1
    );
    let exact = oscillator().exact;
    assert!(tol_ratio(&y2, &exact(1.0), &Tolerances::default()) < C_GLOBAL);
}

#[test]
fn zero_length_interval_returns_the_initial_state() {
    let mut integrator = Integrator::new(Tolerances::default()).unwrap();
    let mut f = decay().f;
    let y = integrator
        .integrate(&mut f, 2.0, &Vector1::new(3.0), 2.0)
        .unwrap();
    assert_eq!(y, Vector1::new(3.0));
    assert_eq!(integrator.stats().steps, 0);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: None, ..ProptestConfig::default() })]

    /// y' = −λy from random data meets the bound at random tolerances.
    #[test]
    fn random_decay_meets_tolerance(lambda in 0.1f64..5.0, y0 in -10.0f64..10.0, log_rtol in -11.0f64..-5.0) {
        let rtol = 10f64.powf(log_rtol);
        let t = tol(rtol, rtol * 1e-3);
        let mut integrator = Integrator::new(t).unwrap();
        let mut f = |_t: f64, y: &Vector1<f64>| y * -lambda;
        let y = integrator.integrate(&mut f, 0.0, &Vector1::new(y0), 2.0).unwrap();
        let exact = Vector1::new(y0 * (-2.0 * lambda).exp());
        prop_assert!(tol_ratio(&y, &exact, &t) <= C_GLOBAL);
    }

    /// The dense output of an oscillator of random frequency agrees with the exact solution at
    /// random points of every step.
    #[test]
    fn random_oscillator_dense_output(omega in 0.5f64..20.0, phase in 0.0f64..6.3, theta in 0.0f64..1.0) {
        let t = tol(1e-8, 1e-11);
        let mut f = |_t: f64, y: &Vector2<f64>| Vector2::new(y[1], -omega * omega * y[0]);
        let exact = |s: f64| Vector2::new((omega * s + phase).cos(), -omega * (omega * s + phase).sin());
        let mut stepper = Dopri5::new(&mut f, 0.0, &exact(0.0), 3.0, &t, None).unwrap();
        while !stepper.is_finished() {
            let dense = *stepper.step(&mut f).unwrap();
            let s = dense.t_start() + theta * (dense.t_end() - dense.t_start());
            prop_assert!(tol_ratio(&dense.eval(s), &exact(s), &t) <= C_GLOBAL);
        }
    }
}
