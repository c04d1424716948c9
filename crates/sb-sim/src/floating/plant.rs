//! The floating-base plant (issue 16): the bodies of [`sb_model::floating_base`] in
//! z = (x, y, α, φ, θ), touching the stair at points, with the edge model's two Coulomb contacts
//! inside the robot (treads on their assemblies, chassis on the assemblies) stuck or sliding.
//!
//! State y = (z, ż, W_in, W_fric, W_emf) ∈ R¹³: as [`crate::plant`]'s, with z for q.
//!
//! **Contacts with the stair** ([`Terrain`], [`POINTS`] of them): the tread's belt on the step
//! edge ([`sb_model::edge_contact::belt_contact`]: the lower run, the upper run or the arc
//! wrapped on either sprocket, whichever part faces the edge) and, on the floor, the drive
//! sprocket, the idler and the chassis's passive wheel ([`sb_model::floor_contact`]). While the
//! edge contact is closed its part is latched ([`FbContacts::edge_part`]) and the part's end is
//! an event (the last of [`FloatingPlant::events`]): at w = ℓ or 0 the contact passes from the
//! run onto an arc or back, with continuous rows (no impact), and the integrator steps to that
//! instant because the rate terms jump there. Open, the edge contact takes the part nearest the
//! edge at every evaluation (the capsule's gap is C¹). Each is [`Touch::Open`],
//! [`Touch::Rolling`] (no slip: its normal and tangent rows held) or [`Touch::Sliding`] (its
//! normal row held, Coulomb friction −μ s λ_n along the tangent). The wheel is free to roll: it
//! has no tangent row, Rolling means only closed.
//!
//! **Dynamics.** M(z) z̈ + h(z, ż) = Q + Wᵀλ, A z̈ = rhs, with A the held rows
//! (closed contacts' normals, rolling contacts' tangents, the stuck joints φ̇ − α̇ = 0 and
//! α̇ − θ̇ = 0) and W the directions their forces act in (a sliding contact's normal force acts
//! along J_n − μ s J_t). The rows are imposed at the acceleration level with Baumgarte terms,
//! rhs = −J̇ż − 2ω (A ż) − ω² g (the g term on normals only, ω =
//! [`ContactModel::stabilization`]); they vanish on the constraint manifold, so they change no
//! motion that keeps the constraints, and pull the integrator's drift (~rtol) back to it.
//! λ = (A M⁻¹ Wᵀ)⁻¹ (rhs − A z̈_free), z̈ = z̈_free + M⁻¹ Wᵀ λ, z̈_free = M⁻¹(Q − h); rows not
//! held get λ = 0.
//!
//! Q holds the edge model's generalized forces (eqs 2–5 on the angles: Bσu, −B Z(ż), the joints'
//! kinetic friction). On the edge embedding J, with the edge contact rolling, the edge model's
//! eq (12) is this system projected by Jᵀ: `tests/floating_edge.rs` checks that point by point
//! and over closed-loop runs.
//!
//! **Contact changes** are events (zero crossings located by the integrator), each handled by a
//! rule and followed by [`FloatingPlant::settle`]:
//! - an open contact whose gap falls to 0 **touches down**: a plastic impact (the rates are
//!   projected M-orthogonally onto the held rows, as a sticking joint's are); a contact whose
//!   normal impulse would pull lets go, one whose friction impulse leaves the cone slides;
//! - a closed contact whose normal force falls to 0 **lifts off**;
//! - a rolling contact whose friction reaches μ λ_n **slips** (s = −sgn λ_t), a sliding one
//!   whose slip rate crosses 0 **sticks** if the cone holds it (else slides the other way);
//! - the joints break away and stick as in the edge model (`crate::plant`), their sticking
//!   impacts with the stair contacts held;
//! - the closed edge contact reaching its part's end **moves onto the next part** of the belt
//!   (run ↔ arc), and a sprocket **hands over** between the top face and its arc on the edge
//!   (at the face's end, or the arc's contact at the cylinder's top), in the same state, no
//!   impact (the rows are continuous there).
//!
//! This is the event-driven scheme with the complementarity conditions checked one contact at
//! a time (the contacts change one at a time here, apart from a touchdown's impact); a
//! simultaneous change of several contacts would need the LCP over all of them.

use nalgebra::{Cholesky, Const, SMatrix, SVector};
use sb_model::Mode;
use sb_model::edge_contact::{BeltPart, belt_contact, edge_contact, edge_coordinates};
use sb_model::floating_base::{FbCoords, fb_bias, fb_kinetic_energy, fb_mass_matrix, fb_potential_energy};
use sb_model::floor_contact::{ChassisWheel, RoundPart, face_contact};
use sb_model::friction::{tread_friction_bound, tread_static_mu};
use sb_model::{Coords, Input, Params};

use crate::plant::Contacts;

/// Dimension of the floating plant's integrated state.
pub const FB_DIM: usize = 13;
/// The integrated state (z, ż, W_in, W_fric, W_emf).
pub type FbY = SVector<f64, FB_DIM>;
/// Contact points with the stair: 0 the tread's belt on the edge, 1 the drive sprocket,
/// 2 the idler and 3 the chassis wheel on the face under them (the floor or the top face).
pub const POINTS: usize = 4;
/// Index of the edge contact.
pub const EDGE: usize = 0;
/// Rows of the constraint system: a normal and a tangent per point, then the two joints.
const ROWS: usize = 2 * POINTS + 2;
/// Event functions: the two joints', two per point, the closed edge contact's part end, then
/// the end of the top face under each closed round part (drive sprocket, idler, wheel).
pub const FB_EVENTS: usize = 6 + 2 * POINTS;
/// Index of the event of the edge contact's part end ([`BeltPart::boundary`]), or, on an arc
/// with a top face ([`Terrain::top_face`]), of the arc's contact reaching the cylinder's top.
pub const PART_EVENT: usize = 2 + 2 * POINTS;
/// Index of the first of the three face-end events: round part `i` (1 to 3) closed on the top
/// face reaches its end at the edge cylinder's top (`FACE_END_EVENT + i − 1`).
pub const FACE_END_EVENT: usize = 3 + 2 * POINTS;

/// Split y into (z, ż).
#[must_use]
pub fn fb_split(y: &FbY) -> (FbCoords<f64>, FbCoords<f64>) {
    (y.fixed_rows::<5>(0).into_owned(), y.fixed_rows::<5>(5).into_owned())
}

/// y from (z, ż) with zero work integrals.
#[must_use]
pub fn fb_join(z: &FbCoords<f64>, zd: &FbCoords<f64>) -> FbY {
    let mut y = FbY::zeros();
    y.fixed_rows_mut::<5>(0).copy_from(z);
    y.fixed_rows_mut::<5>(5).copy_from(zd);
    y
}

