//! The floor → edge transfer (issue 16): from standing on the idler with the tread run against
//! the step edge to balancing on the edge alone, as a control law with explicit phases.
//!
//! **Why a law of its own.** On two contacts (the idler rolling on the lower floor, the run
//! rolling on the edge) the tread assembly and its belt are held by four contact rows: they
//! cannot move unless a contact slips. Only the chassis moves, driven by u₂; u₁ only squeezes
//! the assembly between the two contacts. The edge controller's gains, designed for the edge
//! alone, where u₂ balances the assembly by reaction, push the chassis the wrong way here
//! (flown: both commands saturate and the robot tips within 0.5 s).
//!
//! **The phases** ([`Phase`]), each with its entry condition and a timeout:
//! 1. [`Phase::Swing`]: the chassis swings from the floor perch's θ₀ (the centre of mass over
//!    the idler) to the edge perch's θ₁ (over the edge contact) along a quintic in time,
//!    `swing_time` long; u₂ = the static torque of the table at θ_ref, the motor's back-EMF and
//!    the joint's Coulomb friction at θ̇_ref, and a PD on θ; u₁ = the
//!    table's squeeze at θ_ref, the middle of the interval that keeps both contacts in their
//!    friction cones (computed on the host from the floating-base model:
//!    `sb_sim::floating::transfer`). Leaves when the time is up and |θ̂ − θ₁| ≤ `tolerance`.
//! 2. [`Phase::Unload`]: θ held at θ₁, u₁ ramps linearly over `unload_time` to the table's
//!    `unload_u1`, where the idler carries nothing: the edge takes the weight; and on at the
//!    same rate, by up to `overshoot`, until the tread-shaft encoder sees the belt travel
//!    `lift_off` on its assembly (the idler has lifted, the run climbs the edge): the entry
//!    condition of the balance, from the sensors alone. Timeout: `timeout` past `unload_time`.
//! 3. [`Phase::Balance`]: the edge controller (first stepped here, so its integral state starts
//!    at zero; restarted, [`Law::restart`], when handed the robot again after a landing) with the reference `after` gives from the time since the hand-over (the edge
//!    perch, or the climb's path from it). The state estimator takes the pose the two contacts
//!    held there ([`Law::anchor`]). With [`TransferSettings::reland`], an idler that lands on
//!    the floor again early in this phase sends the law back to the unloading ([`Reland`]).
//!
//! With [`TransferSettings::rehome`] the first step re-homes φ ([`Law::rehome`]): the steps of a
//! staircase after the first reach their edge with the belt rolled on.
//!
//! On two contacts the law reads θ as α (the table's, held) − (α − θ) (the chassis encoder's
//! relative angle in the estimate), not the inertial estimate: the estimator's model is the edge
//! model's, whose assembly is not held.
//!
//! Safe state ([`Phase::Safe`], u = 0, with its [`Abort`] reason): a non-finite estimate, a
//! tracking error beyond `max_error` in the swing or unload, a swing that does not reach θ₁
//! within `timeout` after its time is up, or an idler that keeps landing ([`Abort::Relanded`]).
//!
//! No allocation, no panic path; generic over the scalar (f32 on the firmware).

use crate::controller::{Command, Faults, Law, saturate};
use crate::trajectory::Reference;
use nalgebra::Vector2;
use sb_model::{Input, Real, State};

/// The static commands along the swing, from the floating-base model, at `N` chassis angles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransferTable<T: Real, const N: usize> {
    /// Chassis angles θ \[rad\], from θ₀ (the floor perch's) to θ₁ (the edge perch's), monotone.
    pub theta: [T; N],
    /// u₁ at each θ: the squeeze in the middle of the interval both friction cones allow.
    pub u1: [T; N],
    /// u₂ at each θ: the torque that holds the chassis there at rest.
    pub u2: [T; N],
    /// u₁ at θ₁ where the idler's normal force is zero (the end of [`Phase::Unload`]).
    pub unload_u1: T,
    /// The tread angle α \[rad\] and sprocket angle φ \[rad\] the two contacts hold.
    pub alpha: T,
    /// The sprocket angle φ \[rad\] (eq 7 at the contact).
    pub phi: T,
}

