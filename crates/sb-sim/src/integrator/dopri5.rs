//! One adaptive Dormand–Prince 5(4) step, the step-size controller and the dense output.
//!
//! # Method
//! Seven stages per step, FSAL (the 7th stage, f(tₙ₊₁, yₙ₊₁), is the 1st of the next step, so a
//! step costs 6 right-hand-side evaluations), 5th-order solution propagated, 4th-order embedded
//! solution for the error estimate (Dormand & Prince 1980; coefficients in `tableau.rs`).
//!
//! # Error norm
//! With eᵢ = h·Σⱼ Eⱼ kⱼ,ᵢ the estimated local error and sᵢ = atol + rtol·max(|yᵢ|, |yᵢ,new|),
//! `err = sqrt((1/N) Σᵢ (eᵢ/sᵢ)²)`; a step is accepted when `err ≤ 1` (Hairer–Nørsett–Wanner I,
//! eq. (II.4.11)). A step whose stages or result contain NaN or ±∞ is rejected and retried with
//! 0.2·h.
//!
//! # Controller
//! PI control with Lund stabilisation, as in Hairer's `DOPRI5` (HNW I, §II.4, and the code's
//! `BETA = 0.04`):
//!
//! `h_new = h · clamp(0.9 · err_n^(−α) · err_{n−1}^β, 0.2, 5)`, α = 1/5 − 0.75·β = 0.17, β = 0.04,
//!
//! where err_{n−1} is the error of the previous *accepted* step (floored at 1e-4). The small
//! integral term β damps the step-size oscillation that a pure `err^(−1/5)` (I) controller shows
//! when stability rather than accuracy limits the step. After a rejection the step is shrunk by
//! the I rule `h · max(0.2, 0.9·err^(−1/5))` and the next accepted step may not grow. The safety
//! factor 0.9 and the bounds [0.2, 5] are the brief's (Hairer uses [0.2, 10]).
//!
//! # Starting step
//! When no step is given, Hairer's heuristic (HNW I, §II.4, "Starting step size"; `HINIT` in
//! `DOPRI5`): h₀ = 0.01·‖y₀‖/‖f₀‖, one explicit Euler step to estimate ‖y''‖, and
//! h = min(100·h₀, (0.01/max(‖f₀‖, ‖y''‖))^(1/5)), norms weighted like the error norm. It costs
//! one right-hand-side evaluation.
//!
//! # Dense output
//! The 4th-order continuous extension of `DOPRI5` (HNW I, §II.6, the `CONTD5` coefficients
//! d₁..d₇): on [tₙ, tₙ + h], with θ = (t − tₙ)/h,
//!
//! `y(t) ≈ r₁ + θ(r₂ + (1−θ)(r₃ + θ(r₄ + (1−θ) r₅)))`,
//!
//! r₁ = yₙ, r₂ = yₙ₊₁ − yₙ, r₃ = h·k₁ − r₂, r₄ = r₂ − h·k₇ − r₃, r₅ = h·Σ dⱼ kⱼ. It interpolates
//! both ends and their derivatives (k₁, k₇), and its error is O(h⁵) per step, the same order as
//! the local error of the step itself, so the interpolant is as accurate as the tolerances.

use nalgebra::SVector;

use super::tableau::*;
use super::{IntegrationError, Ode, Stats, Tolerances};

/// Safety factor on the predicted optimal step.
const SAFETY: f64 = 0.9;
/// Smallest step ratio h_new/h.
const FAC_MIN: f64 = 0.2;
/// Largest step ratio h_new/h.
const FAC_MAX: f64 = 5.0;
/// Integral (previous-error) exponent of the PI controller (Hairer's `DOPRI5` default).
const BETA: f64 = 0.04;
/// Proportional exponent α = 1/5 − 0.75·β.
const ALPHA: f64 = 1.0 / ORDER as f64 - 0.75 * BETA;
/// Floor on the remembered previous error, so one near-exact step does not freeze the controller.
const ERR_OLD_MIN: f64 = 1e-4;
/// `ERR_OLD_MIN.powf(BETA)` = 10^(−0.16), as libm rounds it (checked by a unit test).
const ERR_OLD_MIN_POW: f64 = 0.691_830_970_918_936_5;
/// A step within 1 % of the remaining interval is stretched to land on it exactly (as `DOPRI5`),
/// so no sliver step is left.
const STRETCH: f64 = 1.01;

/// The continuous extension of one accepted step: y(t) between
/// [`t_start`](Self::t_start) and [`t_end`](Self::t_end) (formula in the
/// [module docs](crate::integrator::dopri5)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DenseOutput<const N: usize> {
    t_old: f64,
    t_new: f64,
    h: f64,
    r: [SVector<f64, N>; 5],
}

