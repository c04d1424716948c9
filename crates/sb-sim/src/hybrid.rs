//! The hybrid plant stepped in time: integrate with a held command, switching contact modes at
//! located events. Used by the closed loop ([`crate::closed_loop`]) and by anything that drives
//! the plant itself (the firmware stream generator, identification runs).

use sb_model::{Coords, Input};

use crate::integrator::{
    Crossing, DenseOutput, EventFunctions, IntegrationError, Integrator, Outcome, ToleranceError, Tolerances,
};
use crate::plant::{Contacts, DIM, EvalCache, Plant, Segment, Y, join, split};
use crate::trace::{EventKind, EventRecord};

/// Why [`Hybrid::advance`] stopped early.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AdvanceError {
    /// More than the allowed number of mode changes in one call.
    Chattering {
        /// When \[s\].
        t: f64,
    },
    /// The integrator failed.
    Integration {
        /// When \[s\].
        t: f64,
        /// The error.
        error: IntegrationError,
    },
}

/// The plant's continuous state, contact state and integrator, at time `t`.
#[derive(Clone, Debug)]
pub struct Hybrid<'a> {
    plant: &'a Plant,
    /// Contacts (mode, slip directions, impact losses).
    pub contacts: Contacts,
    /// (q, q̇, work integrals).
    pub y: Y,
    /// Time \[s\].
    pub t: f64,
    integrator: Integrator,
    /// Mode changes so far.
    pub events: Vec<EventRecord>,
    /// Time spent in NS, T, C, TC \[s\].
    pub mode_time: [f64; 4],
    /// The plant's last evaluation, shared by settling, the right-hand side and the events.
    cache: EvalCache,
}

impl<'a> Hybrid<'a> {
    /// Starts at t = 0 from (q, q̇) in contact state `contacts`.
    ///
    /// # Errors
    /// Invalid tolerances.
    pub fn new(plant: &'a Plant, q: &Coords<f64>, qd: &Coords<f64>, contacts: Contacts, tol: Tolerances) -> Result<Self, ToleranceError> {
        Ok(Self {
            plant,
            contacts,
            y: join(q, qd),
            t: 0.0,
            integrator: Integrator::new(tol)?,
            events: Vec::new(),
            mode_time: [0.0; 4],
            cache: EvalCache::default(),
        })
    }

    /// (q, q̇) now.
    #[must_use]
    pub fn state(&self) -> (Coords<f64>, Coords<f64>) {
        split(&self.y)
    }

    /// The plant's evaluation at the current state under command `u` (q̈, constraint forces,
    /// powers), through the evaluation cache: at the end of a period held at `u` it is the
    /// integrator's last stage, not a new evaluation. `None` for a non-finite state.
    #[must_use]
    pub fn evaluation(&self, u: &Input<f64>) -> Option<crate::plant::Evaluation> {
        let (q, qd) = split(&self.y);
        self.plant.evaluate_cached(&self.cache, &self.contacts, &q, &qd, u)
    }

    /// Integrator counters.
    #[must_use]
    pub fn stats(&self) -> crate::integrator::Stats {
        self.integrator.stats()
    }

    /// Integrates to `t_stop` with the command `u` held (zero-order hold), handling breakaway,
    /// sticking and reversal events on the way. Returns the number of mode events.
    ///
    /// # Errors
    /// [`AdvanceError`]: more than `max_events` events, or an integrator failure.
    pub fn advance(&mut self, u: &Input<f64>, t_stop: f64, max_events: usize) -> Result<usize, AdvanceError> {
        self.advance_sampled(u, t_stop, max_events, None)
    }

    /// [`Hybrid::advance`], also calling `sampler.1.sample(t, q)` at every multiple of
    /// `sampler.0` seconds in (t, t_stop], evaluated on the integrator's dense output (no
    /// restarts). In a step where [`Sampler::quiet`] holds, only the step's last grid point is
    /// sampled.
    ///
    /// # Errors
    /// As [`Hybrid::advance`].
    pub fn advance_sampled(
        &mut self,
        u: &Input<f64>,
        t_stop: f64,
        max_events: usize,
        mut sampler: Option<(f64, &mut dyn Sampler)>,
    ) -> Result<usize, AdvanceError> {
        let plant = self.plant;
        let mut count = 0;
        if plant.settle(&mut self.contacts, &mut self.y, u, &self.cache) > 0 {
            self.events.push(EventRecord { t: self.t, kind: EventKind::Breakaway, mode: self.contacts.mode });
            count += 1;
        }
        while self.t < t_stop {
            let mut sys = Segment::new(plant, self.contacts, *u, &self.cache);
            let mode = self.contacts.mode;
            let outcome = match sampler.as_mut() {
                None => {
                    let mut ev = sys;
                    self.integrator.integrate_until(&mut sys, self.t, &self.y, t_stop, &mut ev)
                }
                Some((dt, f)) => {
                    let exact = f.exact();
                    let mut ev = Sampled { segment: sys, dt: *dt, sampler: &mut **f, exact };
                    self.integrator.integrate_until(&mut sys, self.t, &self.y, t_stop, &mut ev)
                }
            }
            .map_err(|error| AdvanceError::Integration { t: self.t, error })?;
            self.mode_time[mode.index()] += (outcome.t() - self.t).max(0.0);
            match outcome {
                Outcome::Reached { t, y } => {
                    self.t = t;
                    self.y = y;
                }
                // Only falling crossings switch: a stuck contact's margin falling to 0, a sliding
                // contact's s·rate falling to 0. A rising one is roundoff at a segment start (a
                // rate of −1e-17 just after breakaway).
                Outcome::Event(hit) if hit.direction == Crossing::Rising => {
                    self.t = hit.t;
                    self.y = hit.y;
                }
                Outcome::Event(hit) => {
                    self.t = hit.t;
                    let (next, y) = plant.transition(&self.contacts, hit.index, &hit.y, u);
                    let kind = EventKind::between(mode, next.mode);
                    self.contacts = next;
                    self.y = y;
                    plant.settle(&mut self.contacts, &mut self.y, u, &self.cache);
                    self.events.push(EventRecord { t: self.t, kind, mode: self.contacts.mode });
                    self.integrator.forget_step();
                    count += 1;
                    if count > max_events {
                        return Err(AdvanceError::Chattering { t: self.t });
                    }
                }
            }
        }
        Ok(count)
    }
}

