//! The hybrid nonlinear plant (eq 12 with stiction modes, §III-G).
//!
//! State y = (q, q̇, W_in, W_fric, W_emf) ∈ R¹¹: the generalized coordinates and rates of
//! sb-model, plus three work integrals that the energy balance needs (motor input work, friction
//! loss, back-EMF loss \[J\]).
//!
//! **Contacts.** Two Coulomb contacts, each stuck or sliding: the treads on the tread assemblies
//! (relative rate φ̇ − α̇, bound μ N r of [`tread_friction_bound`]) and the chassis on the tread
//! assemblies (α̇ − θ̇, bound c). The mode ([`Mode`]) is their combination; no-slip always holds.
//! - A stuck contact carries the constraint force λ of eq (8); it **breaks away** when |λ|
//!   reaches the static bound (μ_s, c_s). It then slides in the direction the constraint was
//!   holding back: s = −sgn λ.
//! - A sliding contact feels kinetic friction −bound·s along its constraint direction (eq 3 with
//!   sgn replaced by the slip direction s, so the force is defined at the instant of release);
//!   it **sticks** when the relative rate crosses zero. Sticking is an inelastic collision: q̇ is
//!   projected onto the new mode by conserving Sᵀ M q̇ (sb-model's `impact`), and the kinetic
//!   energy lost is booked in [`Contacts::impact_loss`]. If the stuck contact could not hold
//!   (|λ| > static bound), it keeps sliding the other way instead.
//! - Both transitions are zero crossings of [`Segment`]'s event functions, located by the
//!   integrator's root finder (not by sampling).
//!
//! **Cost.** [`Segment`] evaluates the right-hand side at a step's inner stages and its end with
//! sin/cos of α and θ from those at the step's start ([`TrigAnchor`],
//! `sb_model::trig::sin_cos_near`: within 3ε·max(|v|, ½) a hop, a quarter of a full sin/cos; a
//! call's first node in full unless the cache holds it); the nodes (a call's start, each step's
//! end) go through the one-entry [`EvalCache`] the event functions share.

use core::cell::RefCell;

use nalgebra::SVector;
use sb_model::constraints::{Mode, impact};
use sb_model::friction::{tread_friction_bound, tread_friction_bound_from_sin};
use sb_model::mode_dynamics::{MassAndBias, ModelConstants, mechanical_energy, mechanical_energy_trig, mode_dynamics};
use sb_model::trig::sin_cos_near;
use sb_model::{Coords, Input, Params, Real, kinetic_energy};

use crate::integrator::{EventFunctions, Ode};

/// Dimension of the integrated state.
pub const DIM: usize = 11;
/// The integrated state (q, q̇, W_in, W_fric, W_emf).
pub type Y = SVector<f64, DIM>;

/// Split y into (q, q̇).
#[must_use]
#[inline]
pub fn split(y: &Y) -> (Coords<f64>, Coords<f64>) {
    (y.fixed_rows::<4>(0).into_owned(), y.fixed_rows::<4>(4).into_owned())
}

/// y from (q, q̇) with zero work integrals.
#[must_use]
pub fn join(q: &Coords<f64>, qd: &Coords<f64>) -> Y {
    let mut y = Y::zeros();
    y.fixed_rows_mut::<4>(0).copy_from(q);
    y.fixed_rows_mut::<4>(4).copy_from(qd);
    y
}

/// The state of the two Coulomb contacts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contacts {
    /// Current mode.
    pub mode: Mode,
    /// Slip direction of the treads (±1) while they slide.
    pub tread_slip: f64,
    /// Slip direction of the chassis joint (±1) while it slides.
    pub chassis_slip: f64,
    /// Kinetic energy lost in sticking impacts so far \[J\].
    pub impact_loss: f64,
}

impl Contacts {
    /// Both contacts stuck (the paper's start, §III-G).
    #[must_use]
    pub fn stuck() -> Self {
        Self { mode: Mode::TreadChassis, tread_slip: 0.0, chassis_slip: 0.0, impact_loss: 0.0 }
    }
}