impl<T: Real, const N: usize> TransferTable<T, N> {
    /// (u₁, u₂) at θ, linear between the table's angles, held beyond its ends.
    #[must_use]
    pub fn at(&self, theta: T) -> (T, T) {
        let last = N - 1;
        // Whether θ is on θ₀'s side of θᵢ (the table runs either way).
        let rising = self.theta[last] >= self.theta[0];
        let before = |i: usize| if rising { theta <= self.theta[i] } else { theta >= self.theta[i] };
        if N == 1 || before(0) {
            return (self.u1[0], self.u2[0]);
        }
        let mut i = 0;
        while i + 1 < last && !before(i + 1) {
            i += 1;
        }
        if !before(last) {
            return (self.u1[last], self.u2[last]);
        }
        let span = self.theta[i + 1] - self.theta[i];
        let f = if span.abs() > T::zero() { ((theta - self.theta[i]) / span).max(T::zero()).min(T::one()) } else { T::zero() };
        (self.u1[i] + (self.u1[i + 1] - self.u1[i]) * f, self.u2[i] + (self.u2[i + 1] - self.u2[i]) * f)
    }
}

/// Timing and gains of the transfer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransferSettings<T: Real> {
    /// Control period \[s\].
    pub h: T,
    /// Duration of the swing \[s\].
    pub swing_time: T,
    /// Duration of the unloading ramp \[s\].
    pub unload_time: T,
    /// PD on θ: u₂ per rad of error and per rad/s.
    pub kp: T,
    /// See `kp`.
    pub kd: T,
    /// Feed-forward of the chassis motor's back-EMF: u₂ per rad/s of θ̇_ref (ζ_T / σ_T).
    pub kv: T,
    /// Feed-forward of the chassis joint's Coulomb friction, signed with θ̇_ref (c_T / σ_T).
    pub kc: T,
    /// |θ̂ − θ₁| that ends the swing \[rad\].
    pub tolerance: T,
    /// |θ̂ − θ_ref| beyond which the transfer gives up \[rad\].
    pub max_error: T,
    /// How long past `swing_time` the swing may take to reach θ₁, and past `unload_time`
    /// the idler may take to lift \[s\].
    pub timeout: T,
    /// Belt travel on its assembly, |Δ(φ − α)| from the unloading's start, that says the idler
    /// has lifted and the run moves on the edge \[rad\] (the tread-shaft encoder sees it); 0:
    /// hand over when `unload_time` is up, whatever the sensors say.
    pub lift_off: T,
    /// How far past `unload_u1` u₁ may keep ramping while the idler has not lifted.
    pub overshoot: T,
    /// Re-home the sprocket angle at the touch ([`Law::rehome`]): at its first step the law
    /// takes the two contacts' φ − α (the table's) for the tread encoder's, so that the edge
    /// controller's φ (eq 7: where on the run the edge is) holds on this edge however far the
    /// belt has rolled before (the steps after the first, issue 16).
    pub rehome: bool,
    /// Watch for the idler landing on the floor again after the hand-over, and go back to the
    /// unloading when it does ([`Reland`]; `None`: never).
    pub reland: Option<Reland<T>>,
    /// The balance phase's command eases in from the unloading's last over this long after each
    /// hand-over \[s\]: its k-th step (k = 1, 2, …) applies k h / `blend` of the edge
    /// controller's command and the rest of the unloading's (0 or NaN: at once). The edge
    /// controller's first commands on the just-anchored estimate swing the belt (u₁ 1.0 then
    /// −0.36 at seed 2's hand-over) where the unloading's was lifting it.
    pub blend: T,
}

