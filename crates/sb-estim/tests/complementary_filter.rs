//! The complementary filter and gyro low-pass of §IV-C-1, by simulation:
//! unit DC gain from the accelerometer path, gyro-bias behaviour, the crossover at ω_c
//! (frequency response of each path), complementarity (the two paths sum to one), and the
//! 60 rad/s gyro low-pass against its discrete transfer function.
//!
//! Tolerances: f64 as stated per test; f32 the same or 1e-3 where 10⁵ steps of rounding add up.

use sb_estim::{ComplementaryFilter, LowPass, Real};

const H: f64 = 0.01;
const WC: f64 = 0.5;

/// Amplitude of the steady-state response of `step` (input sin(ωt) → output) at ω [rad/s],
/// by projection on sin/cos over whole periods after the transient.
fn gain(omega: f64, mut step: impl FnMut(f64) -> f64) -> f64 {
    let period_steps = (core::f64::consts::TAU / omega / H).round() as usize;
    let periods = 5;
    let settle = (40.0 / H) as usize + 2 * period_steps; // ≥ 20 time constants of 1/ω_c
    let (mut s, mut c) = (0.0, 0.0);
    let n = periods * period_steps;
    for k in 0..settle + n {
        let t = k as f64 * H;
        let y = step(t);
        if k >= settle {
            s += y * (omega * t).sin();
            c += y * (omega * t).cos();
        }
    }
    2.0 * (s * s + c * c).sqrt() / n as f64
}

/// |μ_ALP / (1 − μ_GHP e^{−jωh})|, the accelerometer path's discrete transfer function.
fn accel_path_exact(omega: f64) -> f64 {
    let mu_alp = H / (1.0 / WC + H);
    let mu_ghp = 1.0 - mu_alp;
    let (re, im) = (1.0 - mu_ghp * (omega * H).cos(), mu_ghp * (omega * H).sin());
    mu_alp / (re * re + im * im).sqrt()
}

macro_rules! complementary_tests {
    ($mod:ident, $t:ty, $tol:expr) => {
        mod $mod {
            use super::*;

            fn filter() -> ComplementaryFilter<$t> {
                ComplementaryFilter::new(<$t>::lit(WC), <$t>::lit(H)).unwrap()
            }

            #[test]
            fn accelerometer_path_has_unit_dc_gain() {
                let mut f = filter();
                f.update(0.0, 0.0);
                let mut theta = 0.0;
                for _ in 0..(60.0 / H) as usize {
                    theta = f.update(0.0, 0.3);
                }
                assert!((f64::from(theta) - 0.3).abs() < $tol, "{theta}");
            }

            #[test]
            fn gyro_bias_is_bounded_at_b_over_wc_with_the_paper_filter() {
                // A pure integrator would drift b·t = 6 rad in 600 s; the high-pass stops it at the
                // steady state b/ω_c of θ = μ_GHP(θ + h b) + μ_ALP·0.
                let b = 0.01;
                let mut f = filter();
                f.update(0.0, 0.0);
                let mut at_300 = 0.0;
                let mut theta = 0.0;
                for k in 1..=(600.0 / H) as usize {
                    theta = f64::from(f.update(<$t>::lit(b), 0.0));
                    if k == (300.0 / H) as usize {
                        at_300 = theta;
                    }
                }
                assert!((theta - b / WC).abs() < $tol, "{theta} vs {}", b / WC);
                assert!((theta - at_300).abs() < $tol, "drift {}", theta - at_300);
            }

            #[test]
            fn gyro_bias_is_rejected_with_bias_estimation() {
                let b = 0.01;
                let kb = WC * WC / 4.0;
                let mut f = ComplementaryFilter::<$t>::with_bias_gain(
                    <$t>::lit(WC),
                    <$t>::lit(H),
                    <$t>::lit(kb),
                )
                .unwrap();
                f.update(0.0, 0.2);
                let mut theta = 0.0;
                for _ in 0..(200.0 / H) as usize {
                    theta = f64::from(f.update(<$t>::lit(b), 0.2));
                }
                assert!((theta - 0.2).abs() < $tol, "{theta}");
                assert!(
                    (f64::from(f.bias()) - b).abs() < 10.0 * $tol,
                    "bias {}",
                    f.bias()
                );
            }

            #[test]
            fn crossover_is_at_omega_c() {
                // Accelerometer path: θ_a = sin ωt, no gyro. Gyro path: g = ω cos ωt, θ_a = 0.
                let accel = |omega: f64| {
                    let mut f = filter();
                    gain(omega, |t| {
                        f64::from(f.update(0.0, <$t>::lit((omega * t).sin())))
                    })
                };
                let gyro = |omega: f64| {
                    let mut f = filter();
                    gain(omega, |t| {
                        f64::from(f.update(<$t>::lit(omega * (omega * t).cos()), 0.0))
                    })
                };
                let half_power = core::f64::consts::FRAC_1_SQRT_2;
                let (a, g) = (accel(WC), gyro(WC));
                assert!(
                    (a - half_power).abs() < 0.005,
                    "accel path |H| at ω_c = {a}"
                );
                assert!((g - half_power).abs() < 0.005, "gyro path |H| at ω_c = {g}");
                assert!(
                    (a - accel_path_exact(WC)).abs() < 1e-3,
                    "{a} vs {}",
                    accel_path_exact(WC)
                );
                // A decade either side: the accelerometer path passes below, the gyro path above.
                assert!(accel(WC / 10.0) > 0.99 && accel(WC * 10.0) < 0.11);
                assert!(gyro(WC / 10.0) < 0.11 && gyro(WC * 10.0) > 0.99);
            }

            #[test]
            fn paths_are_complementary() {
                // Consistent inputs (θ_a = sin ωt, g = θ̇) reproduce θ at every frequency, up to the
                // rectangle-rule integration error ~ωh/2.
                for omega in [0.05, 0.5, 2.0] {
                    let mut f = filter();
                    let mut worst: f64 = 0.0;
                    for k in 0..(60.0 / H) as usize {
                        let t = k as f64 * H;
                        let theta = f64::from(f.update(
                            <$t>::lit(omega * (omega * t).cos()),
                            <$t>::lit((omega * t).sin()),
                        ));
                        worst = worst.max((theta - (omega * t).sin()).abs());
                    }
                    assert!(worst < omega * H + 1e-3, "ω = {omega}: max error {worst}");
                }
            }

            #[test]
            fn gyro_lowpass_matches_its_discrete_transfer_function() {
                // Backward Euler at ωh = 0.6 is warped: |H(60 rad/s)| = 0.626, not 1/√2.
                let wc = 60.0;
                let mu = H / (1.0 / wc + H);
                // Frequencies with a whole number of steps per period (the projection is exact then).
                let tau = core::f64::consts::TAU;
                for omega in [tau / (100.0 * H), 60.0, tau / (10.0 * H), tau / (4.0 * H)] {
                    let mut f = LowPass::<$t>::new(<$t>::lit(wc), <$t>::lit(H)).unwrap();
                    let measured =
                        gain(omega, |t| f64::from(f.update(<$t>::lit((omega * t).sin()))));
                    let (re, im) = (
                        1.0 - (1.0 - mu) * (omega * H).cos(),
                        (1.0 - mu) * (omega * H).sin(),
                    );
                    let exact = mu / (re * re + im * im).sqrt();
                    assert!(
                        (measured - exact).abs() < 2e-3,
                        "ω = {omega}: {measured} vs {exact}"
                    );
                }
            }
        }
    };
}

complementary_tests!(f64_tests, f64, 1e-6);
complementary_tests!(f32_tests, f32, 1e-3);