/// An open contact this close \[m\] and closing is touching ([`FloatingPlant::settle`]).
pub const TOUCH_TOLERANCE: f64 = 1e-9;
/// Rates this small \[m/s\] count as zero when a contact's state is chosen (after a plastic
/// impact the held rows' rates are zero to rounding).
pub const REST_RATE: f64 = 1e-9;
/// Forces \[N\] and accelerations \[m/s²\] this small count as zero in the consistency checks.
const SLACK: f64 = 1e-9;
/// Relative regularization of the held rows' system. Redundant rows (a level tread's two
/// sprockets both rolling on the floor give the same tangent row) make A M⁻¹ Wᵀ singular; with
/// its diagonal scaled by 1 + δ the statically indeterminate forces share the load (MuJoCo
/// regularizes its contacts the same way), and a held row gives way by δ × its own compliance
/// × its force: at rest a gap of δ D λ / ω² ≈ 1e-14 m.
pub const REGULARIZATION: f64 = 1e-12;

/// Relative rate of a free joint with no slip direction above which it slides \[rad/s\]: a
/// real motion (the belt held between two contacts drifts by ~1e-9 rad/s with the
/// stabilization), 1e-3 rad/s.
pub const SLIP_ONSET: f64 = 1e-3;

/// How far below the top face \[m\] an open round part is taken to be inside the step (against
/// the riser, not modelled) rather than landing on the face.
pub const RISER_DEPTH: f64 = 0.01;

/// The round parts of stair contacts 1, 2, 3.
const ROUND_PARTS: [RoundPart; 3] = [RoundPart::DriveSprocket, RoundPart::Idler, RoundPart::Wheel];

/// The stair contact of the sprocket whose arc `part` is (1 the drive sprocket, 2 the idler).
fn sprocket_of_arc(part: BeltPart) -> Option<usize> {
    match part {
        BeltPart::Drive => Some(1),
        BeltPart::Idler => Some(2),
        BeltPart::LowerRun | BeltPart::UpperRun => None,
    }
}

/// The belt's arc on stair contact `i`'s sprocket (`None` for the chassis wheel).
fn arc_of_sprocket(i: usize) -> Option<BeltPart> {
    [BeltPart::Drive, BeltPart::Idler].into_iter().find(|&a| sprocket_of_arc(a) == Some(i))
}

/// Rows of the tread and chassis stiction constraints in z: φ̇ − α̇ and α̇ − θ̇.
const TREAD_ROW: [f64; 5] = [0.0, 0.0, -1.0, 1.0, 0.0];
const CHASSIS_ROW: [f64; 5] = [0.0, 0.0, 1.0, 0.0, -1.0];

/// What the stair offers to touch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Terrain {
    /// Centre of the step edge's cylinder (x, y) \[m\]; (0, 0) is the edge model's frame.
    pub edge: Option<(f64, f64)>,
    /// Height of the floor \[m\].
    pub floor: Option<f64>,
    /// The step's top face: the horizontal face tangent to the edge cylinder's top (height
    /// e_y + ρ) from the cylinder's top back (x ≤ e_x), the step being on the −x side. Its end
    /// meets the cylinder with a common tangent, so a sprocket rolls from the face onto the
    /// belt's arc on the edge (or back) with continuous rows: an event, no impact (the contact
    /// keeps its state; its Coulomb coefficient is `mu_floor` on the face, `mu_edge` on the
    /// edge). Only with an edge.
    pub top_face: bool,
    /// A staircase of identical steps (run, rise) \[m\]: the stair repeats with this edge and
    /// top face one period up and back. [`super::FloatingHybrid`] keeps the robot in this
    /// period's frame: once it stands on the top face alone past [`PERIOD_SHIFT`], it moves the
    /// robot one period (x + run, y − rise), so that the top face it stands on is this floor
    /// and the next step's edge is this edge. Only with an edge, its top face and a floor a rise
    /// below it.
    pub period: Option<(f64, f64)>,
}

/// How far past the top face's end (toward the step, −x) or above the face each round part
/// must be, the robot on the top face alone, before a staircase's plant moves it one period
/// \[m\] ([`Terrain::period`], [`FloatingPlant::period_shift`]).
pub const PERIOD_SHIFT: f64 = 0.05;

/// The normal force N of the treads' Coulomb friction, μ N r (eq 2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TreadFriction {
    /// The edge model's: N from [`sb_model::params::NormalForce`] as a function of α (the
    /// paper's m g / sin α by default), whatever the robot touches. What the floating base must
    /// use to reproduce the edge model (the default).
    #[default]
    Model,
    /// The edge's own normal force on the run, λ_n (what presses the belt on its slider bed):
    /// no tread friction when no edge presses the run (on the floor, the belt rides its
    /// sprockets). At the horizontal balance on the edge it equals the paper's m g / sin α.
    EdgeNormal,
}

/// The contact laws and the parts that are not in Table I.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactModel {
    /// The treads' friction law.
    pub tread_friction: TreadFriction,
    /// Coulomb coefficient of the tread belt on the step edge [-].
    pub mu_edge: f64,
    /// Coulomb coefficient of the tread belt on the floor [-].
    pub mu_floor: f64,
    /// The chassis's passive wheel.
    pub wheel: ChassisWheel<f64>,
    /// Baumgarte rate ω \[1/s\].
    pub stabilization: f64,
}

impl Default for ContactModel {
    /// The edge model's tread friction, rubber on wood or carpet (μ = 0.8, ours), the wheel at
    /// the chassis's far end (2 L_C of
    /// Table I = 0.244 m, radius 25 mm, ours), ω = 20/s (well inside the 10 ms control period's
    /// bandwidth and far above the drift's time scale).
    fn default() -> Self {
        Self {
            tread_friction: TreadFriction::Model,
            mu_edge: 0.8,
            mu_floor: 0.8,
            wheel: ChassisWheel { offset: 0.244, radius: 0.025 },
            stabilization: 20.0,
        }
    }
}

/// The state of one point contact with the stair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Touch {
    /// Apart (or touching without force): nothing held.
    Open,
    /// Closed without slip: normal and tangent rows held (the wheel: normal only).
    Rolling,
    /// Closed and sliding in direction s = ±1 of the tangent: normal row held, friction −μ s λ_n.
    Sliding(f64),
}

impl Touch {
    /// Whether the normal row is held.
    #[must_use]
    pub fn closed(self) -> bool {
        !matches!(self, Self::Open)
    }
}

/// The contact state of the floating plant: the joints' (as the edge model's) and the stair's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FbContacts {
    /// The two Coulomb joints inside the robot, and the impact losses so far.
    pub joints: Contacts,
    /// The stair contacts, indexed as [`POINTS`].
    pub touch: [Touch; POINTS],
    /// The belt's part that holds the edge contact while it is closed (latched; the part end
    /// is an event). Refreshed to the nearest part while the contact is open.
    pub edge_part: BeltPart,
}

impl FbContacts {
    /// The joints' and stair's contact states, the edge on the lower run.
    #[must_use]
    pub fn new(joints: Contacts, touch: [Touch; POINTS]) -> Self {
        Self { joints, touch, edge_part: BeltPart::LowerRun }
    }