/// The idler landing on the floor again early in the balance phase: the edge controller's
/// model is the edge alone, and on two contacts its chassis command (u₂ moving the chassis to
/// balance an assembly the floor now holds) throws the chassis back (issue 16: 14 of 17
/// modelled-sensor failures). The law reads the idler's clearance c above the floor from its
/// estimate, c ≈ ∂c/∂φ (φ̂ − φ_S) + ∂c/∂α (α̂ − α_S) about the table's two-contact pose
/// (φ_S, α_S), where c = 0 (the encoders give φ − α to a count and the filter's α̂ is good to
/// a few 0.1 mrad on the edge: c to a few 0.1 mm; within 0.3 mm of the true one through a
/// flown landing), and when c < `below` within `window` s of the
/// hand-over it goes back to [`Phase::Unload`] `settle` s before the ramp's end (θ held at θ₁
/// by the chassis encoder, u₁ ramping on to the end and on until the belt's travel from there
/// says the idler lifted again), at most
/// `retries` times; the next landing gives up ([`Abort::Relanded`]). A NaN `below` or `window`
/// watches nothing; a negative `settle` counts as 0, one longer than the ramp restarts it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reland<T: Real> {
    /// ∂c/∂φ at the two-contact pose \[m/rad\].
    pub per_phi: T,
    /// ∂c/∂α at the two-contact pose \[m/rad\].
    pub per_alpha: T,
    /// The clearance under which the idler counts as landed \[m\].
    pub below: T,
    /// How long after each hand-over the law watches \[s\].
    pub window: T,
    /// Returns to the unloading at most this many times.
    pub retries: u32,
    /// Each return re-enters the unloading's ramp this long before its end, and no lift-off
    /// counts before the end \[s\]: the robot settles on both contacts first.
    pub settle: T,
}

/// What the transfer is doing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Phase {
    /// Swinging the chassis over the edge.
    Swing,
    /// Shifting the weight from the idler to the edge.
    Unload,
    /// On the edge, the edge controller in charge.
    Balance,
    /// Gave up: u = 0.
    Safe(Abort),
}

/// Why the transfer gave up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Abort {
    /// The estimate had a NaN or infinite entry.
    NonFinite,
    /// The chassis left its reference by more than `max_error` \[rad\] (at `t` s of the phase).
    Tracking {
        /// The phase it happened in (0 swing, 1 unload).
        phase: u8,
        /// The error \[rad\].
        error: f64,
    },
    /// The swing did not reach θ₁, or the idler did not lift, within its timeout.
    Timeout {
        /// |θ̂ − θ₁| at the swing's timeout, the belt's travel at the unloading's \[rad\].
        error: f64,
    },
    /// The idler landed on the floor again after [`Reland::retries`] returns to the unloading.
    Relanded {
        /// The returns made.
        times: u32,
    },
}

/// The transfer law: the phases above around the edge controller `balance`, whose reference
/// after the hand-over is `after(τ, loop's reference)`, τ the time since the hand-over \[s\]
/// ([`loop_reference`]: the loop's, e.g. the edge perch; or a climb's path started at τ = 0).
#[derive(Clone, Copy)]
pub struct Transfer<T: Real, const N: usize, L, A> {
    table: TransferTable<T, N>,
    settings: TransferSettings<T>,
    balance: L,
    after: A,
    phase: Phase,
    /// Time in the current phase \[s\].
    tau: T,
    /// The reference of the last step.
    last: Reference<T>,
    /// The pose for the estimator, set at the hand-over until [`Law::anchor`] takes it.
    anchor: Option<State<T>>,
    /// φ − α at the unloading's start \[rad\].
    belt0: T,
    /// The phase it gave up in (meaningful once [`Phase::Safe`]).
    given_up_in: Phase,
    /// The re-homing for the loop, set at the first step until [`Law::rehome`] takes it.
    rehome: Option<T>,
    /// Returns to the unloading so far ([`Reland`]).
    relands: u32,
    /// Back in the unloading after a landing, until the ramp's end: no lift-off counts yet.
    settling: bool,
    /// The last command of the swing or the unloading (where [`TransferSettings::blend`] eases
    /// from).
    unload_u: Input<T>,
}

/// Quintic smoothstep s(σ) = 10σ³ − 15σ⁴ + 6σ⁵ and its derivative in σ, σ clamped to [0, 1].
fn quintic<T: Real>(sigma: T) -> (T, T) {
    let s = sigma.max(T::zero()).min(T::one());
    let (s2, one) = (s * s, T::one());
    (s2 * s * (T::lit(10.0) - T::lit(15.0) * s + T::lit(6.0) * s2), T::lit(30.0) * s2 * (one - s) * (one - s))
}

/// The balance phase's reference when it is the loop's.
pub fn loop_reference<T: Real>(_tau: T, reference: &Reference<T>) -> Reference<T> {
    *reference
}

