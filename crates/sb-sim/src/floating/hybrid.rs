//! The floating plant stepped in time, as [`crate::hybrid::Hybrid`] steps the edge model:
//! integrate with a held command, switching the Coulomb contacts at located events.

use sb_model::floating_base::FbCoords;
use sb_model::{Coords, Input, Params};

use super::plant::{EDGE, FB_DIM, FB_EVENTS, FbContacts, FbY, FloatingPlant, PART_EVENT, POINTS, Touch, fb_join, fb_split};
use sb_model::edge_contact::BeltPart;
use crate::hybrid::{AdvanceError, Sampler};
use crate::integrator::{Crossing, DenseOutput, EventFunctions, Integrator, Ode, Outcome, Stats, ToleranceError, Tolerances};
use crate::plant::Contacts;
use crate::trace::{EventKind, EventRecord};

/// The right-hand side and event functions for fixed contacts and command.
#[derive(Clone, Copy, Debug)]
struct FbSegment<'a> {
    plant: &'a FloatingPlant,
    contacts: FbContacts,
    u: Input<f64>,
}

impl Ode<FB_DIM> for FbSegment<'_> {
    fn rhs(&mut self, _t: f64, y: &FbY) -> FbY {
        let (z, zd) = fb_split(y);
        let mut out = FbY::repeat(f64::NAN);
        if let Some(e) = self.plant.evaluate(&self.contacts, &z, &zd, &self.u) {
            out.fixed_rows_mut::<5>(0).copy_from(&zd);
            out.fixed_rows_mut::<5>(5).copy_from(&e.zdd);
            out[10] = e.input_power;
            out[11] = e.friction_loss;
            out[12] = e.emf_loss;
        }
        out
    }
}

impl EventFunctions<FB_DIM, FB_EVENTS> for FbSegment<'_> {
    fn values(&mut self, _t: f64, y: &FbY) -> [f64; FB_EVENTS] {
        let (z, zd) = fb_split(y);
        self.plant.events(&self.contacts, &z, &zd, &self.u)
    }
}

/// The segment's events plus the encoder model's samples on a fixed time grid: the sampler sees
/// the edge model's q, its angles straight from z (w from the contact, which the encoders do not
/// read).
struct FbSampled<'s, 'p> {
    segment: FbSegment<'p>,
    dt: f64,
    sampler: &'s mut dyn Sampler,
}

impl EventFunctions<FB_DIM, FB_EVENTS> for FbSampled<'_, '_> {
    fn values(&mut self, t: f64, y: &FbY) -> [f64; FB_EVENTS] {
        self.segment.values(t, y)
    }

    fn on_step(&mut self, dense: &DenseOutput<FB_DIM>, t_from: f64, t_to: f64) {
        let mut k = (t_from / self.dt).floor() + 1.0;
        loop {
            let t = k * self.dt;
            if t > t_to {
                break;
            }
            let z: FbCoords<f64> = dense.eval_head::<5>(t);
            let (q, _) = self.segment.plant.edge_state(&z, &FbCoords::zeros());
            self.sampler.sample(t, &q);
            k += 1.0;
        }
    }
}

/// A change of a stair contact (touchdown, lift-off, slip, stick) at time `t`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TouchEvent {
    /// When \[s\].
    pub t: f64,
    /// Which contact ([`super::plant::POINTS`]).
    pub point: usize,
    /// Its state before.
    pub from: Touch,
    /// Its state after (after the settling that followed).
    pub to: Touch,
}

/// The floating plant's state, contacts and integrator at time `t`.
#[derive(Clone, Debug)]
pub struct FloatingHybrid<'a> {
    plant: &'a FloatingPlant,
    /// Contacts: the joints (mode, slip directions, impact losses) and the stair's.
    pub contacts: FbContacts,
    /// (z, ż, work integrals).
    pub y: FbY,
    /// Time \[s\].
    pub t: f64,
    integrator: Integrator,
    /// The joints' mode changes so far (as the edge model's).
    pub events: Vec<EventRecord>,
    /// A staircase's periods moved so far ([`super::Terrain::period`]): the robot's place in
    /// the first period's frame is z + `offset` (x, y) \[m\].
    pub offset: (f64, f64),
    /// When each period shift was made \[s\].
    pub shifts: Vec<f64>,
    /// The stair contacts' changes so far.
    pub touches: Vec<TouchEvent>,
    /// The part of the belt the closed edge contact was latched to at each part change or
    /// hand-over from the top face so far: when \[s\], which part (the hand-overs themselves
    /// are in `touches`).
    pub edge_parts: Vec<(f64, BeltPart)>,
    /// Time spent in NS, T, C, TC \[s\].
    pub mode_time: [f64; 4],
    /// What each stair contact carried so far while closed (read at the end of every
    /// integration segment: each control instant and each mode change).
    pub loads: [ContactLoad; POINTS],
}

