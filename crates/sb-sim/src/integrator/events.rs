//! Event functions and the location of their zero crossings on the dense output.
//!
//! After each accepted step [tₙ, tₙ₊₁] every event function gₖ is evaluated at the step end. A
//! sign change against tₙ brackets a root, which the Illinois variant of regula falsi (Dowell &
//! Jarratt 1971) refines on gₖ(t, y(t)), y(t) from the dense output, until the bracket is
//! narrower than `event_tol` (1e-12 s by default); the root finder falls back to bisection after
//! 40 iterations, so it always terminates. The earliest root among all event functions is
//! reported.
//!
//! Conventions, chosen for a hybrid simulator that restarts at every event:
//! - **Far side.** The reported time is the bracket end *after* the root: gₖ(t_e, y_e) already
//!   has its new sign, or is exactly 0, so mode logic evaluated at (t_e, y_e) sees the new side.
//!   0 ≤ t_e − t* ≤ `event_tol`, t* the root of gₖ along the *computed* trajectory (the dense
//!   output); its distance to the exact root is the trajectory's error divided by |dgₖ/dt|
//!   (≈ 5e-12 s for the oscillator test at the default tolerances).
//! - **Zero at the start.** A gₖ that is exactly 0 at t0 does not fire; it takes the sign it moves
//!   to, read from the dense output just after the start (at 10⁻⁴ of the first step, then 10⁻²,
//!   ½), so a function that leaves zero and comes back within that step is still caught. After a
//!   mode switch, set the state exactly on the switching surface (e.g. equal velocities on entering
//!   stiction) so the restarted function starts at 0, not a hair past the surface (from where a
//!   reversed velocity would cross straight back).
//! - **Touching.** A gₖ that reaches exactly 0 at a step end counts as a crossing there.
//! - **Missed pairs.** Two roots of one gₖ within one step leave no sign change and are not seen;
//!   bound `h_max` if that matters.

use nalgebra::SVector;

use super::dopri5::{DenseOutput, Dopri5};
use super::{IntegrationError, Ode, Outcome, Tolerances};

/// Bisection replaces the Illinois estimate after this many iterations.
const ILLINOIS_ITERATIONS: usize = 40;
/// Fractions of the step at which a function that started at exactly 0 is probed for the sign
/// it moves to (the first nonzero value counts). Early, so that a function that leaves zero and
/// returns within the same step (a relative velocity that reverses, a ball that bounces back
/// through the floor in one long step) still shows a sign change.
const PROBES: [f64; 3] = [1e-4, 1e-2, 0.5];
/// Hard cap on root-finder iterations (40 Illinois + 60 bisections reach 1e-12 s from any
/// bracket shorter than ~10⁶ s).
const MAX_ITERATIONS: usize = 100;

/// E scalar event functions g(t, y) ∈ Rᴱ whose zero crossings stop the integration.
///
/// Implemented for every `FnMut(f64, &SVector<f64, N>) -> [f64; E]`; [`NoEvents`] is the empty
/// set.
pub trait EventFunctions<const N: usize, const E: usize> {
    /// The E event-function values at (t, y). They must be finite
    /// ([`IntegrationError::EventNonFinite`] otherwise).
    fn values(&mut self, t: f64, y: &SVector<f64, N>) -> [f64; E];

    /// Called once per accepted step with its dense output and the part [t_from, t_to] of it
    /// that the integration keeps (up to the event when one cuts the step short), in time order.
    /// Lets a caller sample the trajectory between steps (the simulator's encoder model) without
    /// restarting the integrator. Default: nothing.
    #[inline]
    fn on_step(&mut self, _dense: &DenseOutput<N>, _t_from: f64, _t_to: f64) {}
}

impl<F, const N: usize, const E: usize> EventFunctions<N, E> for F
where
    F: FnMut(f64, &SVector<f64, N>) -> [f64; E],
{
    #[inline]
    fn values(&mut self, t: f64, y: &SVector<f64, N>) -> [f64; E] {
        self(t, y)
    }
}