impl<const N: usize> DenseOutput<N> {
    /// A degenerate segment [t, t] holding y.
    fn point(t: f64, y: SVector<f64, N>) -> Self {
        Self {
            t_old: t,
            t_new: t,
            h: 0.0,
            r: [
                y,
                SVector::zeros(),
                SVector::zeros(),
                SVector::zeros(),
                SVector::zeros(),
            ],
        }
    }

    /// Start of the segment \[s\].
    #[must_use]
    pub fn t_start(&self) -> f64 {
        self.t_old
    }

    /// End of the segment \[s\].
    #[must_use]
    pub fn t_end(&self) -> f64 {
        self.t_new
    }

    /// Bounds [lo, hi] of the linear functional c·y(t) over the whole step, from the
    /// interpolant's form: c·y = ρ₁ + θρ₂ + θ(1−θ)(ρ₃ + θρ₄ + θ(1−θ)ρ₅) with ρᵢ = c·rᵢ, so it stays
    /// within (|ρ₃| + |ρ₄| + |ρ₅|/4)/4 of the chord from ρ₁ to ρ₁ + ρ₂. Conservative; `c` acts on
    /// the first `R` components.
    #[must_use]
    #[inline]
    pub fn bound<const R: usize>(&self, c: &SVector<f64, R>) -> (f64, f64) {
        // On a degenerate segment the functional is (y₀, 0, 0, 0, 0): the range (y₀, y₀).
        interpolant_range(&self.functional(c))
    }

    /// The interpolant's coefficient vectors r₁ … r₅: y(θ) = r₁ + θ(r₂ + (1−θ)(r₃ + θ(r₄ +
    /// (1−θ)r₅))) (on a degenerate segment r₁ = y₀ and the rest unused).
    #[must_use]
    #[inline]
    pub fn coefficients(&self) -> &[SVector<f64, N>; 5] {
        &self.r
    }

    /// The step's length as the interpolant normalises it, θ = (t − t_start)/span \[s\] (0 on a
    /// degenerate segment).
    #[must_use]
    pub fn span(&self) -> f64 {
        self.h
    }

    /// The interpolant of the linear functional c·y: (ρ₁, …, ρ₅) with c·y(θ) = ρ₁ + θρ₂ +
    /// θ(1−θ)(ρ₃ + θρ₄ + θ(1−θ)ρ₅) (`c` acts on the first `R` components; on a degenerate
    /// segment only ρ₁ is nonzero).
    #[must_use]
    pub fn functional<const R: usize>(&self, c: &SVector<f64, R>) -> [f64; 5] {
        let dot = |r: &SVector<f64, N>| (0..R).map(|i| c[i] * r[i]).sum::<f64>();
        if self.h == 0.0 {
            return [dot(&self.r[0]), 0.0, 0.0, 0.0, 0.0];
        }
        core::array::from_fn(|k| dot(&self.r[k]))
    }

    /// The first `R` components of [`DenseOutput::eval`] (the same arithmetic, row by row), for
    /// a caller that needs only part of the state.
    #[must_use]
    #[inline]
    pub fn eval_head<const R: usize>(&self, t: f64) -> SVector<f64, R> {
        self.eval_rows::<0, R>(t)
    }

    /// Components `FROM` … `FROM + R − 1` of [`DenseOutput::eval`] (the same arithmetic, row by
    /// row).
    #[must_use]
    #[inline]
    pub fn eval_rows<const FROM: usize, const R: usize>(&self, t: f64) -> SVector<f64, R> {
        let [r1, r2, r3, r4, r5] = &self.r;
        if self.h == 0.0 {
            return SVector::from_fn(|i, _| r1[FROM + i]);
        }
        let theta = (t - self.t_old) / self.h;
        let theta1 = 1.0 - theta;
        SVector::from_fn(|i, _| {
            let j = FROM + i;
            r1[j] + (r2[j] + (r3[j] + (r4[j] + r5[j] * theta1) * theta) * theta1) * theta
        })
    }

    /// The interpolated state at `t`.
    ///
    /// Meant for `t` in [`t_start`, `t_end`]; outside it this is a polynomial extrapolation
    /// (no check is made, nothing panics). On a degenerate segment (before the first step) it is
    /// the initial state.
    #[must_use]
    #[inline]
    pub fn eval(&self, t: f64) -> SVector<f64, N> {
        if self.h == 0.0 {
            return self.r[0];
        }
        let theta = (t - self.t_old) / self.h;
        let theta1 = 1.0 - theta;
        let [r1, r2, r3, r4, r5] = &self.r;
        r1 + (r2 + (r3 + (r4 + r5 * theta1) * theta) * theta1) * theta
    }
}