    /// On the edge, rolling, nothing else touching: the edge model's situation.
    #[must_use]
    pub fn on_edge(joints: Contacts) -> Self {
        let mut touch = [Touch::Open; POINTS];
        touch[EDGE] = Touch::Rolling;
        Self::new(joints, touch)
    }
}

/// Per stair contact, the normal and tangential impulse of an impact \[N·s\].
pub type Impulses = [(f64, f64); POINTS];

/// One point contact's gap, rows and rate terms, and its friction coefficient.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointRows {
    /// Gap \[m\].
    pub gap: f64,
    /// Normal row and J̇_n ż.
    pub normal: (FbCoords<f64>, f64),
    /// Tangent row and J̇_t ż (`None`: the free wheel).
    pub tangent: Option<(FbCoords<f64>, f64)>,
    /// Coulomb coefficient [-].
    pub mu: f64,
}

/// One evaluation of the floating plant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FbEvaluation {
    /// z̈.
    pub zdd: FbCoords<f64>,
    /// Per stair contact: the normal force λ_n \[N\] (> 0 pushes) and the friction force along
    /// the tangent λ_t \[N\] (−μ s λ_n when sliding); zeros when open.
    pub points: [(f64, f64); POINTS],
    /// The edge's normal force (`points[EDGE].0`) \[N\].
    pub normal_force: f64,
    /// The edge's friction force along the run (`points[EDGE].1`) \[N\].
    pub edge_friction: f64,
    /// λ₂, the tread stiction torque (0 when sliding) \[N·m\].
    pub tread_force: f64,
    /// λ₃, the chassis stiction torque (0 when sliding) \[N·m\].
    pub chassis_force: f64,
    /// Power of the motors' Σu \[W\].
    pub input_power: f64,
    /// Friction dissipation (≥ 0): the joints' and the sliding stair contacts' \[W\].
    pub friction_loss: f64,
    /// Back-EMF dissipation (≥ 0) \[W\].
    pub emf_loss: f64,
}

/// The held rows of a contact state: A, W, rhs, and which rows are held.
struct Rows {
    held: [bool; ROWS],
    a: SMatrix<f64, ROWS, 5>,
    w: SMatrix<f64, ROWS, 5>,
    rhs: SVector<f64, ROWS>,
}

/// The floating-base plant: parameters, what it can touch, and the contact laws.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FloatingPlant {
    params: Params<f64>,
    /// What the stair offers.
    pub terrain: Terrain,
    /// Contact laws and the parts Table I does not give.
    pub model: ContactModel,
}

impl FloatingPlant {
    /// A plant on the edge at the origin (the edge model's frame), no floor.
    #[must_use]
    pub fn new(params: Params<f64>) -> Self {
        Self { params, terrain: Terrain { edge: Some((0.0, 0.0)), floor: None, top_face: false, period: None }, model: ContactModel::default() }
    }

    /// A plant over the floor at height `floor` \[m\], no edge.
    #[must_use]
    pub fn on_floor(params: Params<f64>, floor: f64) -> Self {
        Self { params, terrain: Terrain { edge: None, floor: Some(floor), top_face: false, period: None }, model: ContactModel::default() }
    }

    /// Robot parameters.
    #[must_use]
    pub fn params(&self) -> &Params<f64> {
        &self.params
    }

    fn edge_centre(&self) -> (f64, f64) {
        self.terrain.edge.unwrap_or((0.0, 0.0))
    }

    /// The edge model's contact at (z, ż): the lower run as an infinite line
    /// ([`edge_contact`]; the edge at the origin when the terrain has none).
    #[must_use]
    pub fn contact(&self, z: &FbCoords<f64>, zd: &FbCoords<f64>) -> sb_model::edge_contact::EdgeContact<f64> {
        edge_contact(&self.params, self.edge_centre(), z, zd)
    }

    /// Stair contact `i` at (z, ż), `None` when the terrain does not offer it; the edge's on the
    /// belt's part nearest it.
    #[must_use]
    pub fn point(&self, i: usize, z: &FbCoords<f64>, zd: &FbCoords<f64>) -> Option<PointRows> {
        self.point_on(i, self.terrain.edge.map(|e| BeltPart::nearest(&self.params, e, z)), false, z, zd)
    }

    /// The belt's part that holds the edge contact in contact state `c`: the latched one while
    /// the contact is closed, else the nearest.
    #[must_use]
    pub fn edge_part(&self, c: &FbContacts, z: &FbCoords<f64>) -> BeltPart {
        match self.terrain.edge {
            Some(e) if !c.touch[EDGE].closed() => BeltPart::nearest(&self.params, e, z),
            _ => c.edge_part,
        }
    }

    /// Stair contact `i` in contact state `c` (the edge's on [`FloatingPlant::edge_part`]).
    fn point_in(&self, c: &FbContacts, i: usize, z: &FbCoords<f64>, zd: &FbCoords<f64>) -> Option<PointRows> {
        self.point_on(i, (i == EDGE).then(|| self.edge_part(c, z)), c.touch[i].closed(), z, zd)
    }

    /// The top face's end (the edge cylinder's top) (x, height) \[m\], when the terrain has one.
    #[must_use]
    pub fn top_face_end(&self) -> Option<(f64, f64)> {
        let e = self.terrain.edge.filter(|_| self.terrain.top_face)?;
        Some((e.0, e.1 + self.params.rho()))
    }

    /// Whether a staircase's robot in contact state `c` at z is to be moved one period
    /// ([`Terrain::period`]): the edge contact open, every closed part on the top face, and
    /// every round part (the two sprockets, the chassis wheel) either [`PERIOD_SHIFT`] past the
    /// face's end or [`PERIOD_SHIFT`] above the face: nothing near the edge, which the next
    /// period does not have behind it. The shift it makes, (run, −rise).
    #[must_use]
    pub fn period_shift(&self, c: &FbContacts, z: &FbCoords<f64>, zd: &FbCoords<f64>) -> Option<(f64, f64)> {
        let (run, rise) = self.terrain.period?;
        let (x_end, top) = self.top_face_end()?;
        let floor_ok = self.terrain.floor.is_some_and(|f| (f - (top - rise)).abs() < 1e-12);
        if !floor_ok || c.touch[EDGE].closed() {
            return None;
        }
        let clear = ROUND_PARTS.iter().all(|&part| {
            let f = face_contact(&self.params, &self.model.wheel, part, top, z, zd);
            f.x < x_end - PERIOD_SHIFT || f.gap > PERIOD_SHIFT
        });
        let on_top = (1..POINTS).filter(|&i| c.touch[i].closed()).all(|i| self.face_height(ROUND_PARTS[i - 1], true, z, zd) == Some(top));
        (clear && on_top && (1..POINTS).any(|i| c.touch[i].closed())).then_some((run, -rise))
    }