/// No event functions (E = 0): integrate to the end.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NoEvents;

impl<const N: usize> EventFunctions<N, 0> for NoEvents {
    #[inline]
    fn values(&mut self, _t: f64, _y: &SVector<f64, N>) -> [f64; 0] {
        []
    }
}

/// Direction of a zero crossing.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Crossing {
    /// From negative to positive (or to 0 from below).
    Rising,
    /// From positive to negative (or to 0 from above).
    Falling,
}

impl Crossing {
    /// The crossing that leaves a function of sign `from` (±1).
    fn leaving(from: i8) -> Self {
        if from < 0 {
            Self::Rising
        } else {
            Self::Falling
        }
    }
}

/// The first zero crossing of an event function.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventHit<const N: usize> {
    /// Index k of the event function gₖ.
    pub index: usize,
    /// Crossing time \[s\], within `event_tol` after the root of the computed trajectory.
    pub t: f64,
    /// y(t) from the dense output (the step end itself when the crossing is there).
    pub y: SVector<f64, N>,
    /// Direction of the crossing.
    pub direction: Crossing,
}

#[inline]
fn sign(x: f64) -> i8 {
    if x > 0.0 {
        1
    } else if x < 0.0 {
        -1
    } else {
        0
    }
}

/// Event functions with finiteness check and an evaluation counter.
struct Probe<'a, Ev> {
    events: &'a mut Ev,
    evals: usize,
}

impl<Ev> Probe<'_, Ev> {
    #[inline]
    fn eval<const N: usize, const E: usize>(
        &mut self,
        t: f64,
        y: &SVector<f64, N>,
    ) -> Result<[f64; E], IntegrationError>
    where
        Ev: EventFunctions<N, E>,
    {
        self.evals += 1;
        let g = self.events.values(t, y);
        match g.iter().position(|v| !v.is_finite()) {
            Some(index) => Err(IntegrationError::EventNonFinite { index, t }),
            None => Ok(g),
        }
    }
}

/// A sign change of gₖ between `a` (value `ga`, nonzero) and `b` (value `gb`, other sign or 0).
#[derive(Clone, Copy)]
struct Bracket {
    a: f64,
    ga: f64,
    b: f64,
    gb: f64,
}

/// Steps `stepper` to its bound, stopping at the first crossing (see the module docs).
pub(crate) fn run_until_event<S, Ev, const N: usize, const E: usize>(
    stepper: &mut Dopri5<N>,
    sys: &mut S,
    events: &mut Ev,
    tol: &Tolerances,
) -> Result<Outcome<N>, IntegrationError>
where
    S: Ode<N>,
    Ev: EventFunctions<N, E>,
{
    let mut probe = Probe { events, evals: 0 };
    let result = scan(stepper, sys, &mut probe, tol.event_tol);
    stepper.add_event_evals(probe.evals);
    result
}