/// Bounds [lo, hi] over θ ∈ [0, 1] of ρ₁ + θρ₂ + θ(1−θ)(ρ₃ + θρ₄ + θ(1−θ)ρ₅), the interpolant of
/// a linear functional ([`DenseOutput::functional`]): within (|ρ₃| + |ρ₄| + |ρ₅|/4)/4 of the
/// chord from ρ₁ to ρ₁ + ρ₂. Conservative.
#[must_use]
#[inline]
pub fn interpolant_range(rho: &[f64; 5]) -> (f64, f64) {
    let [y0, dy, r3, r4, r5] = *rho;
    let bulge = (r3.abs() + r4.abs() + 0.25 * r5.abs()) * 0.25;
    ((y0 + dy).min(y0) - bulge, (y0 + dy).max(y0) + bulge)
}

/// The quantities of one step attempt.
struct Trial<const N: usize> {
    k3: SVector<f64, N>,
    k4: SVector<f64, N>,
    k5: SVector<f64, N>,
    k6: SVector<f64, N>,
    k7: SVector<f64, N>,
    y_new: SVector<f64, N>,
    /// Weighted RMS error norm; NaN/∞ when a value was not finite.
    err: f64,
}

/// A Dormand–Prince 5(4) stepper on [t0, t_bound]: the low-level interface, one accepted step
/// per [`step`](Self::step), with the dense output of that step.
///
/// [`Integrator`](super::Integrator) drives it; use it directly to observe every step (logging
/// at a finer grid than the events, checking the interpolant).
#[derive(Clone, Debug)]
pub struct Dopri5<const N: usize> {
    tol: Tolerances,
    t: f64,
    y: SVector<f64, N>,
    /// f(t, y), reused as the first stage of the next step (FSAL).
    f: SVector<f64, N>,
    t_bound: f64,
    /// Step to try next, before any shortening to land on `t_bound`.
    h: f64,
    err_old: f64,
    rejected_last: bool,
    finished: bool,
    attempts: usize,
    dense: DenseOutput<N>,
    stats: Stats,
}

impl<const N: usize> Dopri5<N> {
    /// Starts at (t0, y0), evaluating f(t0, y0). The first step is `h_first`, else `tol.h_init`,
    /// else the starting-step heuristic, capped to [`h_min`, `h_max`].
    ///
    /// # Errors
    /// [`IntegrationError::InvalidTolerances`], [`IntegrationError::InvalidInterval`] (non-finite
    /// times, `t_bound < t0`), [`IntegrationError::NonFinite`] (y0 or f(t0, y0) not finite).
    pub fn new<S: Ode<N>>(
        sys: &mut S,
        t0: f64,
        y0: &SVector<f64, N>,
        t_bound: f64,
        tol: &Tolerances,
        h_first: Option<f64>,
    ) -> Result<Self, IntegrationError> {
        tol.validate()?;
        Self::start(sys, t0, y0, t_bound, tol, h_first)
    }

    /// [`Dopri5::new`] with tolerances already validated (the [`Integrator`](super::Integrator)
    /// checked its own once, at construction, and starts a stepper every control period).
    /// Inlined, so the stepper is built in its caller's frame, not returned through a copy of
    /// its ~800 bytes: −1.6 % of an ideal-sensor balance run's instructions, −0.8 % with the
    /// modelled sensors (issue 13).
    #[inline(always)]
    pub(crate) fn start<S: Ode<N>>(
        sys: &mut S,
        t0: f64,
        y0: &SVector<f64, N>,
        t_bound: f64,
        tol: &Tolerances,
        h_first: Option<f64>,
    ) -> Result<Self, IntegrationError> {
        if !t0.is_finite() || !t_bound.is_finite() || t_bound < t0 {
            return Err(IntegrationError::InvalidInterval { t0, t_end: t_bound });
        }
        if !all_finite(y0) {
            return Err(IntegrationError::NonFinite { t: t0 });
        }
        let mut stats = Stats::default();
        let f0 = sys.rhs_at_node(t0, y0);
        stats.rhs_evals += 1;
        if !all_finite(&f0) {
            return Err(IntegrationError::NonFinite { t: t0 });
        }
        let finished = t_bound == t0;
        let h = match h_first.or(tol.h_init) {
            Some(h) if h.is_finite() && h > 0.0 => h,
            _ if finished => tol.h_max.min(1.0),
            _ => initial_step(sys, t0, y0, &f0, t_bound, tol, &mut stats),
        };
        Ok(Self {
            tol: *tol,
            t: t0,
            y: *y0,
            f: f0,
            t_bound,
            h: h.min(tol.h_max).max(tol.h_min),
            err_old: ERR_OLD_MIN,
            rejected_last: false,
            finished,
            attempts: 0,
            dense: DenseOutput::point(t0, *y0),
            stats,
        })
    }

