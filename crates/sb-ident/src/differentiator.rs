//! Velocities from measured positions by a Savitzky–Golay filter (an option for the small
//! velocity terms of the regressor; the accelerations never need it, see below).
//!
//! At each sample k the positions q_{k−m} … q_{k+m} (uniform step h) are fitted in least squares
//! by a quadratic in time, and the fit's slope at t_k is the velocity:
//!
//! v_k = Σ_{j=−m}^{m} j q_{k+j} / (h Σ j²),  Σ_{j=−m}^{m} j² = m (m + 1)(2m + 1)/3.
//!
//! (For a quadratic, and for the first derivative at the centre, the quadratic and linear fits
//! give the same weights.) It is exact for polynomials up to degree 2; the gain falls off above
//! ≈ 1/(2 m h) Hz, which is what smooths quantization steps. m = 1 is the central difference.
//! Near the ends of a record the window is cut to the samples available (m shrinks; the first
//! and last samples get one-sided differences).
//!
//! The accelerations are not formed from these velocities: the regressor's windows weight the
//! equation with a triangular kernel, which turns J q̈ into the second difference of positions
//! (q_a − 2 q_b + q_c)/T² — the acceleration smoothed by that kernel ([`crate::regressor`]). At
//! 100 Hz this filter's slope lags the 16 ms sprocket loop too much to be the default; the
//! estimators' logged rates are.

/// Velocities of `x` (uniform step `h` \[s\]) by the Savitzky–Golay slope with half-width `m`.
///
/// # Panics
/// If `h` is not positive.
#[must_use]
pub fn savitzky_golay_slope(x: &[f64], h: f64, m: usize) -> Vec<f64> {
    assert!(h > 0.0, "step must be positive");
    let n = x.len();
    let mut v = vec![0.0; n];
    if n < 2 {
        return v;
    }
    for (k, vk) in v.iter_mut().enumerate() {
        let half = m.min(k).min(n - 1 - k);
        *vk = if half == 0 {
            // One-sided difference at an end.
            if k == 0 {
                (x[1] - x[0]) / h
            } else {
                (x[n - 1] - x[n - 2]) / h
            }
        } else {
            let mut num = 0.0;
            for j in 1..=half {
                num += j as f64 * (x[k + j] - x[k - j]);
            }
            let hf = half as f64;
            let den = hf * (hf + 1.0) * (2.0 * hf + 1.0) / 3.0;
            num / (h * den)
        };
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_for_quadratics() {
        let h = 0.01;
        let x: Vec<f64> = (0..50)
            .map(|k| {
                let t = k as f64 * h;
                1.0 - 2.0 * t + 3.0 * t * t
            })
            .collect();
        let v = savitzky_golay_slope(&x, h, 3);
        for k in 3..47 {
            let t = k as f64 * h;
            assert!((v[k] - (-2.0 + 6.0 * t)).abs() < 1e-9, "{k}: {}", v[k]);
        }
    }
}