/// What a closed stair contact had to carry: the unilateral contact and Coulomb friction it
/// stands for hold only while λ_n > 0 and |λ_t| ≤ μ λ_n.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactLoad {
    /// Smallest normal force λ_n \[N\] (> 0: the stair always pushed; ∞ if never closed).
    pub min_normal_force: f64,
    /// Largest friction ratio |λ_t| / λ_n [-]: the least friction coefficient that holds it.
    pub max_friction_ratio: f64,
}

/// The edge's [`ContactLoad`] (the name the closed loop's [`crate::closed_loop::Run`] reports it by).
pub type EdgeLoad = ContactLoad;

impl Default for ContactLoad {
    fn default() -> Self {
        Self { min_normal_force: f64::INFINITY, max_friction_ratio: 0.0 }
    }
}

/// The stair contacts over a run: their loads and how often they changed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StairRecord {
    /// Per contact ([`super::plant::POINTS`]).
    pub loads: [ContactLoad; POINTS],
    /// Touchdowns, lift-offs, slips and sticks.
    pub changes: usize,
    /// When each contact first closed from open \[s\] (`None`: it never did, or was closed
    /// from the start).
    pub first_touchdown: [Option<f64>; POINTS],
    /// The belt part the closed edge contact was on at the end (`None` when it is open) and
    /// the number of `FloatingHybrid::edge_parts` records: the latched part's changes at part
    /// ends and the edge re-taken from the top face (a part taken afresh at a touchdown is not
    /// counted).
    pub edge_part: (Option<BeltPart>, usize),
}

impl<'a> FloatingHybrid<'a> {
    /// Starts at t = 0 from the edge model's (q, q̇), embedded on the plant's edge, rolling on it.
    ///
    /// # Errors
    /// Invalid tolerances.
    pub fn new(plant: &'a FloatingPlant, q: &Coords<f64>, qd: &Coords<f64>, contacts: Contacts, tol: Tolerances) -> Result<Self, ToleranceError> {
        let (z, zd) = plant.floating_state(q, qd);
        Self::from_state(plant, &z, &zd, FbContacts::on_edge(contacts), tol)
    }

    /// Starts at t = 0 from (z, ż) in contact state `contacts`.
    ///
    /// # Errors
    /// Invalid tolerances.
    pub fn from_state(plant: &'a FloatingPlant, z: &FbCoords<f64>, zd: &FbCoords<f64>, contacts: FbContacts, tol: Tolerances) -> Result<Self, ToleranceError> {
        let contacts = plant.relatched(&contacts, z);
        Ok(Self {
            plant,
            contacts,
            y: fb_join(z, zd),
            t: 0.0,
            integrator: Integrator::new(tol)?,
            events: Vec::new(),
            offset: (0.0, 0.0),
            shifts: Vec::new(),
            touches: Vec::new(),
            edge_parts: Vec::new(),
            mode_time: [0.0; 4],
            loads: [ContactLoad::default(); POINTS],
        })
    }