/// What [`Hybrid::advance_sampled`] feeds the true trajectory to (the encoder model).
pub trait Sampler {
    /// The configuration q at grid time t (called in time order).
    fn sample(&mut self, t: f64, q: &Coords<f64>);

    /// Whether samples anywhere in a step would be ignored except the last: true only if no
    /// sample in the step can change anything but the sampler's memory of the last one.
    /// `range(c)` gives conservative bounds [lo, hi] of c·q over the step. Default: never.
    fn quiet(&self, _range: &dyn Fn(&Coords<f64>) -> (f64, f64)) -> bool {
        false
    }

    /// Whether the sampler takes each step's interpolant whole ([`Sampler::sample_exact`])
    /// instead of grid samples. Default: no.
    fn exact(&self) -> bool {
        false
    }

    /// The part [t_from, t_to] of one integrator step, whole (for [`Sampler::exact`]; the
    /// sampler makes its own quiet test). Default: nothing.
    fn sample_exact(&mut self, _dense: &DenseOutput<DIM>, _t_from: f64, _t_to: f64) {}

    /// Samples one integrator step: [`Sampler::sample`] at the grid times `k·dt` for
    /// k = `k_first`, `k_first` + 1, … while k·dt ≤ `t_to`, with q from `dense`. One call a step,
    /// so an implementation can keep the loop inlined; the default calls `sample` at each point.
    fn sample_step(&mut self, dense: &DenseOutput<DIM>, k_first: f64, dt: f64, t_to: f64) {
        let mut k = k_first;
        loop {
            let t = k * dt;
            if t > t_to {
                break;
            }
            self.sample(t, &dense.eval_head::<4>(t));
            k += 1.0;
        }
    }
}

/// A segment's event functions plus a sampler of the trajectory on a fixed time grid.
struct Sampled<'s, 'p> {
    segment: Segment<'p>,
    dt: f64,
    sampler: &'s mut dyn Sampler,
    /// [`Sampler::exact`], asked once per call.
    exact: bool,
}

impl EventFunctions<DIM, 2> for Sampled<'_, '_> {
    fn values(&mut self, t: f64, y: &Y) -> [f64; 2] {
        self.segment.values(t, y)
    }

    fn on_step(&mut self, dense: &DenseOutput<DIM>, t_from: f64, t_to: f64) {
        if self.exact {
            self.sampler.sample_exact(dense, t_from, t_to);
            return;
        }
        // Grid points k·dt in (t_from, t_to].
        let mut k = (t_from / self.dt).floor() + 1.0;
        if k * self.dt > t_to {
            return;
        }
        if self.sampler.quiet(&|c| dense.bound(c)) {
            // Only the last grid point matters: find it as the loop below would.
            while (k + 1.0) * self.dt <= t_to {
                k += 1.0;
            }
            let t = k * self.dt;
            self.sampler.sample(t, &dense.eval_head::<4>(t));
            return;
        }
        self.sampler.sample_step(dense, k, self.dt, t_to);
    }
}

