//! Two laws joined at a sprocket angle: the hand-over between supports of the staircase maneuver
//! (issue 16). The climb's edge law gives way to the arc law where the tread's run ends on the
//! edge, the arc law to a law for the cylinder's top and the face on the way there; each law
//! was designed for its own support (the run, the idler's arc, the top), and a law kept past
//! its support's end tips the robot (the arc's gains on the face: 4 of 4 moves,
//! `crates/sb-sim/tests/arc_perch.rs`).
//!
//! **When.** On the estimate's φ, not the reference's: the hand-over follows where the robot
//! is. With the move toward decreasing φ ([`Direction::Decreasing`]) the `after` law takes over
//! once φ̂ < φ_h − δ and gives the robot back to `before` once φ̂ ≥ φ_h + δ, δ the hysteresis
//! (the reverse for [`Direction::Increasing`]; a descent runs the same joint backwards).
//!
//! **Bumpless.** At a hand-over the incoming law's integral state ξ is set so that its feedback
//! equals the outgoing law's at this step's (x̃, ξ): K_to,x x̃ + K_to,ξ ξ_to = K_from,x x̃ +
//! K_from,ξ ξ_from, solved for ξ_to (K_to,ξ is 2 × 2), held to the incoming law's integral
//! limit ([`Controller::set_integral`]). Both laws track the loop's reference and add its u*,
//! so the command continues where their friction compensators (eq 20) agree; otherwise it
//! steps by their difference (up to a_T in u₂ when one has a chassis term and the other not).
//! Without it the idler rocked over the cylinder's top, 7–29 hand-overs in a move instead of 3
//! (measured with the face perch's law switched in at the top, the arc test).
//!
//! Laws nest: a [`HandOver`] is itself [`Bumpless`], the active side answering (its gain, its
//! ξ, its [`Law::support`]), so the maneuver's edge → arc → face is
//! `HandOver<Controller, HandOver<Controller, OnSupport<Controller>>>`; [`OnSupport`] names the
//! support (the state estimator's model) a law runs on. No allocation; `f32` or `f64`.

use nalgebra::{SMatrix, Vector2};
use sb_model::{Real, State};

use crate::controller::{Command, Controller, Law};
use crate::estimator::Support;
use crate::trajectory::Reference;

/// A law whose feedback is u_fb = K(φ*) (x̃, ξ) with an integral state it can be handed:
/// what a bumpless hand-over needs of each side.
pub trait Bumpless<T: Real>: Law<T> {
    /// The gain K on x̄ = (x̃, ξ) at φ* = `phi` (as the law's step applies it).
    fn gain_at(&self, phi: T) -> SMatrix<T, 2, 8>;
    /// The integral state ξ [rad·s].
    fn integral(&self) -> Vector2<T>;
    /// Sets ξ (a non-finite ξ is ignored; each entry held to the law's limit).
    fn set_integral(&mut self, xi: Vector2<T>);
}

impl<T: Real, const N: usize> Bumpless<T> for Controller<T, N> {
    fn gain_at(&self, phi: T) -> SMatrix<T, 2, 8> {
        Controller::gain_at(self, phi)
    }

    fn integral(&self) -> Vector2<T> {
        Controller::integral(self)
    }

    fn set_integral(&mut self, xi: Vector2<T>) {
        Controller::set_integral(self, xi);
    }
}

/// Which way the maneuver moves the sprocket angle φ through the hand-over.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// `after` is past the hand-over at smaller φ (the climb onto the top face in the floating
    /// base's sign convention).
    Decreasing,
    /// `after` is past it at larger φ.
    Increasing,
}

/// Which of the two laws runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// The law before the hand-over.
    Before,
    /// The law after it.
    After,
}

/// A hand-over's angle or hysteresis was not finite, or the hysteresis negative.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct InvalidHandOver;

impl core::fmt::Display for InvalidHandOver {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("a hand-over needs a finite angle and a finite, non-negative hysteresis")
    }
}

impl core::error::Error for InvalidHandOver {}

/// Two laws joined at sprocket angle φ_h (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HandOver<T: Real, A, B> {
    /// The law before the hand-over.
    pub before: A,
    /// The law after it.
    pub after: B,
    phi_at: T,
    hysteresis: T,
    direction: Direction,
    side: Side,
    hand_overs: u32,
}

impl<T: Real, A: Bumpless<T>, B: Bumpless<T>> HandOver<T, A, B> {
    /// `before` until the estimate's φ passes `phi_at` \[rad\] by `hysteresis` \[rad\] in
    /// `direction`, then `after`. Starts on `before`.
    ///
    /// # Errors
    /// [`InvalidHandOver`] for a non-finite angle or hysteresis, or a negative hysteresis.
    pub fn new(before: A, after: B, phi_at: T, hysteresis: T, direction: Direction) -> Result<Self, InvalidHandOver> {
        if !(phi_at.finite() && hysteresis.finite() && hysteresis >= T::zero()) {
            return Err(InvalidHandOver);
        }
        Ok(Self { before, after, phi_at, hysteresis, direction, side: Side::Before, hand_overs: 0 })
    }