    /// Height of the face round part `part` touches or would touch \[m\]: with a top face, an
    /// open part takes the face under its lowest point (the top face for x ≤ its end, unless the
    /// part is more than [`RISER_DEPTH`] below it, inside the step against the riser, which is
    /// not modelled: then the floor; else the floor), a closed one the face it is on (the one of
    /// the smaller |gap|: a step's stages may carry it a little past the face's end before the
    /// event). The floor alone otherwise.
    fn face_height(&self, part: RoundPart, closed: bool, z: &FbCoords<f64>, zd: &FbCoords<f64>) -> Option<f64> {
        let Some((x_end, top)) = self.top_face_end() else { return self.terrain.floor };
        let c = face_contact(&self.params, &self.model.wheel, part, 0.0, z, zd);
        match (closed, self.terrain.floor) {
            (true, Some(floor)) => Some(if (c.gap - top).abs() <= (c.gap - floor).abs() { top } else { floor }),
            (true, None) => Some(top),
            (false, floor) if c.x > x_end || (floor.is_some() && c.gap < top - RISER_DEPTH) => floor,
            (false, _) => Some(top),
        }
    }

    fn point_on(&self, i: usize, part: Option<BeltPart>, closed: bool, z: &FbCoords<f64>, zd: &FbCoords<f64>) -> Option<PointRows> {
        if i == EDGE {
            let c = belt_contact(&self.params, self.terrain.edge?, part?, z, zd);
            return Some(PointRows {
                gap: c.gap,
                normal: (c.normal, c.normal_rate),
                tangent: Some((c.tangent, c.tangent_rate)),
                mu: self.model.mu_edge,
            });
        }
        let part = ROUND_PARTS[i - 1];
        let c = face_contact(&self.params, &self.model.wheel, part, self.face_height(part, closed, z, zd)?, z, zd);
        Some(PointRows { gap: c.gap, normal: (c.normal, c.normal_rate), tangent: c.tangent, mu: self.model.mu_floor })
    }

    /// The edge model's (q, q̇) of a floating state (w measured on the edge's run).
    #[must_use]
    pub fn edge_state(&self, z: &FbCoords<f64>, zd: &FbCoords<f64>) -> (Coords<f64>, Coords<f64>) {
        edge_coordinates(&self.params, self.edge_centre(), z, zd)
    }

    /// The floating state of the edge model's (q, q̇) (the edge embedding, moved to the edge).
    #[must_use]
    pub fn floating_state(&self, q: &Coords<f64>, qd: &Coords<f64>) -> (FbCoords<f64>, FbCoords<f64>) {
        let (mut z, j, _) = sb_model::floating_base::edge_embedding(&self.params, q, qd);
        let e = self.edge_centre();
        z[0] += e.0;
        z[1] += e.1;
        (z, j * qd)
    }

    /// Mechanical energy T + V \[J\] (V zero at height 0).
    #[must_use]
    pub fn energy(&self, z: &FbCoords<f64>, zd: &FbCoords<f64>) -> f64 {
        fb_kinetic_energy(&self.params, z, zd) + fb_potential_energy(&self.params, z)
    }

    /// Static (breakaway) bound of the treads \[N·m\] at tread angle α with the edge's normal
    /// force λ_n \[N\]: the edge model's ([`crate::plant::Plant::tread_static_bound`]), or with
    /// [`TreadFriction::EdgeNormal`] μ_s r max(λ_n, 0).
    #[must_use]
    pub fn tread_static_bound(&self, alpha: f64, edge_normal: f64) -> f64 {
        match self.model.tread_friction {
            TreadFriction::Model => tread_friction_bound(&self.params, alpha, tread_static_mu(&self.params)),
            TreadFriction::EdgeNormal => tread_static_mu(&self.params) * self.params.r() * edge_normal.max(0.0),
        }
    }

    /// Static bound of the chassis joint \[N·m\].
    #[must_use]
    pub fn chassis_static_bound(&self) -> f64 {
        sb_model::friction::chassis_static_bound(&self.params)
    }

    /// The held rows of contact state `c` at (z, ż) (module docs).
    fn rows(&self, c: &FbContacts, z: &FbCoords<f64>, zd: &FbCoords<f64>) -> Rows {
        let mut r = Rows { held: [false; ROWS], a: SMatrix::zeros(), w: SMatrix::zeros(), rhs: SVector::zeros() };
        let om = self.model.stabilization;
        let put = |r: &mut Rows, k: usize, row: &FbCoords<f64>, force: &FbCoords<f64>, rhs: f64| {
            r.held[k] = true;
            for j in 0..5 {
                r.a[(k, j)] = row[j];
                r.w[(k, j)] = force[j];
            }
            r.rhs[k] = rhs;
        };
        for i in 0..POINTS {
            let touch = c.touch[i];
            if !touch.closed() {
                continue;
            }
            let Some(pt) = self.point_in(c, i, z, zd) else { continue };
            let (jn, jn_rate) = pt.normal;
            let vn = jn.dot(zd);
            let rhs_n = -jn_rate - 2.0 * om * vn - om * om * pt.gap;
            // With the EdgeNormal law the edge's normal force also drives the treads' kinetic
            // friction −μ_k r s λ_n along the tread row, so it acts along that row too.
            let mut wn = jn;
            if i == EDGE && self.model.tread_friction == TreadFriction::EdgeNormal && !c.joints.mode.tread_stiction() {
                wn -= FbCoords::from(TREAD_ROW) * (self.params.mu_k() * self.params.r() * c.joints.tread_slip);
            }
            match (touch, pt.tangent) {
                (Touch::Sliding(s), Some((jt, _))) => put(&mut r, 2 * i, &jn, &(wn - jt * (pt.mu * s)), rhs_n),
                (_, tangent) => {
                    put(&mut r, 2 * i, &jn, &wn, rhs_n);
                    if let (Touch::Rolling, Some((jt, jt_rate))) = (touch, tangent) {
                        put(&mut r, 2 * i + 1, &jt, &jt, -jt_rate - 2.0 * om * jt.dot(zd));
                    }
                }
            }
        }
        let joints = [(c.joints.mode.tread_stiction(), TREAD_ROW), (c.joints.mode.chassis_stiction(), CHASSIS_ROW)];
        for (k, (stuck, row)) in joints.into_iter().enumerate() {
            if stuck {
                let row = FbCoords::from(row);
                put(&mut r, 2 * POINTS + k, &row, &row, -2.0 * om * row.dot(zd));
            }
        }
        r
    }