/// One evaluation of the hybrid dynamics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Evaluation {
    /// q̈.
    pub qdd: Coords<f64>,
    /// λ₂, the tread stiction torque (0 when sliding) [N·m].
    pub tread_force: f64,
    /// λ₃, the chassis stiction torque (0 when sliding) [N·m].
    pub chassis_force: f64,
    /// Power of the motors' Σu \[W\].
    pub input_power: f64,
    /// Friction dissipation (≥ 0) \[W\].
    pub friction_loss: f64,
    /// Back-EMF dissipation (≥ 0) \[W\].
    pub emf_loss: f64,
    /// [sin α, cos α, sin θ, cos θ] the evaluation was made with.
    pub trig: [f64; 4],
}

/// The plant: parameters and the hybrid dynamics in any contact state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plant {
    params: Params<f64>,
    constants: ModelConstants<f64>,
}

impl Plant {
    /// A plant with these parameters.
    #[must_use]
    pub fn new(params: Params<f64>) -> Self {
        Self { params, constants: ModelConstants::new(&params) }
    }

    /// Robot parameters.
    #[must_use]
    pub fn params(&self) -> &Params<f64> {
        &self.params
    }

    /// Kinetic friction bound of the treads at tread angle α [N·m].
    #[must_use]
    pub fn tread_kinetic_bound(&self, alpha: f64) -> f64 {
        tread_friction_bound(&self.params, alpha, self.params.mu_k())
    }

    /// Static (breakaway) bound of the treads [N·m], with max(μ_s, μ_k)
    /// ([`sb_model::friction::tread_static_mu`]: a static coefficient below the kinetic one is
    /// ill-posed at rest and ended such runs as Zeno stick–slip).
    #[must_use]
    pub fn tread_static_bound(&self, alpha: f64) -> f64 {
        tread_friction_bound(&self.params, alpha, sb_model::friction::tread_static_mu(&self.params))
    }

    /// [`Plant::tread_static_bound`] from the sin α evaluation `e` was made with (the same to
    /// 1 ulp): what the event functions and the stick test of [`Plant::transition`] both use, so
    /// they agree to the bit.
    #[must_use]
    pub fn tread_static_bound_of(&self, e: &Evaluation) -> f64 {
        tread_friction_bound_from_sin(&self.params, e.trig[0], sb_model::friction::tread_static_mu(&self.params))
    }

    /// Static (breakaway) bound of the chassis joint [N·m]: max(c_s, c_T)
    /// ([`sb_model::friction::chassis_static_bound`]).
    #[must_use]
    pub fn chassis_static_bound(&self) -> f64 {
        sb_model::friction::chassis_static_bound(&self.params)
    }

    /// q̈, constraint forces and powers in contact state `c` with held command `u` (already
    /// saturated). `None` only for a non-finite state.
    #[must_use]
    pub fn evaluate(&self, c: &Contacts, q: &Coords<f64>, qd: &Coords<f64>, u: &Input<f64>) -> Option<Evaluation> {
        self.evaluate_with(c, q, qd, u, true)
    }

    /// [`Plant::evaluate`]; with `forces = false` the constraint forces are left at zero (the
    /// integrator's right-hand side does not need them, and they cost a quarter of a call).
    #[must_use]
    pub fn evaluate_with(
        &self,
        c: &Contacts,
        q: &Coords<f64>,
        qd: &Coords<f64>,
        u: &Input<f64>,
        forces: bool,
    ) -> Option<Evaluation> {
        let (sa, ca) = q[2].sin_cos_model();
        let (st, ct) = q[3].sin_cos_model();
        self.evaluate_trig(c, q, qd, u, forces, [sa, ca, st, ct])
    }

    /// [`Plant::evaluate_with`] with sin/cos of α and θ taken from those of a nearby `anchor`
    /// ([`sb_model::trig::sin_cos_near`]: within 3ε·max(|v|, ½) of the anchor's, whose own error
    /// carries over; the angles' own, in full, where they are not near).
    #[must_use]
    #[inline]
    pub fn evaluate_near(&self, c: &Contacts, q: &Coords<f64>, qd: &Coords<f64>, u: &Input<f64>, forces: bool, anchor: &TrigAnchor) -> Option<Evaluation> {
        let [a0, sa0, ca0, t0, st0, ct0] = anchor.0;
        let (sa, ca) = sin_cos_near(q[2], a0, sa0, ca0).unwrap_or_else(|| q[2].sin_cos_model());
        let (st, ct) = sin_cos_near(q[3], t0, st0, ct0).unwrap_or_else(|| q[3].sin_cos_model());
        self.evaluate_trig(c, q, qd, u, forces, [sa, ca, st, ct])
    }