    /// Current time \[s\] (the end of the last accepted step).
    #[must_use]
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Current state y(t).
    #[must_use]
    pub fn y(&self) -> &SVector<f64, N> {
        &self.y
    }

    /// f(t, y) at the current point.
    #[must_use]
    pub fn derivative(&self) -> &SVector<f64, N> {
        &self.f
    }

    /// The end of the interval \[s\].
    #[must_use]
    pub fn t_bound(&self) -> f64 {
        self.t_bound
    }

    /// Whether `t_bound` has been reached.
    #[must_use]
    pub fn is_finished(&self) -> bool {
        self.finished
    }

    /// Dense output of the last accepted step (degenerate before the first step).
    #[must_use]
    pub fn dense(&self) -> &DenseOutput<N> {
        &self.dense
    }

    /// The step the controller proposes next \[s\]. After the final step, which was shortened to
    /// land on `t_bound`, it is the larger of the proposal and the step it replaced, so a
    /// following interval starts at the step size the solution supports. (On a zero-length
    /// interval nothing was learned and this is only a placeholder.)
    #[must_use]
    pub fn proposed_step(&self) -> f64 {
        self.h
    }

    /// Counters of this stepper.
    #[must_use]
    pub fn stats(&self) -> Stats {
        self.stats
    }

    pub(crate) fn add_event_evals(&mut self, n: usize) {
        self.stats.event_evals += n;
    }

    /// Advances by one accepted step (retrying rejected attempts internally) and returns its
    /// dense output. Does nothing once [`is_finished`](Self::is_finished).
    ///
    /// # Errors
    /// [`IntegrationError::NonFinite`], [`IntegrationError::StepSizeTooSmall`],
    /// [`IntegrationError::TooManySteps`]; the stepper stays at the last accepted point.
    pub fn step<S: Ode<N>>(&mut self, sys: &mut S) -> Result<&DenseOutput<N>, IntegrationError> {
        while !self.finished {
            if self.attempts >= self.tol.max_steps {
                return Err(IntegrationError::TooManySteps {
                    t: self.t,
                    steps: self.attempts,
                });
            }
            self.attempts += 1;
            let remaining = self.t_bound - self.t;
            let last = STRETCH * self.h >= remaining;
            // Below this a step no longer moves t reliably (or the user forbade it). The final,
            // shortened step is exempt: it only closes the interval.
            let floor = self
                .tol
                .h_min
                .max(10.0 * f64::EPSILON * self.t.abs())
                .max(f64::MIN_POSITIVE);
            if !last && self.h < floor {
                return Err(IntegrationError::StepSizeTooSmall {
                    t: self.t,
                    h: self.h,
                });
            }
            let (h, t_new) = if last {
                (remaining, self.t_bound)
            } else {
                (self.h, self.t + self.h)
            };

            let trial = self.attempt(sys, h, t_new);
            self.stats.rhs_evals += 6;

            if !trial.err.is_finite() {
                self.stats.rejected += 1;
                self.rejected_last = true;
                self.h = h * FAC_MIN;
                if self.h < floor {
                    return Err(IntegrationError::NonFinite { t: self.t });
                }
                continue;
            }

            let fac_p = trial.err.powf(ALPHA);
            if trial.err <= 1.0 {
                let ratio = (SAFETY / (fac_p / err_old_pow(self.err_old))).clamp(FAC_MIN, FAC_MAX);
                let mut h_new = h * ratio;
                if self.rejected_last {
                    h_new = h_new.min(h);
                }
                if last {
                    h_new = h_new.max(self.h);
                }
                self.err_old = trial.err.max(ERR_OLD_MIN);
                self.accept(h, t_new, &trial);
                self.h = h_new.min(self.tol.h_max).max(self.tol.h_min);
                self.rejected_last = false;
                self.finished = last;
                return Ok(&self.dense);
            }

            self.stats.rejected += 1;
            self.rejected_last = true;
            self.h = h * (SAFETY / trial.err.powf(1.0 / ORDER as f64)).max(FAC_MIN);
        }
        Ok(&self.dense)
    }