    /// Solves (A M⁻¹ Wᵀ + δ D) x = b over the held rows only (x = 0 on the others), D its
    /// diagonal on the stair's rows, δ = [`REGULARIZATION`]; returns x and M⁻¹ Wᵀ x. The k held
    /// rows (4 on the edge, 2 to 7 on the floor) are gathered into a k × k system solved by
    /// Gaussian elimination with partial pivoting, so a step costs k columns of M⁻¹ and k³/3,
    /// not the whole 10-row system. `None` for a singular or non-finite system.
    fn solve_held(r: &Rows, chol: &Cholesky<f64, Const<5>>, b: &SVector<f64, ROWS>) -> Option<(SVector<f64, ROWS>, FbCoords<f64>)> {
        let mut idx = [0usize; ROWS];
        let mut k = 0;
        for (j, &held) in r.held.iter().enumerate() {
            if held {
                idx[k] = j;
                k += 1;
            }
        }
        let mut mw = [FbCoords::zeros(); ROWS];
        for jj in 0..k {
            mw[jj] = chol.solve(&r.w.row(idx[jj]).transpose());
        }
        let mut s = [[0.0f64; ROWS]; ROWS];
        let mut x = [0.0f64; ROWS];
        for ii in 0..k {
            let a = r.a.row(idx[ii]);
            for jj in 0..k {
                s[ii][jj] = a.dot(&mw[jj].transpose());
            }
            // Only the stair's rows can be redundant (the joints' two never are).
            if idx[ii] < 2 * POINTS {
                s[ii][ii] *= 1.0 + REGULARIZATION;
            }
            x[ii] = b[idx[ii]];
        }
        for col in 0..k {
            let pivot = (col..k).max_by(|&a, &b| s[a][col].abs().total_cmp(&s[b][col].abs()))?;
            if !(s[pivot][col].abs() > 0.0 && s[pivot][col].is_finite()) {
                return None;
            }
            s.swap(col, pivot);
            x.swap(col, pivot);
            let pivot_row = s[col];
            for row in col + 1..k {
                let f = s[row][col] / pivot_row[col];
                for (v, &p) in s[row][col..k].iter_mut().zip(&pivot_row[col..k]) {
                    *v -= f * p;
                }
                x[row] -= f * x[col];
            }
        }
        let mut lambda = SVector::<f64, ROWS>::zeros();
        let mut delta = FbCoords::zeros();
        for ii in (0..k).rev() {
            let mut v = x[ii];
            for c in ii + 1..k {
                v -= s[ii][c] * x[c];
            }
            x[ii] = v / s[ii][ii];
        }
        for ii in 0..k {
            lambda[idx[ii]] = x[ii];
            delta += mw[ii] * x[ii];
        }
        lambda.iter().all(|v| v.is_finite()).then_some((lambda, delta))
    }

    /// z̈, contact forces and powers in contact state `c` with held command `u`. `None` only
    /// for a non-finite state (M not positive definite, or the held rows singular).
    #[must_use]
    pub fn evaluate(&self, c: &FbContacts, z: &FbCoords<f64>, zd: &FbCoords<f64>, u: &Input<f64>) -> Option<FbEvaluation> {
        let p = &self.params;
        let m = fb_mass_matrix(p, z);
        let h = fb_bias(p, z, zd);
        // Bσu and −B Z(ż) (eqs 4–5) on (α, φ, θ) = z[2], z[3], z[4], as the edge model's
        // B = [0 0; −1 0; 0 −1; 1 1] on (w, φ, α, θ).
        let (tau_s, tau_t) = (p.sigma_s() * u[0], p.sigma_t() * u[1]);
        let emf_s = -p.zeta_s() * (zd[4] - zd[3]);
        let emf_t = -p.zeta_t() * (zd[4] - zd[2]);
        let drive = FbCoords::new(0.0, 0.0, -tau_t, -tau_s, tau_s + tau_t);
        let emf = FbCoords::new(0.0, 0.0, -emf_t, -emf_s, emf_s + emf_t);
        let mut friction = FbCoords::zeros();
        let j = &c.joints;
        if !j.mode.tread_stiction() && self.model.tread_friction == TreadFriction::Model {
            let f = tread_friction_bound(p, z[2], p.mu_k()) * j.tread_slip;
            friction[3] = -f;
            friction[2] = f;
        }
        if !j.mode.chassis_stiction() {
            let f = p.c_t() * j.chassis_slip;
            friction[2] -= f;
            friction[4] = f;
        }
        let chol = m.cholesky()?;
        let zdd_free = chol.solve(&(drive + emf + friction - h));
        let rows = self.rows(c, z, zd);
        let (lambda, delta) = Self::solve_held(&rows, &chol, &(rows.rhs - rows.a * zdd_free))?;
        let zdd = zdd_free + delta;
        if !zdd.iter().all(|v| v.is_finite()) {
            return None;
        }
        let mut points = [(0.0, 0.0); POINTS];
        let mut sliding_loss = 0.0;
        for (i, pt) in points.iter_mut().enumerate() {
            let (n, t) = (lambda[2 * i], lambda[2 * i + 1]);
            *pt = match c.touch[i] {
                Touch::Sliding(s) => {
                    let Some(rows) = self.point_in(c, i, z, zd) else { continue };
                    let ft = -rows.mu * s * n;
                    if let Some((jt, _)) = rows.tangent {
                        sliding_loss -= ft * jt.dot(zd);
                    }
                    (n, ft)
                }
                _ => (n, t),
            };
        }
        if self.model.tread_friction == TreadFriction::EdgeNormal && !j.mode.tread_stiction() && c.touch[EDGE].closed() {
            // μ_k r λ_n |φ̇ − α̇| ≥ 0 (s = the slip direction of φ̇ − α̇).
            sliding_loss += p.mu_k() * p.r() * lambda[2 * EDGE] * j.tread_slip * (zd[3] - zd[2]);
        }
        Some(FbEvaluation {
            zdd,
            points,
            normal_force: points[EDGE].0,
            edge_friction: points[EDGE].1,
            tread_force: lambda[2 * POINTS],
            chassis_force: lambda[2 * POINTS + 1],
            input_power: drive.dot(zd),
            friction_loss: -friction.dot(zd) + sliding_loss,
            emf_loss: -emf.dot(zd),
        })
    }