impl<T: Real, const N: usize, L: Law<T>, A: FnMut(T, &Reference<T>) -> Reference<T>> Transfer<T, N, L, A> {
    /// Starts in [`Phase::Swing`].
    #[must_use]
    pub fn new(table: TransferTable<T, N>, settings: TransferSettings<T>, balance: L, after: A) -> Self {
        let mut law = Self { table, settings, balance, after, phase: Phase::Swing, tau: T::zero(), last: Reference { x: State::zeros(), u: Input::zeros() }, anchor: None, belt0: T::zero(), given_up_in: Phase::Swing, rehome: None, relands: 0, settling: false, unload_u: Input::zeros() };
        law.last = law.reference();
        law
    }

    /// The phase now.
    #[must_use]
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// The chassis reference (θ*, θ̇*) and feed-forward u* at time τ of the current phase.
    #[must_use]
    pub fn reference(&self) -> Reference<T> {
        let t = &self.table;
        let (theta0, theta1) = (t.theta[0], t.theta[N - 1]);
        let (theta, rate, u1) = match self.phase {
            Phase::Swing => {
                let (s, ds) = quintic(self.tau / self.settings.swing_time);
                let theta = theta0 + (theta1 - theta0) * s;
                (theta, (theta1 - theta0) * ds / self.settings.swing_time, t.at(theta).0)
            }
            _ => {
                let st = &self.settings;
                let v = (self.tau / st.unload_time).max(T::zero());
                let u1 = t.at(theta1).0;
                let ramp = u1 + (t.unload_u1 - u1) * v;
                let cap = if t.unload_u1 >= u1 { ramp.min(t.unload_u1 + st.overshoot) } else { ramp.max(t.unload_u1 - st.overshoot) };
                (theta1, T::zero(), if v <= T::one() { ramp } else { cap })
            }
        };
        let u2 = t.at(theta).1;
        Reference { x: State::new(t.phi, t.alpha, theta, T::zero(), T::zero(), rate), u: Input::new(u1, u2) }
    }

    /// The edge controller, the balance phase's law.
    #[must_use]
    pub fn balance(&self) -> &L {
        &self.balance
    }

    /// How many times the idler landed again and the law went back to the unloading
    /// ([`Reland`]).
    #[must_use]
    pub fn relands(&self) -> u32 {
        self.relands
    }

    /// The phase it gave up in (`Swing`, `Unload` or `Balance`), once in [`Phase::Safe`].
    #[must_use]
    pub fn given_up_in(&self) -> Option<Phase> {
        matches!(self.phase, Phase::Safe(_)).then_some(self.given_up_in)
    }

    fn give_up(&mut self, why: Abort) -> Command<T> {
        self.given_up_in = self.phase;
        self.phase = Phase::Safe(why);
        Command::safe()
    }
}