fn scan<S, Ev, const N: usize, const E: usize>(
    stepper: &mut Dopri5<N>,
    sys: &mut S,
    probe: &mut Probe<'_, Ev>,
    event_tol: f64,
) -> Result<Outcome<N>, IntegrationError>
where
    S: Ode<N>,
    Ev: EventFunctions<N, E>,
{
    let mut g_prev: [f64; E] = if E == 0 {
        [0.0; E]
    } else {
        probe.eval(stepper.t(), stepper.y())?
    };
    // 0 = "started at exactly 0, direction not yet known".
    let mut s_prev: [i8; E] = g_prev.map(sign);

    while !stepper.is_finished() {
        let t_old = stepper.t();
        stepper.step(sys)?;
        if E == 0 {
            probe.events.on_step(stepper.dense(), t_old, stepper.t());
            continue;
        }
        let (t_new, dense) = (stepper.t(), stepper.dense());
        let g_new: [f64; E] = probe.eval(t_new, stepper.y())?;
        // Event values at the probe points, computed only for functions that started at 0.
        let mut probes: [Option<[f64; E]>; PROBES.len()] = [None; PROBES.len()];
        // (time, index, direction) of the earliest crossing so far.
        let mut first: Option<(f64, usize, Crossing)> = None;

        for k in 0..E {
            let s_new = sign(g_new[k]);
            let (bracket, from) = if s_prev[k] != 0 {
                if s_new == s_prev[k] {
                    continue;
                }
                (
                    Bracket {
                        a: t_old,
                        ga: g_prev[k],
                        b: t_new,
                        gb: g_new[k],
                    },
                    s_prev[k],
                )
            } else {
                if s_new == 0 {
                    continue;
                }
                // The sign gₖ moves to, read just after the start.
                let mut early = None;
                for (j, theta) in PROBES.iter().enumerate() {
                    let t = t_old + theta * (t_new - t_old);
                    let g = match probes[j] {
                        Some(g) => g,
                        None => *probes[j].insert(probe.eval(t, &dense.eval(t))?),
                    };
                    if g[k] != 0.0 {
                        early = Some((t, g[k]));
                        break;
                    }
                }
                match early {
                    Some((t, g)) if sign(g) != s_new => (
                        Bracket {
                            a: t,
                            ga: g,
                            b: t_new,
                            gb: g_new[k],
                        },
                        sign(g),
                    ),
                    _ => continue,
                }
            };
            if first.is_some_and(|(t, _, _)| t <= bracket.a) {
                continue;
            }
            let t_e = locate(probe, dense, k, bracket, event_tol)?;
            if first.is_none_or(|(t, _, _)| t_e < t) {
                first = Some((t_e, k, Crossing::leaving(from)));
            }
        }

        probe.events.on_step(dense, t_old, first.map_or(t_new, |(t, _, _)| t));
        if let Some((t, index, direction)) = first {
            let y = if t == t_new {
                *stepper.y()
            } else {
                dense.eval(t)
            };
            return Ok(Outcome::Event(EventHit {
                index,
                t,
                y,
                direction,
            }));
        }
        for k in 0..E {
            if g_new[k] != 0.0 {
                s_prev[k] = sign(g_new[k]);
            }
        }
        g_prev = g_new;
    }
    Ok(Outcome::Reached {
        t: stepper.t(),
        y: *stepper.y(),
    })
}

/// Illinois root finding of gₖ(t, y(t)) on a bracket; returns the far end of the final
/// bracket (where gₖ has its new sign or is 0).
fn locate<Ev, const N: usize, const E: usize>(
    probe: &mut Probe<'_, Ev>,
    dense: &DenseOutput<N>,
    k: usize,
    bracket: Bracket,
    event_tol: f64,
) -> Result<f64, IntegrationError>
where
    Ev: EventFunctions<N, E>,
{
    let Bracket {
        mut a,
        mut ga,
        mut b,
        mut gb,
    } = bracket;
    if gb == 0.0 {
        return Ok(b);
    }
    // Which end the previous iterate replaced: -1 = a, +1 = b, 0 = none yet.
    let mut side = 0i8;
    for iteration in 0..MAX_ITERATIONS {
        if b - a <= event_tol {
            break;
        }
        let half = 0.5 * event_tol;
        let mut c = if iteration < ILLINOIS_ITERATIONS {
            b - gb * (b - a) / (gb - ga)
        } else {
            0.5 * (a + b)
        };
        // Keep the iterate strictly inside, at least event_tol/2 from either end, so the bracket
        // shrinks to event_tol even when the secant keeps hugging one end.
        if !c.is_finite() {
            c = 0.5 * (a + b);
        }
        c = c.clamp(a + half, b - half);
        let gc = probe.eval::<N, E>(c, &dense.eval(c))?[k];
        if gc == 0.0 {
            return Ok(c);
        }
        if sign(gc) == sign(gb) {
            b = c;
            gb = gc;
            if side == 1 {
                ga *= 0.5;
            }
            side = 1;
        } else {
            a = c;
            ga = gc;
            if side == -1 {
                gb *= 0.5;
            }
            side = -1;
        }
    }
    Ok(b)
}