    /// The event functions (module docs): [tread joint, chassis joint] as
    /// [`crate::plant::Plant::contact_events`], then for each stair contact two: open,
    /// [gap + [`TOUCH_TOLERANCE`], 1];
    /// rolling, [λ_n, μ λ_n − |λ_t|]; sliding, [λ_n, s · slip rate]. A contact the terrain does
    /// not offer reads [1, 1]. Then [`PART_EVENT`]: the closed edge contact's
    /// [`BeltPart::boundary`] (on a sprocket's arc with a top face, the smaller of it and how
    /// far right of the edge's centre the sprocket's centre is); and [`FACE_END_EVENT`] + i − 1
    /// for round part i closed on the top face, its end's x less the part's contact x. Each
    /// reads 1 where it does not apply. Crossings from + to − are the events.
    #[must_use]
    pub fn events(&self, c: &FbContacts, z: &FbCoords<f64>, zd: &FbCoords<f64>, u: &Input<f64>) -> [f64; FB_EVENTS] {
        let e = self.evaluate(c, z, zd, u);
        let mut g = [1.0; FB_EVENTS];
        let j = &c.joints;
        let (lt, lc, ln) = e.map_or((0.0, 0.0, 0.0), |e| (e.tread_force, e.chassis_force, e.normal_force));
        g[0] = if j.mode.tread_stiction() { self.tread_static_bound(z[2], ln) - lt.abs() } else { j.tread_slip * (zd[3] - zd[2]) };
        g[1] = if j.mode.chassis_stiction() { self.chassis_static_bound() - lc.abs() } else { j.chassis_slip * (zd[2] - zd[4]) };
        for i in 0..POINTS {
            let Some(pt) = self.point_in(c, i, z, zd) else { continue };
            let (n, t) = e.map_or((0.0, 0.0), |e| e.points[i]);
            let (a, b) = match c.touch[i] {
                // Offset by the touch tolerance: a contact let go at a gap of −1e-14 (the
                // stabilization's rest) starts positive, so its next touchdown is a crossing.
                Touch::Open => (pt.gap + TOUCH_TOLERANCE, 1.0),
                Touch::Rolling if pt.tangent.is_some() => (n, pt.mu * n - t.abs()),
                Touch::Rolling => (n, 1.0),
                Touch::Sliding(s) => (n, pt.tangent.map_or(1.0, |(jt, _)| s * jt.dot(zd))),
            };
            g[2 + 2 * i] = a;
            g[3 + 2 * i] = b;
        }
        if let (Some(edge), true) = (self.terrain.edge, c.touch[EDGE].closed()) {
            let part_end = c.edge_part.end_distance(&self.params, edge, z);
            g[PART_EVENT] = match self.arc_over_top(c.edge_part, z) {
                Some(right_of_top) => part_end.min(right_of_top),
                None => part_end,
            };
        }
        if let Some((x_end, top)) = self.top_face_end() {
            for i in 1..POINTS {
                if c.touch[i].closed() && self.face_height(ROUND_PARTS[i - 1], true, z, zd) == Some(top) {
                    g[FACE_END_EVENT + i - 1] = x_end - face_contact(&self.params, &self.model.wheel, ROUND_PARTS[i - 1], top, z, zd).x;
                }
            }
        }
        g
    }

    /// Whether a sprocket closed on the top face (not the floor) has the edge cylinder ahead as
    /// its own arc's nearest part: it touches the cylinder's top tangentially as it nears the face's end (the
    /// edge's gap falls under [`TOUCH_TOLERANCE`] within ~12 µm of it), which is no landing: the
    /// face-end event hands it over.
    fn rolling_to_the_face_end(&self, c: &FbContacts, z: &FbCoords<f64>, zd: &FbCoords<f64>) -> bool {
        let Some(e) = self.terrain.edge.filter(|_| self.terrain.top_face) else { return false };
        let top = self.top_face_end().map(|(_, h)| h);
        let Some(i) = sprocket_of_arc(BeltPart::nearest(&self.params, e, z)) else { return false };
        c.touch[i].closed() && self.face_height(ROUND_PARTS[i - 1], true, z, zd) == top
    }

    /// `c` with a closed edge contact whose latched part's range does not hold the state (a
    /// contact state built for the lower run at a w past the run's ends) latched to the
    /// nearest part; otherwise `c`.
    #[must_use]
    pub fn relatched(&self, c: &FbContacts, z: &FbCoords<f64>) -> FbContacts {
        let mut c = *c;
        if let (Some(e), true) = (self.terrain.edge, c.touch[EDGE].closed()) {
            if c.edge_part.end_distance(&self.params, e, z) < 0.0 {
                c.edge_part = BeltPart::nearest(&self.params, e, z);
            }
        }
        c
    }

    /// For the edge contact on a sprocket's arc with a top face, how far right of the edge's
    /// centre the sprocket's centre is \[m\] (the arc's contact reaches the cylinder's top, and
    /// the sprocket the top face, where it crosses 0 from above). `None` on a run, without a
    /// top face, or with the sprocket below the edge's centre.
    fn arc_over_top(&self, part: BeltPart, z: &FbCoords<f64>) -> Option<f64> {
        let e = self.terrain.edge.filter(|_| self.terrain.top_face)?;
        let s = part.arc_offset(&self.params)?;
        let (sa, ca) = z[2].sin_cos();
        let (cx, cy) = (z[0] + s * sa, z[1] + s * ca);
        (cy > e.1).then_some(cx - e.0)
    }

    /// A plastic impact into contact state `c`: ż projected onto the held rows,
    /// ż⁺ = ż − M⁻¹Wᵀ (A M⁻¹ Wᵀ)⁻¹ A ż, and the impulses (per held row: −that multiplier).
    /// `None` for a non-finite state.
    #[must_use]
    pub fn impact(&self, c: &FbContacts, z: &FbCoords<f64>, zd: &FbCoords<f64>) -> Option<(FbCoords<f64>, Impulses)> {
        let chol = fb_mass_matrix(&self.params, z).cholesky()?;
        let rows = self.rows(c, z, zd);
        let (mu, delta) = Self::solve_held(&rows, &chol, &(rows.a * zd))?;
        let mut impulses = [(0.0, 0.0); POINTS];
        for (i, imp) in impulses.iter_mut().enumerate() {
            *imp = (-mu[2 * i], -mu[2 * i + 1]);
            if let (Touch::Sliding(s), Some(pt)) = (c.touch[i], self.point_in(c, i, z, zd)) {
                imp.1 = -pt.mu * s * imp.0;
            }
        }
        Some((zd - delta, impulses))
    }

    /// The states stair contact `i` may take at (z, ż) (first the likeliest): apart or leaving,
    /// only open; touching at rest, closed (rolling, sliding either way) or open; touching and
    /// slipping, sliding that way or open; touching and closing in (before its impact: `impact`
    /// true), closed or open.
    fn options(&self, c: &FbContacts, i: usize, z: &FbCoords<f64>, zd: &FbCoords<f64>, impact: bool) -> [Option<Touch>; 4] {
        let none = [None; 4];
        let current = c.touch[i];
        let Some(pt) = self.point_in(c, i, z, zd) else { return [Some(current), None, None, None] };
        let vn = pt.normal.0.dot(zd);
        if pt.gap > TOUCH_TOLERANCE || vn > REST_RATE || (vn < -REST_RATE && !impact) {
            return [Some(Touch::Open), None, None, None];
        }
        let Some((jt, _)) = pt.tangent else { return [Some(Touch::Rolling), Some(Touch::Open), None, None] };
        let vt = jt.dot(zd);
        if impact || vt.abs() <= REST_RATE {
            let s = if vt >= 0.0 { 1.0 } else { -1.0 };
            return [Some(Touch::Rolling), Some(Touch::Sliding(s)), Some(Touch::Sliding(-s)), Some(Touch::Open)];
        }
        let mut o = none;
        o[0] = Some(Touch::Sliding(vt.signum()));
        o[1] = Some(Touch::Open);
        o
    }