    /// The law that runs now.
    #[must_use]
    pub fn side(&self) -> Side {
        self.side
    }

    /// Hand-overs so far, either way.
    #[must_use]
    pub fn hand_overs(&self) -> u32 {
        self.hand_overs
    }

    /// The side the estimate's φ asks for, from the side now (the hysteresis band keeps it).
    fn wanted(&self, phi: T) -> Side {
        let past = match self.direction {
            Direction::Decreasing => self.phi_at - phi,
            Direction::Increasing => phi - self.phi_at,
        };
        let beyond = match self.side {
            Side::After => past > -self.hysteresis,
            Side::Before => past > self.hysteresis,
        };
        if beyond { Side::After } else { Side::Before }
    }

    fn active(&self) -> &dyn Bumpless<T> {
        match self.side {
            Side::Before => &self.before,
            Side::After => &self.after,
        }
    }

    fn active_mut(&mut self) -> &mut dyn Bumpless<T> {
        match self.side {
            Side::Before => &mut self.before,
            Side::After => &mut self.after,
        }
    }
}

/// ξ for a law with gain `to` whose feedback at (x̃, ·) equals `from`'s at (x̃, ξ_from); `None`
/// where `to`'s ξ block is singular.
fn continuing<T: Real>(from: &SMatrix<T, 2, 8>, xi_from: &Vector2<T>, to: &SMatrix<T, 2, 8>, x_tilde: &State<T>) -> Option<Vector2<T>> {
    let u = from.fixed_columns::<6>(0) * x_tilde + from.fixed_columns::<2>(6) * xi_from;
    let k_xi = to.fixed_columns::<2>(6).into_owned();
    let xi = k_xi.try_inverse()? * (u - to.fixed_columns::<6>(0) * x_tilde);
    xi.iter().all(|v| v.finite()).then_some(xi)
}

impl<T: Real, A: Bumpless<T>, B: Bumpless<T>> Law<T> for HandOver<T, A, B> {
    fn step(&mut self, estimate: &State<T>, reference: &Reference<T>) -> Command<T> {
        // A non-finite estimate or reference hands nothing over: the active law faults safely.
        if estimate.iter().all(|v| v.finite()) && reference.is_finite() {
            let wanted = self.wanted(estimate[0]);
            if wanted != self.side {
                let x_tilde = estimate - reference.x;
                let phi = reference.x[0];
                let (from_k, from_xi) = (self.active().gain_at(phi), self.active().integral());
                self.side = wanted;
                self.hand_overs = self.hand_overs.saturating_add(1);
                let to_k = self.active().gain_at(phi);
                if let Some(xi) = continuing(&from_k, &from_xi, &to_k, &x_tilde) {
                    self.active_mut().set_integral(xi);
                }
            }
        }
        self.active_mut().step(estimate, reference)
    }

    fn tracking(&self, reference: &Reference<T>) -> Reference<T> {
        self.active().tracking(reference)
    }

    fn anchor(&mut self) -> Option<State<T>> {
        self.active_mut().anchor()
    }

    fn rehome(&mut self) -> Option<T> {
        self.active_mut().rehome()
    }

    /// Both laws restarted, `before` running (the hand-overs counted on).
    fn restart(&mut self) {
        self.before.restart();
        self.after.restart();
        self.side = Side::Before;
    }

    fn support(&self) -> Support {
        self.active().support()
    }
}

impl<T: Real, A: Bumpless<T>, B: Bumpless<T>> Bumpless<T> for HandOver<T, A, B> {
    fn gain_at(&self, phi: T) -> SMatrix<T, 2, 8> {
        self.active().gain_at(phi)
    }

    fn integral(&self) -> Vector2<T> {
        self.active().integral()
    }

    fn set_integral(&mut self, xi: Vector2<T>) {
        self.active_mut().set_integral(xi);
    }
}

/// A law and the support it runs on ([`Law::support`]: whose model the state estimator runs);
/// everything else is the law's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OnSupport<L> {
    /// The law.
    pub law: L,
    /// Its support.
    pub support: Support,
}

impl<T: Real, L: Law<T>> Law<T> for OnSupport<L> {
    fn step(&mut self, estimate: &State<T>, reference: &Reference<T>) -> Command<T> {
        self.law.step(estimate, reference)
    }

    fn tracking(&self, reference: &Reference<T>) -> Reference<T> {
        self.law.tracking(reference)
    }

    fn anchor(&mut self) -> Option<State<T>> {
        self.law.anchor()
    }

    fn rehome(&mut self) -> Option<T> {
        self.law.rehome()
    }

    fn restart(&mut self) {
        self.law.restart();
    }

    fn support(&self) -> Support {
        self.support
    }
}

impl<T: Real, L: Bumpless<T>> Bumpless<T> for OnSupport<L> {
    fn gain_at(&self, phi: T) -> SMatrix<T, 2, 8> {
        self.law.gain_at(phi)
    }

    fn integral(&self) -> Vector2<T> {
        self.law.integral()
    }

    fn set_integral(&mut self, xi: Vector2<T>) {
        self.law.set_integral(xi);
    }
}