    /// The evaluation from [sin α, cos α, sin θ, cos θ].
    #[inline]
    fn evaluate_trig(&self, c: &Contacts, q: &Coords<f64>, qd: &Coords<f64>, u: &Input<f64>, forces: bool, trig: [f64; 4]) -> Option<Evaluation> {
        let p = &self.params;
        // One sin/cos pair per angle for M, F and the friction bound (sb-model's mode_dynamics;
        // the reference projected_dynamics_from gives the same to rounding).
        let mb = MassAndBias::with_trig(&self.constants, q, qd, trig);
        // B σ u and −B Z(q̇) (eqs 4–5): B = [0 0; −1 0; 0 −1; 1 1].
        let (tau_s, tau_t) = (p.sigma_s() * u[0], p.sigma_t() * u[1]);
        let emf_s = -p.zeta_s() * (qd[3] - qd[1]);
        let emf_t = -p.zeta_t() * (qd[3] - qd[2]);
        let mut friction = [0.0; 4];
        if !c.mode.tread_stiction() {
            let f = tread_friction_bound_from_sin(p, mb.sin_alpha, p.mu_k()) * c.tread_slip;
            friction[1] = -f;
            friction[2] = f;
        }
        if !c.mode.chassis_stiction() {
            let f = p.c_t() * c.chassis_slip;
            friction[2] -= f;
            friction[3] = f;
        }
        let drive = [0.0, -tau_s, -tau_t, tau_s + tau_t];
        let emf = [0.0, -emf_s, -emf_t, emf_s + emf_t];
        let force: [f64; 4] = core::array::from_fn(|i| drive[i] + emf[i] + friction[i] - mb.bias[i]);
        let d = mode_dynamics(p, c.mode, &mb.m, &force, forces)?;
        let (qdd, tread_force, chassis_force) = (Coords::from(d.qdd), d.tread_force, d.chassis_force);
        let dot = |a: &[f64; 4]| a[0] * qd[0] + a[1] * qd[1] + a[2] * qd[2] + a[3] * qd[3];
        Some(Evaluation {
            qdd,
            tread_force,
            chassis_force,
            input_power: dot(&drive),
            friction_loss: -dot(&friction),
            emf_loss: -dot(&emf),
            trig,
        })
    }

    /// Mechanical energy T + V \[J\] (sb-model's `mechanical_energy`: ½ q̇ᵀMq̇ + V, one sin/cos
    /// pair per angle; equal to `kinetic_energy + potential_energy` to rounding).
    #[must_use]
    pub fn energy(&self, q: &Coords<f64>, qd: &Coords<f64>) -> f64 {
        mechanical_energy(&self.constants, q, qd)
    }

    /// [`Plant::energy`] with sin/cos of α and θ from the evaluation stored in `cache` when it
    /// was made at exactly these coordinates (a control instant is the last step's end, whose
    /// evaluation the cache holds), else in full.
    #[must_use]
    pub fn energy_cached(&self, cache: &EvalCache, q: &Coords<f64>, qd: &Coords<f64>) -> f64 {
        match cache.last.borrow().trig_at(q) {
            Some(trig) => mechanical_energy_trig(&self.constants, q, qd, trig),
            None => mechanical_energy(&self.constants, q, qd),
        }
    }

    /// Event functions of the contacts: [tread, chassis]. Stuck: static bound − |λ| (breakaway at
    /// 0). Sliding: s · relative rate (sticking at 0).
    #[must_use]
    pub fn contact_events(&self, c: &Contacts, q: &Coords<f64>, qd: &Coords<f64>, u: &Input<f64>) -> [f64; 2] {
        let e = if c.mode == Mode::NoSlip { None } else { self.evaluate(c, q, qd, u) };
        self.events_from(c, q, qd, e.as_ref())
    }