    /// Evaluates stages 2–7 from (t, y, k₁ = f) and the error norm.
    #[inline]
    fn attempt<S: Ode<N>>(&self, sys: &mut S, h: f64, t_new: f64) -> Trial<N> {
        let (t, y, k1) = (self.t, &self.y, &self.f);
        let k2 = sys.rhs(t + C2 * h, &(y + k1 * (h * A21)));
        let k3 = sys.rhs(t + C3 * h, &(y + (k1 * A31 + k2 * A32) * h));
        let k4 = sys.rhs(t + C4 * h, &(y + (k1 * A41 + k2 * A42 + k3 * A43) * h));
        let k5 = sys.rhs(
            t + C5 * h,
            &(y + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * h),
        );
        let k6 = sys.rhs(
            t_new,
            &(y + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * h),
        );
        let y_new = y + (k1 * A71 + k3 * A73 + k4 * A74 + k5 * A75 + k6 * A76) * h;
        let k7 = sys.rhs_at_node(t_new, &y_new);
        let e = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * h;

        let mut sum = 0.0;
        for i in 0..N {
            let scale = self.tol.atol + self.tol.rtol * y[i].abs().max(y_new[i].abs());
            let r = e[i] / scale;
            sum += r * r;
        }
        let mut err = (sum / N.max(1) as f64).sqrt();
        // An infinite y_new makes its scale infinite and its ratio 0: catch it explicitly.
        if !all_finite(&y_new) || !all_finite(&k7) {
            err = f64::NAN;
        }
        Trial {
            k3,
            k4,
            k5,
            k6,
            k7,
            y_new,
            err,
        }
    }

    /// Moves to the end of an accepted attempt and builds its dense output.
    #[inline]
    fn accept(&mut self, h: f64, t_new: f64, s: &Trial<N>) {
        let k1 = &self.f;
        let ydiff = s.y_new - self.y;
        let bspl = k1 * h - ydiff;
        let r4 = ydiff - s.k7 * h - bspl;
        let r5 = (k1 * D1 + s.k3 * D3 + s.k4 * D4 + s.k5 * D5 + s.k6 * D6 + s.k7 * D7) * h;
        // Normalise θ by the interval as stored, t_new − t_old (which may differ from h in the last
        // bits), so that θ = 1 exactly at t_new and the interpolant ends on y_new.
        let span = t_new - self.t;
        self.dense = DenseOutput {
            t_old: self.t,
            t_new,
            h: span,
            r: [self.y, ydiff, bspl, r4, r5],
        };
        self.t = t_new;
        self.y = s.y_new;
        self.f = s.k7;
        self.stats.steps += 1;
    }
}

/// err_old^β. Every call starts from the floor `ERR_OLD_MIN` (most first steps of a control
/// period see it), whose power is a constant: `ERR_OLD_MIN_POW` is `ERR_OLD_MIN.powf(BETA)` bit
/// for bit (tested), without a `pow` per call.
#[inline]
fn err_old_pow(err_old: f64) -> f64 {
    if err_old == ERR_OLD_MIN { ERR_OLD_MIN_POW } else { err_old.powf(BETA) }
}

#[inline]
fn all_finite<const N: usize>(v: &SVector<f64, N>) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Hairer's starting step (`HINIT`), capped by `h_max` and the interval.
fn initial_step<S: Ode<N>, const N: usize>(
    sys: &mut S,
    t0: f64,
    y0: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    t_bound: f64,
    tol: &Tolerances,
    stats: &mut Stats,
) -> f64 {
    let rms = |v: &SVector<f64, N>| -> f64 {
        let mut sum = 0.0;
        for i in 0..N {
            let r = v[i] / (tol.atol + tol.rtol * y0[i].abs());
            sum += r * r;
        }
        (sum / N.max(1) as f64).sqrt()
    };
    let h_cap = tol.h_max.min(t_bound - t0);
    let d0 = rms(y0);
    let d1 = rms(f0);
    let h0 = if d0 < 1e-10 || d1 < 1e-10 {
        1e-6
    } else {
        0.01 * d0 / d1
    }
    .min(h_cap);
    let f1 = sys.rhs(t0 + h0, &(y0 + f0 * h0));
    stats.rhs_evals += 1;
    let d2 = rms(&(f1 - f0)) / h0;
    if !d2.is_finite() {
        return h0;
    }
    let d = d1.max(d2);
    let h1 = if d <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / d).powf(1.0 / ORDER as f64)
    };
    (100.0 * h0).min(h1).min(h_cap)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_floor_power_is_libm_s() {
        assert_eq!(ERR_OLD_MIN_POW.to_bits(), ERR_OLD_MIN.powf(BETA).to_bits());
        assert_eq!(err_old_pow(0.5).to_bits(), 0.5f64.powf(BETA).to_bits());
    }
}