/// What the closed loop flies ([`crate::closed_loop`]): a hybrid plant seen through the edge
/// model's coordinates q = (w, φ, α, θ). The edge model ([`Hybrid`]) and the floating base on an
/// edge ([`crate::floating::FloatingHybrid`]) both are one.
pub trait Flown {
    /// Robot parameters.
    fn params(&self) -> &sb_model::Params<f64>;
    /// (q, q̇) now.
    fn state(&self) -> (Coords<f64>, Coords<f64>);
    /// The contacts now.
    fn contacts(&self) -> &Contacts;
    /// q̈ now under command `u` (`None` for a non-finite state).
    fn acceleration(&self, u: &Input<f64>) -> Option<Coords<f64>>;
    /// The chassis centre of mass's acceleration now under command `u` \[m/s²\] (where the
    /// IMU sits). Default: from q̈ by the edge model's kinematics
    /// ([`sb_model::kinematics::chassis_acceleration`]); zero for a non-finite state.
    fn chassis_acceleration(&self, u: &Input<f64>) -> nalgebra::Vector2<f64> {
        let (q, qd) = self.state();
        let qdd = self.acceleration(u).unwrap_or_else(Coords::zeros);
        sb_model::kinematics::chassis_acceleration(self.params(), &q, &qd, &qdd)
    }
    /// What the IMU model reads of the chassis now under command `u`: its acceleration
    /// ([`Flown::chassis_acceleration`]) and sin/cos θ. Default: θ's by the library.
    fn chassis_motion(&self, u: &Input<f64>) -> crate::sensors::ChassisMotion {
        let a = self.chassis_acceleration(u);
        crate::sensors::ChassisMotion::at(self.state().0[3], (a.x, a.y))
    }
    /// Mechanical energy T + V now \[J\].
    fn energy(&self) -> f64;
    /// The work integrals (W_in, W_fric, W_emf) so far \[J\].
    fn work(&self) -> [f64; 3];
    /// The mode changes so far.
    fn events(&self) -> &[EventRecord];
    /// Where along the tread run the edge touches, w \[m\], when the robot is on an edge
    /// (the fall check's "left the tread"); `None` when it is not (perched on the floor).
    /// Default: q's w.
    fn tread_position(&self) -> Option<f64> {
        Some(self.state().0[0])
    }
    /// The sprocket axis p_S \[m\] in the edge model's frame (origin at the edge's centre, Y up)
    /// for a plant that is not held to the edge (the floating base: where its state puts it,
    /// on the edge or off it). Default: `None`, p_S is [`sb_model::kinematics::pose`]'s from q.
    fn sprocket(&self) -> Option<[f64; 2]> {
        None
    }
    /// What the edge contact carried so far, for a plant whose contact has forces (the floating
    /// base). Default: `None`.
    fn edge_load(&self) -> Option<crate::floating::EdgeLoad> {
        None
    }
    /// The stair contacts' loads and changes so far, for a plant that has them (the floating
    /// base). Default: `None`.
    fn stair(&self) -> Option<crate::floating::StairRecord> {
        None
    }
    /// Integrates to `t_stop` with `u` held ([`Hybrid::advance_sampled`]).
    ///
    /// # Errors
    /// [`AdvanceError`].
    fn advance_sampled(&mut self, u: &Input<f64>, t_stop: f64, max_events: usize, sampler: Option<(f64, &mut dyn Sampler)>) -> Result<usize, AdvanceError>;
    /// The mode changes so far, the time in each mode \[s\] and the integrator's counters, taken
    /// at the end of a run.
    fn finish(self) -> (Vec<EventRecord>, [f64; 4], crate::integrator::Stats);
}

impl Flown for Hybrid<'_> {
    fn params(&self) -> &sb_model::Params<f64> {
        self.plant.params()
    }

    fn state(&self) -> (Coords<f64>, Coords<f64>) {
        Hybrid::state(self)
    }

    fn contacts(&self) -> &Contacts {
        &self.contacts
    }

    fn acceleration(&self, u: &Input<f64>) -> Option<Coords<f64>> {
        self.evaluation(u).map(|e| e.qdd)
    }

    /// From the evaluation at this instant (the cache's, the last step's end): its q̈ and the
    /// sin/cos of α and θ it was made with, so no trigonometry of its own (issue 13). Those come
    /// from the anchor chain (`sb_model::trig::sin_cos_near`), or in full on a cache miss: within a
    /// few ulp of the library's either way.
    fn chassis_motion(&self, u: &Input<f64>) -> crate::sensors::ChassisMotion {
        let (q, qd) = Hybrid::state(self);
        match self.evaluation(u) {
            Some(e) => {
                let a = sb_model::kinematics::chassis_acceleration_trig(self.params(), &q, &qd, &e.qdd, e.trig);
                crate::sensors::ChassisMotion { accel: (a.x, a.y), sin_theta: e.trig[2], cos_theta: e.trig[3] }
            }
            None => {
                let a = sb_model::kinematics::chassis_acceleration(self.params(), &q, &qd, &Coords::zeros());
                crate::sensors::ChassisMotion::at(q[3], (a.x, a.y))
            }
        }
    }

    fn energy(&self) -> f64 {
        let (q, qd) = Hybrid::state(self);
        self.plant.energy_cached(&self.cache, &q, &qd)
    }

    fn work(&self) -> [f64; 3] {
        [self.y[8], self.y[9], self.y[10]]
    }

    fn events(&self) -> &[EventRecord] {
        &self.events
    }

    fn advance_sampled(&mut self, u: &Input<f64>, t_stop: f64, max_events: usize, sampler: Option<(f64, &mut dyn Sampler)>) -> Result<usize, AdvanceError> {
        Hybrid::advance_sampled(self, u, t_stop, max_events, sampler)
    }

    fn finish(self) -> (Vec<EventRecord>, [f64; 4], crate::integrator::Stats) {
        let stats = self.stats();
        (self.events, self.mode_time, stats)
    }
}