    /// Every combination of the contacts' options, `proposed` first, then in order (closed
    /// before open); `accept` picks the first it takes.
    fn first_consistent<R>(
        &self,
        base: &FbContacts,
        proposed: Option<&FbContacts>,
        options: &[[Option<Touch>; 4]; POINTS],
        mut accept: impl FnMut(&FbContacts) -> Option<R>,
    ) -> Option<(FbContacts, R)> {
        if let Some((p, r)) = proposed.and_then(|p| accept(p).map(|r| (*p, r))) {
            return Some((p, r));
        }
        let counts: [usize; POINTS] = core::array::from_fn(|i| options[i].iter().filter(|o| o.is_some()).count().max(1));
        let total: usize = counts.iter().product();
        for n in 0..total {
            let mut c = *base;
            let mut k = n;
            for i in 0..POINTS {
                if let Some(t) = options[i][k % counts[i]] {
                    c.touch[i] = t;
                }
                k /= counts[i];
            }
            if let Some(r) = accept(&c) {
                return Some((c, r));
            }
        }
        None
    }

    /// The stair contacts consistent at the acceleration level (Signorini and Coulomb as
    /// inequalities on forces and accelerations), `proposed` tried first: closed contacts push
    /// (λ_n ≥ 0), rolling ones stay in their cone, a contact starting to slide accelerates the
    /// way it slides, and a touching open one does not accelerate into the stair. `None` when no
    /// combination is (then the caller keeps what it has).
    fn resolve(&self, c: &FbContacts, proposed: Option<&FbContacts>, z: &FbCoords<f64>, zd: &FbCoords<f64>, u: &Input<f64>) -> Option<FbContacts> {
        let options: [[Option<Touch>; 4]; POINTS] = core::array::from_fn(|i| self.options(c, i, z, zd, false));
        let check = |cand: &FbContacts| -> Option<()> {
            let e = self.evaluate(cand, z, zd, u)?;
            for i in 0..POINTS {
                let Some(pt) = self.point_in(cand, i, z, zd) else { continue };
                let (n, t) = e.points[i];
                let accel = |row: &(FbCoords<f64>, f64)| row.0.dot(&e.zdd) + row.1;
                let ok = match cand.touch[i] {
                    Touch::Rolling => n >= -SLACK && pt.tangent.is_none_or(|_| t.abs() <= pt.mu * n + SLACK),
                    Touch::Sliding(s) => {
                        let starting = pt.tangent.is_some_and(|(jt, _)| jt.dot(zd).abs() <= REST_RATE);
                        n >= -SLACK && (!starting || pt.tangent.is_some_and(|row| s * accel(&row) >= -SLACK))
                    }
                    Touch::Open => pt.gap > TOUCH_TOLERANCE || pt.normal.0.dot(zd) > REST_RATE || accel(&pt.normal) >= -SLACK,
                };
                if !ok {
                    return None;
                }
            }
            Some(())
        };
        self.first_consistent(c, proposed, &options, check).map(|(c, ())| c)
    }

    /// A touchdown: the plastic impact over the contacts touching (the one that touched down,
    /// the closed ones, any other touching and closing in), each closed (rolling, or sliding in
    /// its slip direction) or let go, the first consistent combination taken: closed contacts'
    /// normal impulses push, rolling ones stay in the impulse cone, let-go ones leave (v_n⁺ ≥ 0),
    /// and the kinetic energy does not rise. Returns the contacts and rates after it (unchanged
    /// when no combination is consistent).
    fn touch_down(&self, c: &FbContacts, z: &FbCoords<f64>, zd: &FbCoords<f64>) -> (FbContacts, FbCoords<f64>) {
        let options: [[Option<Touch>; 4]; POINTS] = core::array::from_fn(|i| {
            // An impact's sliding option slides the way the contact was slipping (o[1]).
            let o = self.options(c, i, z, zd, true);
            if o[3].is_some() { [o[0], o[1], o[3], None] } else { o }
        });
        let t0 = fb_kinetic_energy(&self.params, z, zd);
        let check = |cand: &FbContacts| -> Option<FbCoords<f64>> {
            let (after, imp) = self.impact(cand, z, zd)?;
            if fb_kinetic_energy(&self.params, z, &after) > t0 * (1.0 + 1e-12) {
                return None;
            }
            for (i, &(pn, pt_)) in imp.iter().enumerate() {
                let Some(pt) = self.point_in(cand, i, z, zd) else { continue };
                let ok = match cand.touch[i] {
                    Touch::Rolling => pn >= -SLACK && pt.tangent.is_none_or(|_| pt_.abs() <= pt.mu * pn + SLACK),
                    Touch::Sliding(_) => pn >= -SLACK,
                    Touch::Open => pt.gap > TOUCH_TOLERANCE || pt.normal.0.dot(&after) >= -REST_RATE,
                };
                if !ok {
                    return None;
                }
            }
            Some(after)
        };
        match self.first_consistent(c, None, &options, check) {
            Some((mut next, after)) => {
                next.joints.impact_loss += (t0 - fb_kinetic_energy(&self.params, z, &after)).max(0.0);
                (next, after)
            }
            None => (*c, *zd),
        }
    }

    /// Handles the crossing of event `index` (see [`FloatingPlant::events`]) at state y with
    /// command `u`. Returns the new contacts and y.
    #[must_use]
    pub fn transition(&self, c: &FbContacts, index: usize, y: &FbY, u: &Input<f64>) -> (FbContacts, FbY) {
        let (z, zd) = fb_split(y);
        let c = &self.refreshed(c, &z);
        let mut next = *c;
        let mut y_next = *y;
        if index < 2 {
            return self.joint_transition(c, index, y, u);
        }
        // On an arc with a top face the event is the nearer of the arc's end and its top.
        let over_top = index == PART_EVENT
            && self.terrain.edge.is_some_and(|e| self.arc_over_top(c.edge_part, &z).is_some_and(|d| d < c.edge_part.end_distance(&self.params, e, &z)));
        if let (true, Some(i)) = (over_top, sprocket_of_arc(c.edge_part)) {
            // The arc's contact reached the cylinder's top: the sprocket goes on on the top face,
            // in the same state (its face rows are the arc's there: no impact).
            next.touch[i] = c.touch[EDGE];
            next.touch[EDGE] = Touch::Open;
            return (next, y_next);
        }
        if (FACE_END_EVENT..FACE_END_EVENT + 3).contains(&index) {
            // A round part on the top face reached its end: a sprocket goes on on the belt's arc
            // over the edge cylinder, in the same state (the arc's rows are the face's there: no
            // impact); the chassis wheel leaves the face (its roll over the edge is not modelled).
            let i = index - FACE_END_EVENT + 1;
            next.touch[i] = Touch::Open;
            if let (Some(arc), false) = (arc_of_sprocket(i), c.touch[EDGE].closed()) {
                next.touch[EDGE] = c.touch[i];
                next.edge_part = arc;
            }
            return (next, y_next);
        }
        if index == PART_EVENT {
            // The contact moves onto the next part of the belt, its rows continuous: no impact.
            if let Some(e) = self.terrain.edge {
                next.edge_part = c.edge_part.across_end(&self.params, e, &z);
            }
            return (next, y_next);
        }
        let i = (index - 2) / 2;
        let first = (index - 2).is_multiple_of(2);
        if c.touch[i] == Touch::Open {
            if first {
                let (nc, after) = self.touch_down(c, &z, &zd);
                next = nc;
                y_next.fixed_rows_mut::<5>(5).copy_from(&after);
            }
            return (next, y_next);
        }
        // Lift-off, slip or stick: the event's own next state proposed, the consistent one taken.
        let mut proposed = *c;
        proposed.touch[i] = match (c.touch[i], first) {
            (_, true) => Touch::Open,
            (Touch::Rolling, false) => {
                let t = self.evaluate(c, &z, &zd, u).map_or(0.0, |e| e.points[i].1);
                Touch::Sliding(if t > 0.0 { -1.0 } else { 1.0 })
            }
            (_, false) => Touch::Rolling,
        };
        if proposed.touch[i] == Touch::Rolling {
            // Sticking: the slip rate is 0 to the root finder's tolerance; take it out exactly.
            if let Some((after, _)) = self.impact(&proposed, &z, &zd) {
                let loss = (fb_kinetic_energy(&self.params, &z, &zd) - fb_kinetic_energy(&self.params, &z, &after)).max(0.0);
                y_next.fixed_rows_mut::<5>(5).copy_from(&after);
                proposed.joints.impact_loss += loss;
            }
        }
        let (_, zd_next) = fb_split(&y_next);
        next = self.resolve(&proposed, Some(&proposed), &z, &zd_next, u).unwrap_or(proposed);
        if next.touch[i] != Touch::Rolling && proposed.touch[i] == Touch::Rolling {
            // The stick did not hold: no impact either.
            y_next = *y;
            next.joints.impact_loss = c.joints.impact_loss;
        }
        (next, y_next)
    }