    /// [`Plant::contact_events`] through `cache`: the evaluation at this point is shared with the
    /// right-hand side's (the integrator's last stage and the next call's first are the points
    /// the events are read at).
    #[must_use]
    pub fn contact_events_cached(&self, cache: &EvalCache, c: &Contacts, q: &Coords<f64>, qd: &Coords<f64>, u: &Input<f64>) -> [f64; 2] {
        let e = if c.mode == Mode::NoSlip { None } else { self.evaluate_cached(cache, c, q, qd, u) };
        self.events_from(c, q, qd, e.as_ref())
    }

    /// The event functions from the evaluation `e` at (q, q̇) (`None`: no constraint force).
    fn events_from(&self, c: &Contacts, q: &Coords<f64>, qd: &Coords<f64>, e: Option<&Evaluation>) -> [f64; 2] {
        let (lt, lc) = e.map_or((0.0, 0.0), |e| (e.tread_force, e.chassis_force));
        let tread = if c.mode.tread_stiction() {
            e.map_or_else(|| self.tread_static_bound(q[2]), |e| self.tread_static_bound_of(e)) - lt.abs()
        } else {
            c.tread_slip * (qd[1] - qd[2])
        };
        let chassis = if c.mode.chassis_stiction() {
            self.chassis_static_bound() - lc.abs()
        } else {
            c.chassis_slip * (qd[2] - qd[3])
        };
        [tread, chassis]
    }

    /// [`Plant::evaluate`] (constraint forces included), or the last result stored in `cache`
    /// if it was for exactly these contacts, coordinates, rates and command (compared bit for
    /// bit: the result is the one the storing call returned, a fresh [`Plant::evaluate`]'s or,
    /// if the integrator's node made it, [`Plant::evaluate_near`]'s).
    #[must_use]
    pub fn evaluate_cached(&self, cache: &EvalCache, c: &Contacts, q: &Coords<f64>, qd: &Coords<f64>, u: &Input<f64>) -> Option<Evaluation> {
        self.evaluate_cached_near(cache, c, q, qd, u, &TrigAnchor::NONE)
    }

    /// [`Plant::evaluate_cached`] with sin/cos from `anchor` on a miss ([`Plant::evaluate_near`]):
    /// the integrator's nodes after a call's first, each a step from the one before.
    #[must_use]
    pub fn evaluate_cached_near(&self, cache: &EvalCache, c: &Contacts, q: &Coords<f64>, qd: &Coords<f64>, u: &Input<f64>, anchor: &TrigAnchor) -> Option<Evaluation> {
        let mut entry = cache.last.borrow_mut();
        if entry.holds(c, q, qd, u) {
            return entry.value;
        }
        let e = self.evaluate_near(c, q, qd, u, true, anchor);
        entry.valid = true;
        entry.mode = c.mode.index();
        entry.slips = [c.tread_slip, c.chassis_slip];
        for i in 0..4 {
            entry.state[i] = q[i];
            entry.state[4 + i] = qd[i];
        }
        entry.u = [u[0], u[1]];
        entry.value = e;
        e
    }

    /// Handles the crossing of contact event `index` (0 tread, 1 chassis) at state y: breakaway
    /// or sticking (with the inelastic impact). Returns the new contacts and y.
    #[must_use]
    pub fn transition(&self, c: &Contacts, index: usize, y: &Y, u: &Input<f64>) -> (Contacts, Y) {
        let (q, qd) = split(y);
        let tread = index == 0;
        let stuck_now = if tread { c.mode.tread_stiction() } else { c.mode.chassis_stiction() };
        let mut next = *c;
        let mut y_next = *y;
        if stuck_now {
            // Breakaway: slide the way the constraint force was holding back.
            let lambda = self.evaluate(c, &q, &qd, u).map_or(0.0, |e| if tread { e.tread_force } else { e.chassis_force });
            let slip = if lambda > 0.0 { -1.0 } else { 1.0 };
            if tread {
                next.tread_slip = slip;
                next.mode = Mode::from_stiction(false, c.mode.chassis_stiction());
            } else {
                next.chassis_slip = slip;
                next.mode = Mode::from_stiction(c.mode.tread_stiction(), false);
            }
        } else {
            // Relative rate crossed zero: stick (inelastic), unless the stuck contact cannot hold.
            let mode = if tread {
                Mode::from_stiction(true, c.mode.chassis_stiction())
            } else {
                Mode::from_stiction(c.mode.tread_stiction(), true)
            };
            let Some(qd_after) = impact(&self.params, mode, &q, &qd) else { return (next, y_next) };
            let candidate = Contacts { mode, ..*c };
            let holds = self.evaluate(&candidate, &q, &qd_after, u).is_some_and(|e| {
                if tread {
                    e.tread_force.abs() <= self.tread_static_bound_of(&e)
                } else {
                    e.chassis_force.abs() <= self.chassis_static_bound()
                }
            });
            if holds {
                next.mode = mode;
                next.impact_loss +=
                    (kinetic_energy(&self.params, &q, &qd) - kinetic_energy(&self.params, &q, &qd_after)).max(0.0);
                y_next.fixed_rows_mut::<4>(4).copy_from(&qd_after);
                if tread {
                    next.tread_slip = 0.0;
                } else {
                    next.chassis_slip = 0.0;
                }
            } else if tread {
                next.tread_slip = -c.tread_slip;
            } else {
                next.chassis_slip = -c.chassis_slip;
            }
        }
        (next, y_next)
    }