impl<T: Real, const N: usize, L: Law<T>, A: FnMut(T, &Reference<T>) -> Reference<T>> Law<T> for Transfer<T, N, L, A> {
    fn step(&mut self, estimate: &State<T>, reference: &Reference<T>) -> Command<T> {
        if matches!(self.phase, Phase::Safe(_)) {
            return Command::safe();
        }
        if !estimate.iter().all(|v| v.finite()) {
            return self.give_up(Abort::NonFinite);
        }
        let st = self.settings;
        let mut estimate = *estimate;
        // The first step (the touch) is the only one in the swing at τ = 0. There the two
        // contacts hold the belt at the table's φ − α: the law's φ from here on is the encoder's
        // less the difference (this step's estimate too).
        if st.rehome && self.phase == Phase::Swing && self.tau == T::zero() {
            let d = (estimate[0] - estimate[1]) - (self.table.phi - self.table.alpha);
            estimate[0] -= d;
            self.rehome = Some(d);
        }
        let estimate = &estimate;
        let theta1 = self.table.theta[N - 1];
        // On two contacts the assembly is held at the table's α: θ = α − (α − θ), the chassis
        // encoder's relative angle, with none of the inertial estimate's errors.
        let theta = self.table.alpha - (estimate[1] - estimate[2]);
        let belt = estimate[0] - estimate[1];
        if self.phase == Phase::Swing && self.tau >= st.swing_time {
            let error = (theta - theta1).abs();
            if error <= st.tolerance {
                self.phase = Phase::Unload;
                self.tau = T::zero();
                self.belt0 = belt;
            } else if self.tau >= st.swing_time + st.timeout {
                return self.give_up(Abort::Timeout { error: error.to_f64() });
            }
        }
        if self.phase == Phase::Unload && self.settling && self.tau >= st.unload_time {
            // Settled on two contacts again: the next lift-off's travel counts from here.
            self.settling = false;
            self.belt0 = belt;
        }
        if self.phase == Phase::Unload {
            let travel = (belt - self.belt0).abs();
            let lifted = !self.settling && if st.lift_off > T::zero() { travel >= st.lift_off } else { self.tau >= st.unload_time };
            if lifted {
                self.phase = Phase::Balance;
                self.tau = T::zero();
                if self.relands > 0 {
                    // Handed the robot again: the balance law as at the first hand-over.
                    self.balance.restart();
                }
                // The pose the two contacts held (the belt's travel since read by its encoder).
                let t = &self.table;
                self.anchor = Some(State::new(t.alpha + belt, t.alpha, theta, estimate[3] - estimate[4], T::zero(), estimate[5]));
            } else if self.tau >= st.unload_time + st.timeout {
                return self.give_up(Abort::Timeout { error: travel.to_f64() });
            }
        }
        if let (Phase::Balance, Some(g)) = (self.phase, st.reland) {
            let t = &self.table;
            let clearance = g.per_phi * (estimate[0] - t.phi) + g.per_alpha * (estimate[1] - t.alpha);
            if self.tau < g.window && clearance < g.below {
                if self.relands >= g.retries {
                    return self.give_up(Abort::Relanded { times: self.relands });
                }
                // Back on two contacts: the unloading's law from the ramp's end, the belt's
                // travel counted from here for the next lift-off.
                self.relands += 1;
                self.phase = Phase::Unload;
                self.tau = (st.unload_time - g.settle.max(T::zero())).max(T::zero());
                self.settling = true;
                // A hand-over revoked on its own step leaves no anchor.
                self.anchor = None;
            }
        }
        if self.phase == Phase::Balance {
            let r = (self.after)(self.tau, reference);
            self.last = r;
            self.tau += st.h;
            let mut c = self.balance.step(estimate, &r);
            if st.blend > T::zero() && self.tau < st.blend {
                // Eased in from the unloading's last command (both within ±1: so is the mix).
                let lambda = self.tau / st.blend;
                c.u = self.unload_u * (T::one() - lambda) + c.u * lambda;
            }
            return c;
        }
        let r = self.reference();
        self.last = r;
        let error = theta - r.x[2];
        if error.abs() > st.max_error {
            let phase = u8::from(self.phase == Phase::Unload);
            return self.give_up(Abort::Tracking { phase, error: error.to_f64() });
        }
        let feedback = Vector2::new(T::zero(), -(st.kp * error + st.kd * (estimate[5] - r.x[5])));
        let rate = r.x[5];
        let coulomb = if rate > T::zero() { st.kc } else if rate < T::zero() { -st.kc } else { T::zero() };
        let feedforward = Vector2::new(T::zero(), st.kv * rate + coulomb);
        let raw = r.u + feedforward + feedback;
        let ((u1, s1), (u2, s2)) = (saturate(raw[0]), saturate(raw[1]));
        let u = Input::new(u1, u2);
        let faults = Faults { saturated: [s1, s2], ..Faults::default() };
        self.tau += st.h;
        self.unload_u = u;
        Command { u, u_feedback: feedback, u_friction: Input::zeros(), faults }
    }

    /// Once, at the hand-over: the pose the two contacts held (α of the table, φ and θ from it
    /// and the encoders' φ − α and α − θ; α at rest, the belt's and the chassis's rates from the
    /// estimate): the estimator's model was the edge's, not the held assembly's, until now.
    fn anchor(&mut self) -> Option<State<T>> {
        self.anchor.take()
    }

    /// Once, at the touch, with [`TransferSettings::rehome`]: the tread encoder's φ − α less
    /// the two contacts' (the table's) \[rad\].
    fn rehome(&mut self) -> Option<T> {
        self.rehome.take()
    }

    /// The reference of the last step (once given up, the last one before: a fall is judged
    /// from where the law left the robot).
    fn tracking(&self, _reference: &Reference<T>) -> Reference<T> {
        self.last
    }
}