    /// `c` with the open edge contact's part refreshed to the nearest.
    fn refreshed(&self, c: &FbContacts, z: &FbCoords<f64>) -> FbContacts {
        let mut c = *c;
        c.edge_part = self.edge_part(&c, z);
        c
    }

    /// The joints' events as [`crate::plant::Plant::transition`]: breakaway, or sticking with
    /// the inelastic impact (the stair contacts held through it), or sliding the other way.
    fn joint_transition(&self, c: &FbContacts, index: usize, y: &FbY, u: &Input<f64>) -> (FbContacts, FbY) {
        let (z, zd) = fb_split(y);
        let j = &c.joints;
        let tread = index == 0;
        let stuck_now = if tread { j.mode.tread_stiction() } else { j.mode.chassis_stiction() };
        let mut next = *c;
        let mut y_next = *y;
        if stuck_now {
            let lambda = self.evaluate(c, &z, &zd, u).map_or(0.0, |e| if tread { e.tread_force } else { e.chassis_force });
            let slip = if lambda > 0.0 { -1.0 } else { 1.0 };
            if tread {
                next.joints.tread_slip = slip;
                next.joints.mode = Mode::from_stiction(false, j.mode.chassis_stiction());
            } else {
                next.joints.chassis_slip = slip;
                next.joints.mode = Mode::from_stiction(j.mode.tread_stiction(), false);
            }
            return (next, y_next);
        }
        let mode = if tread { Mode::from_stiction(true, j.mode.chassis_stiction()) } else { Mode::from_stiction(j.mode.tread_stiction(), true) };
        let mut candidate = *c;
        candidate.joints.mode = mode;
        let Some((zd_after, _)) = self.impact(&candidate, &z, &zd) else { return (next, y_next) };
        let holds = self.evaluate(&candidate, &z, &zd_after, u).is_some_and(|e| {
            if tread { e.tread_force.abs() <= self.tread_static_bound(z[2], e.normal_force) } else { e.chassis_force.abs() <= self.chassis_static_bound() }
        });
        if holds {
            next.joints.mode = mode;
            next.joints.impact_loss += (fb_kinetic_energy(&self.params, &z, &zd) - fb_kinetic_energy(&self.params, &z, &zd_after)).max(0.0);
            y_next.fixed_rows_mut::<5>(5).copy_from(&zd_after);
            if tread {
                next.joints.tread_slip = 0.0;
            } else {
                next.joints.chassis_slip = 0.0;
            }
        } else if tread {
            next.joints.tread_slip = -j.tread_slip;
        } else {
            next.joints.chassis_slip = -j.chassis_slip;
        }
        (next, y_next)
    }

    /// Makes the contacts consistent with the state and the (new) command before integrating:
    /// a free joint without a slip direction that moves takes it, a stuck joint past its bound
    /// breaks away, a closed contact that would pull opens, a
    /// rolling one past its cone slides, an open one touching ([`TOUCH_TOLERANCE`]) and
    /// closing touches down. Returns the number of changes (at most [`FB_EVENTS`]).
    pub fn settle(&self, c: &mut FbContacts, y: &mut FbY, u: &Input<f64>) -> usize {
        let mut changes = 0;
        while changes < FB_EVENTS {
            let (z, zd) = fb_split(y);
            *c = self.refreshed(c, &z);
            let g = self.events(c, &z, &zd, u);
            let joints = [c.joints.mode.tread_stiction(), c.joints.mode.chassis_stiction()];
            // A free joint with no slip direction yet (held still by the stair contacts: the
            // belt between the idler and the edge) that has started to move slides the way it
            // moves: its kinetic friction opposes the motion from here on, and its rate's
            // crossing of zero is an event again.
            let rates = [zd[3] - zd[2], zd[2] - zd[4]];
            let slips = [c.joints.tread_slip, c.joints.chassis_slip];
            if let Some(k) = (0..2).find(|&k| !joints[k] && slips[k] == 0.0 && rates[k].abs() > SLIP_ONSET) {
                let s = rates[k].signum();
                if k == 0 {
                    c.joints.tread_slip = s;
                } else {
                    c.joints.chassis_slip = s;
                }
                changes += 1;
                continue;
            }
            // The joints first, as the edge model settles them.
            if let Some(k) = (0..2).find(|&k| joints[k] && g[k] < 0.0) {
                let (nc, ny) = self.transition(c, k, y, u);
                if nc == *c && ny == *y {
                    break;
                }
                *c = nc;
                *y = ny;
                changes += 1;
                continue;
            }
            // The stair: a contact touching and closing in lands; then the consistent states.
            let landing = (0..POINTS).any(|i| {
                c.touch[i] == Touch::Open && !(i == EDGE && self.rolling_to_the_face_end(c, &z, &zd)) && self.point_in(c, i, &z, &zd).is_some_and(|pt| pt.gap <= TOUCH_TOLERANCE && pt.normal.0.dot(&zd) < -REST_RATE)
            });
            let (nc, nzd) = if landing { self.touch_down(c, &z, &zd) } else { (*c, zd) };
            let nc = self.resolve(&nc, Some(&nc), &z, &nzd, u).unwrap_or(nc);
            if nc == *c && nzd == zd {
                break;
            }
            *c = nc;
            y.fixed_rows_mut::<5>(5).copy_from(&nzd);
            changes += 1;
        }
        changes
    }
}