    /// Makes the contacts consistent with the state and the (new) command, before integrating:
    /// a stuck contact whose force already exceeds its bound breaks away now. Loops until stable
    /// (at most four changes). Returns the number of changes.
    /// The evaluations go through `cache`, so the first step of the integration that follows
    /// reuses the last one.
    pub fn settle(&self, c: &mut Contacts, y: &mut Y, u: &Input<f64>, cache: &EvalCache) -> usize {
        let mut changes = 0;
        while changes < 4 {
            let (q, qd) = split(y);
            let g = self.contact_events_cached(cache, c, &q, &qd, u);
            let stuck = [c.mode.tread_stiction(), c.mode.chassis_stiction()];
            let Some(i) = (0..2).find(|&i| stuck[i] && g[i] < 0.0) else { break };
            let (nc, ny) = self.transition(c, i, y, u);
            *c = nc;
            *y = ny;
            changes += 1;
        }
        changes
    }
}

/// One stored evaluation and the point it was made at.
#[derive(Clone, Copy, Debug, Default)]
struct CacheEntry {
    valid: bool,
    mode: usize,
    slips: [f64; 2],
    state: [f64; 8],
    u: [f64; 2],
    value: Option<Evaluation>,
}

impl CacheEntry {
    /// Whether the entry was made at exactly this point: bit equality (so −0 ≠ +0 and a NaN
    /// never matches; the stored result is the one the storing call returned), accumulated
    /// without branches.
    #[inline]
    fn holds(&self, c: &Contacts, q: &Coords<f64>, qd: &Coords<f64>, u: &Input<f64>) -> bool {
        let x = |a: f64, b: f64| a.to_bits() ^ b.to_bits();
        let mut d = 0;
        for i in 0..4 {
            d |= x(self.state[i], q[i]) | x(self.state[4 + i], qd[i]);
        }
        d |= x(self.u[0], u[0]) | x(self.u[1], u[1]) | x(self.slips[0], c.tread_slip) | x(self.slips[1], c.chassis_slip);
        self.valid && d == 0 && self.mode == c.mode.index()
    }

    /// The stored evaluation's [sin α, cos α, sin θ, cos θ] if it was made at exactly these
    /// coordinates (bit equality, as [`CacheEntry::holds`]; the rates, contacts and command do
    /// not enter them).
    #[inline]
    fn trig_at(&self, q: &Coords<f64>) -> Option<[f64; 4]> {
        let d = (0..4).fold(0, |d, i| d | (self.state[i].to_bits() ^ q[i].to_bits()));
        self.value.filter(|_| self.valid && d == 0).map(|e| e.trig)
    }
}

/// The plant's last evaluation and the point it was made at ([`Plant::evaluate_cached`]).
///
/// One entry is enough: the integrator reads the event functions at the end of each step, the
/// point its last stage was just evaluated at, and a control period starts where the contacts
/// are settled ([`Plant::settle`]), at the point of its first stage. Sharing those saves about
/// 3.3 of the 12 evaluations a control period made (issue 13); a hit returns what the storing
/// call computed (bit-identical to a fresh [`Plant::evaluate`] when that was one, its sin/cos from
/// an anchor when the integrator's node made it).
/// The energy at a control instant ([`Plant::energy_cached`]) takes its sin/cos from the entry
/// too.
#[derive(Clone, Debug, Default)]
pub struct EvalCache {
    last: RefCell<CacheEntry>,
}