    /// The plant.
    #[must_use]
    pub fn plant(&self) -> &'a FloatingPlant {
        self.plant
    }

    /// (z, ż) now.
    #[must_use]
    pub fn floating_state(&self) -> (FbCoords<f64>, FbCoords<f64>) {
        fb_split(&self.y)
    }

    /// Integrator counters.
    #[must_use]
    pub fn stats(&self) -> Stats {
        self.integrator.stats()
    }

    /// Integrates to `t_stop` with `u` held, as [`crate::hybrid::Hybrid::advance_sampled`]:
    /// breakaway, sticking and reversal located by the root finder, the encoder model fed on
    /// its grid when a sampler is given. Returns the number of mode events.
    ///
    /// # Errors
    /// [`AdvanceError`]: more than `max_events` events, or an integrator failure.
    pub fn advance_sampled(
        &mut self,
        u: &Input<f64>,
        t_stop: f64,
        max_events: usize,
        mut sampler: Option<(f64, &mut dyn Sampler)>,
    ) -> Result<usize, AdvanceError> {
        let plant = self.plant;
        let mut count = 0;
        let (z, zd) = fb_split(&self.y);
        if let Some((dx, dy)) = plant.period_shift(&self.contacts, &z, &zd) {
            // One period back: the face under the robot becomes the floor, the next edge this one.
            self.y[0] += dx;
            self.y[1] += dy;
            self.offset = (self.offset.0 - dx, self.offset.1 - dy);
            self.shifts.push(self.t);
            self.integrator.forget_step();
        }
        let before = self.contacts;
        if plant.settle(&mut self.contacts, &mut self.y, u) > 0 {
            if before.joints.mode != self.contacts.joints.mode {
                self.events.push(EventRecord { t: self.t, kind: EventKind::Breakaway, mode: self.contacts.joints.mode });
            }
            for point in 0..POINTS {
                if before.touch[point] != self.contacts.touch[point] {
                    self.touches.push(TouchEvent { t: self.t, point, from: before.touch[point], to: self.contacts.touch[point] });
                }
            }
            count += 1;
        }
        while self.t < t_stop {
            let mut sys = FbSegment { plant, contacts: self.contacts, u: *u };
            let mode = self.contacts.joints.mode;
            let outcome = match sampler.as_mut() {
                None => {
                    let mut ev = sys;
                    self.integrator.integrate_until(&mut sys, self.t, &self.y, t_stop, &mut ev)
                }
                Some((dt, f)) => {
                    let mut ev = FbSampled { segment: sys, dt: *dt, sampler: &mut **f };
                    self.integrator.integrate_until(&mut sys, self.t, &self.y, t_stop, &mut ev)
                }
            }
            .map_err(|error| AdvanceError::Integration { t: self.t, error })?;
            self.mode_time[mode.index()] += (outcome.t() - self.t).max(0.0);
            let (z, zd) = fb_split(outcome.y());
            if let Some(e) = plant.evaluate(&self.contacts, &z, &zd, u) {
                for (i, load) in self.loads.iter_mut().enumerate().filter(|(i, _)| self.contacts.touch[*i].closed()) {
                    let (n, t) = e.points[i];
                    load.min_normal_force = load.min_normal_force.min(n);
                    load.max_friction_ratio = load.max_friction_ratio.max(t.abs() / n.max(0.0));
                }
            }
            match outcome {
                Outcome::Reached { t, y } => {
                    self.t = t;
                    self.y = y;
                }
                // Only falling crossings switch (as the edge model's loop).
                Outcome::Event(hit) if hit.direction == Crossing::Rising => {
                    self.t = hit.t;
                    self.y = hit.y;
                }
                Outcome::Event(hit) => {
                    self.t = hit.t;
                    let before = self.contacts;
                    let (next, y) = plant.transition(&self.contacts, hit.index, &hit.y, u);
                    self.contacts = next;
                    self.y = y;
                    if hit.index < 2 {
                        let kind = EventKind::between(before.joints.mode, next.joints.mode);
                        plant.settle(&mut self.contacts, &mut self.y, u);
                        self.events.push(EventRecord { t: self.t, kind, mode: self.contacts.joints.mode });
                    } else if hit.index >= PART_EVENT {
                        // A part change or a hand-over between the edge and the top face.
                        if next.touch[EDGE].closed() && (next.edge_part != before.edge_part || !before.touch[EDGE].closed()) {
                            self.edge_parts.push((self.t, next.edge_part));
                        }
                        plant.settle(&mut self.contacts, &mut self.y, u);
                        for point in (0..POINTS).filter(|&i| before.touch[i] != self.contacts.touch[i]) {
                            self.touches.push(TouchEvent { t: self.t, point, from: before.touch[point], to: self.contacts.touch[point] });
                        }
                    } else {
                        let point = (hit.index - 2) / 2;
                        plant.settle(&mut self.contacts, &mut self.y, u);
                        self.touches.push(TouchEvent { t: self.t, point, from: before.touch[point], to: next.touch[point] });
                    }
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

impl crate::hybrid::Flown for FloatingHybrid<'_> {
    fn params(&self) -> &sb_model::Params<f64> {
        self.plant.params()
    }

    fn state(&self) -> (Coords<f64>, Coords<f64>) {
        let (z, zd) = fb_split(&self.y);
        self.plant.edge_state(&z, &zd)
    }

    fn contacts(&self) -> &Contacts {
        &self.contacts.joints
    }

    /// z's (x, y), moved to the edge's centre (of the first period, on a staircase).
    fn sprocket(&self) -> Option<[f64; 2]> {
        let e = self.plant.terrain.edge.unwrap_or((0.0, 0.0));
        Some([self.y[0] + self.offset.0 - e.0, self.y[1] + self.offset.1 - e.1])
    }

    /// q̈ in the edge model's coordinates: the angles' from z̈, ẅ the second derivative of
    /// w = −d·p along the motion, α̈ n·p + α̇² d·p + 2 α̇ n·ṗ − d·p̈.
    fn acceleration(&self, u: &Input<f64>) -> Option<Coords<f64>> {
        let (z, zd) = fb_split(&self.y);
        let e = self.plant.evaluate(&self.contacts, &z, &zd, u)?;
        let (sa, ca) = z[2].sin_cos();
        let edge = self.plant.terrain.edge.unwrap_or((0.0, 0.0));
        let (px, py) = (z[0] - edge.0, z[1] - edge.1);
        let n_p = -ca * px + sa * py;
        let d_p = sa * px + ca * py;
        let n_v = -ca * zd[0] + sa * zd[1];
        let d_a = sa * e.zdd[0] + ca * e.zdd[1];
        let w_acc = e.zdd[2] * n_p + zd[2] * zd[2] * d_p + 2.0 * zd[2] * n_v - d_a;
        Some(Coords::new(w_acc, e.zdd[3], e.zdd[2], e.zdd[4]))
    }

    /// From z̈ directly, wherever the robot is: p̈_C = p̈_S + L_C [θ̈ (cos θ, −sin θ) −
    /// θ̇² (sin θ, cos θ)] (the edge model's kinematics hold only on the edge).
    fn chassis_acceleration(&self, u: &Input<f64>) -> nalgebra::Vector2<f64> {
        let (z, zd) = fb_split(&self.y);
        let Some(e) = self.plant.evaluate(&self.contacts, &z, &zd, u) else { return nalgebra::Vector2::zeros() };
        chassis_acceleration(self.plant.params(), &z, &zd, &e.zdd)
    }

    /// T + V, V from the first period's frame on a staircase (continuous over its shifts).
    fn energy(&self) -> f64 {
        let (z, zd) = fb_split(&self.y);
        self.plant.energy(&z, &zd) + self.plant.params().m() * self.plant.params().g() * self.offset.1
    }

    fn work(&self) -> [f64; 3] {
        [self.y[10], self.y[11], self.y[12]]
    }

    fn events(&self) -> &[EventRecord] {
        &self.events
    }

    fn tread_position(&self) -> Option<f64> {
        self.contacts.touch[EDGE].closed().then(|| self.state().0[0])
    }

    fn edge_load(&self) -> Option<EdgeLoad> {
        Some(self.loads[EDGE])
    }

    fn stair(&self) -> Option<StairRecord> {
        let first_touchdown = core::array::from_fn(|i| {
            self.touches.iter().find(|e| e.point == i && e.from == Touch::Open && e.to != Touch::Open).map(|e| e.t)
        });
        let part = (self.contacts.touch[EDGE] != Touch::Open).then_some(self.contacts.edge_part);
        Some(StairRecord { loads: self.loads, changes: self.touches.len(), first_touchdown, edge_part: (part, self.edge_parts.len()) })
    }

    fn advance_sampled(&mut self, u: &Input<f64>, t_stop: f64, max_events: usize, sampler: Option<(f64, &mut dyn Sampler)>) -> Result<usize, AdvanceError> {
        FloatingHybrid::advance_sampled(self, u, t_stop, max_events, sampler)
    }

    fn finish(self) -> (Vec<EventRecord>, [f64; 4], Stats) {
        let stats = self.stats();
        (self.events, self.mode_time, stats)
    }
}

/// The chassis centre of mass's acceleration \[m/s²\] on the floating base: the sprocket axis's
/// (ẍ, ÿ) plus the chassis's rotation about it at L_C (the frame of
/// [`sb_model::kinematics::chassis_acceleration`]).
#[must_use]
pub fn chassis_acceleration(p: &Params<f64>, z: &FbCoords<f64>, zd: &FbCoords<f64>, zdd: &FbCoords<f64>) -> nalgebra::Vector2<f64> {
    let (st, ct) = z[4].sin_cos();
    let l = p.l_c();
    nalgebra::Vector2::new(zdd[0] + l * (zdd[4] * ct - zd[4] * zd[4] * st), zdd[1] + l * (-zdd[4] * st - zd[4] * zd[4] * ct))
}