/// The right-hand side and event functions for one segment: fixed contacts and command.
#[derive(Clone, Copy, Debug)]
pub struct Segment<'a> {
    /// The plant.
    pub plant: &'a Plant,
    /// Contacts, fixed during the segment.
    pub contacts: Contacts,
    /// Held command (ZOH), saturated.
    pub u: Input<f64>,
    /// The last evaluation, shared by the right-hand side and the event functions.
    pub cache: &'a EvalCache,
    /// The angles and their sin/cos at the last node, the stages' starting point for theirs.
    pub anchor: TrigAnchor,
}

/// [α, sin α, cos α, θ, sin θ, cos θ] at a point: what [`Plant::evaluate_near`] takes the
/// sin/cos of nearby angles from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrigAnchor([f64; 6]);

impl TrigAnchor {
    /// No anchor yet: every angle is evaluated on its own.
    pub const NONE: Self = Self([f64::NAN; 6]);

    /// The anchor at angles α, θ \[rad\], their sin/cos in full.
    #[must_use]
    pub fn at(alpha: f64, theta: f64) -> Self {
        let ((sa, ca), (st, ct)) = (alpha.sin_cos_model(), theta.sin_cos_model());
        Self([alpha, sa, ca, theta, st, ct])
    }

    /// The anchor at coordinates `q` from the evaluation `e` made there.
    #[must_use]
    #[inline]
    pub fn of(q: &Coords<f64>, e: &Evaluation) -> Self {
        let [sa, ca, st, ct] = e.trig;
        Self([q[2], sa, ca, q[3], st, ct])
    }
}

impl<'a> Segment<'a> {
    /// A segment with contacts `c` and the command `u` held.
    #[must_use]
    pub fn new(plant: &'a Plant, contacts: Contacts, u: Input<f64>, cache: &'a EvalCache) -> Self {
        Self { plant, contacts, u, cache, anchor: TrigAnchor::NONE }
    }
}

impl Segment<'_> {
    /// The state derivative from an evaluation (NaN where there is none: a non-finite state).
    #[inline]
    fn derivative(qd: &Coords<f64>, e: Option<Evaluation>) -> Y {
        let mut out = Y::repeat(f64::NAN);
        if let Some(e) = e {
            out.fixed_rows_mut::<4>(0).copy_from(qd);
            out.fixed_rows_mut::<4>(4).copy_from(&e.qdd);
            out[8] = e.input_power;
            out[9] = e.friction_loss;
            out[10] = e.emf_loss;
        }
        out
    }
}

impl Ode<DIM> for Segment<'_> {
    /// An inner stage: q̈ only, no constraint forces.
    fn rhs(&mut self, _t: f64, y: &Y) -> Y {
        let (q, qd) = split(y);
        Self::derivative(&qd, self.plant.evaluate_near(&self.contacts, &q, &qd, &self.u, false, &self.anchor))
    }

    /// A node, where the event functions are read next: the evaluation (constraint forces
    /// included) is kept in the cache for them.
    fn rhs_at_node(&mut self, _t: f64, y: &Y) -> Y {
        let (q, qd) = split(y);
        // A call's first node in full (the anchor is unset), each later one from the node a
        // step before it (a rejected step's end too). The chain continues across calls only
        // where the first node is a cache hit (the same point, contacts and command as the last
        // call's end: a command held at saturation): each hop adds at most 3ε·max(|v|, ½).
        let e = self.plant.evaluate_cached_near(self.cache, &self.contacts, &q, &qd, &self.u, &self.anchor);
        if let Some(e) = &e {
            self.anchor = TrigAnchor::of(&q, e);
        }
        Self::derivative(&qd, e)
    }
}

impl EventFunctions<DIM, 2> for Segment<'_> {
    fn values(&mut self, _t: f64, y: &Y) -> [f64; 2] {
        let (q, qd) = split(y);
        self.plant.contact_events_cached(self.cache, &self.contacts, &q, &qd, &self.u)
    }
}
