//! The floor → edge transfer on the floating base (issue 16): where it starts and the statics
//! that the firmware's law ([`sb_control::transfer`]) takes as a table.
//!
//! **Where.** The climb of one edge starts with the run on the edge and the far end (the idler)
//! on the lower floor ([`sb_model::Stair::start_w`]): at tread angle α, the contact at w_S(α).
//! Standing there on the idler, the centre of mass is over the idler at the floor perch's
//! θ₀ (sin θ₀ = (m ℓ − m_T L_T) sin α / (m_C L_C), [`super::floor_perch`]); balanced on the
//! edge it is over the edge contact at the edge perch's θ₁ (eq 17).
//!
//! **Statics on two contacts.** At rest with the idler and the run both rolling and the joints
//! free (the linearization's mode NS), the assembly and belt are held by four rows; z̈ = 0 fixes
//! u₂ (θ̈'s row) and leaves u₁ free: every contact force is affine in u₁. The interval of u₁ that
//! keeps both normal forces ≥ 0 and both friction forces within μ λ_n (and |u₁| ≤ 1) is found
//! from two evaluations ([`two_contact_statics`]); the table takes its middle, and the u₁ at θ₁
//! where the idler's normal force is zero.
//!
//! For Table I at α = 164° on the residential stair (the touch of a robot perched on the floor
//! at α* = 165°): θ₀ = 46.5°, θ₁ = −30.3°, and the interval is never empty along the swing
//! with μ = 0.8 on the floor and the paper's gripping edge (`examples/transfer_statics.rs`
//! prints it).
//!
//! **The treads' friction.** The transfer scenario ([`crate::transfer_scenario`]) and its
//! tests fly the plant with [`super::TreadFriction::EdgeNormal`] (the belt's friction from the edge's own normal force):
//! the paper's m g / sin α is a law for the edge pressing the run in the balance; at 164° it
//! puts 3.6 m g on the belt, where the edge presses it with ~10 N, and with it the σ_S = 8
//! robot cannot drive its belt to lift the idler (the unloading times out). The belt starts
//! free with no slip direction (held by the two contacts, its stiction torque and the contact
//! forces would be indeterminate); it takes one when it moves ([`super::plant::SLIP_ONSET`]).

use sb_control::approach::{Approach, ApproachPhase, ApproachSettings};
use sb_control::transfer::{Phase, Transfer, TransferSettings, TransferTable};
use sb_model::equilibrium::equilibrium_at_w;
use sb_model::floating_base::FbCoords;
use sb_model::{Coords, Input, Mode, Params, Stair};

use super::floor_perch::IDLER;
use super::plant::{EDGE, FbContacts, FloatingPlant, POINTS, Touch};
use crate::plant::Contacts;

/// The run rolling on the edge and the idler rolling on the floor, joints as given.
#[must_use]
pub fn two_contacts(joints: Contacts) -> FbContacts {
    let mut touch = [Touch::Open; POINTS];
    touch[EDGE] = Touch::Rolling;
    touch[IDLER] = Touch::Rolling;
    FbContacts::new(joints, touch)
}

/// The statics on two contacts at chassis angle θ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoContactStatics {
    /// u₂ holding the chassis at rest.
    pub u2: f64,
    /// The interval of u₁ keeping both contacts closed and within friction (lo > hi: none).
    pub u1_range: (f64, f64),
    /// u₁ where the idler's normal force is zero.
    pub unload_u1: f64,
}

/// Where the transfer happens: the two-contact pose at tread angle α on `stair`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransferPose {
    /// Contact position w_S(α) \[m\].
    pub w: f64,
    /// Tread angle α \[rad\].
    pub alpha: f64,
    /// Sprocket angle φ there (eq 7) \[rad\].
    pub phi: f64,
    /// The floor perch's chassis angle θ₀ \[rad\].
    pub theta_floor: f64,
    /// The edge perch's chassis angle θ₁ \[rad\] and its u*.
    pub edge: sb_model::Equilibrium<f64>,
    /// The stair.
    pub stair: Stair<f64>,
}

impl TransferPose {
    /// The pose at α on `stair` for robot `p`.
    ///
    /// # Errors
    /// No start at α (the tread does not point down), or no perch there (floor or edge).
    pub fn new(p: &Params<f64>, stair: &Stair<f64>, alpha: f64) -> Result<Self, String> {
        let w = stair.start_w(p, alpha).ok_or("the tread does not point down: no start on the lower floor")?;
        let edge = equilibrium_at_w(p, w, alpha).map_err(|e| format!("no balance on the edge at the start: {e}"))?;
        let s = (p.m() * p.tread_length() - p.m_t() * p.l_t()) * alpha.sin() / (p.m_c() * p.l_c());
        if s.is_nan() || s.abs() >= 1.0 {
            return Err(format!("no balance on the idler at alpha = {:.1} deg", alpha.to_degrees()));
        }
        Ok(Self { w, alpha, phi: edge.phi, theta_floor: s.asin(), edge, stair: *stair })
    }

    /// The pose at another α on the same stair.
    ///
    /// # Errors
    /// As [`Self::new`].
    pub fn at(&self, p: &Params<f64>, alpha: f64) -> Result<Self, String> {
        Self::new(p, &self.stair, alpha)
    }

    /// The edge model's q at chassis angle θ.
    #[must_use]
    pub fn coords(&self, theta: f64) -> Coords<f64> {
        Coords::new(self.w, self.phi, self.alpha, theta)
    }
}

/// The statics at θ of the pose (module docs). `None` if the plant cannot be evaluated there.
#[must_use]
pub fn two_contact_statics(plant: &FloatingPlant, pose: &TransferPose, theta: f64) -> Option<TwoContactStatics> {
    let (z, zd) = two_contact_state(plant, pose, theta);
    let free = Contacts { mode: Mode::NoSlip, tread_slip: 0.0, chassis_slip: 0.0, impact_loss: 0.0 };
    let c = two_contacts(free);
    let ev = |u: Input<f64>| plant.evaluate(&c, &z, &zd, &u);
    let (e0, e2) = (ev(Input::zeros())?, ev(Input::new(0.0, 1.0))?);
    let u2 = -e0.zdd[4] / (e2.zdd[4] - e0.zdd[4]);
    let (f0, f1) = (ev(Input::new(0.0, u2))?, ev(Input::new(1.0, u2))?);
    let (mut lo, mut hi) = (-1.0f64, 1.0f64);
    // Each condition g0 + g1 u₁ ≥ 0.
    let mut require = |g0: f64, g1: f64| {
        if g1 > 1e-12 {
            lo = lo.max(-g0 / g1);
        } else if g1 < -1e-12 {
            hi = hi.min(-g0 / g1);
        } else if g0 < 0.0 {
            lo = f64::INFINITY;
        }
    };
    for (i, mu) in [(EDGE, plant.model.mu_edge), (IDLER, plant.model.mu_floor)] {
        let (n0, t0) = f0.points[i];
        let (n1, t1) = (f1.points[i].0 - n0, f1.points[i].1 - t0);
        require(n0, n1);
        if mu.is_finite() {
            require(mu * n0 - t0, mu * n1 - t1);
            require(mu * n0 + t0, mu * n1 + t1);
        }
    }
    let (n0, n1) = (f0.points[IDLER].0, f1.points[IDLER].0 - f0.points[IDLER].0);
    Some(TwoContactStatics { u2, u1_range: (lo, hi), unload_u1: -n0 / n1 })
}

/// The floating state of the pose at chassis angle θ, at rest.
#[must_use]
pub fn two_contact_state(plant: &FloatingPlant, pose: &TransferPose, theta: f64) -> (FbCoords<f64>, FbCoords<f64>) {
    plant.floating_state(&pose.coords(theta), &Coords::zeros())
}

/// The table of the swing from θ₀ to θ₁ at `N` angles.
///
/// # Errors
/// A θ where no u₁ keeps both contacts within friction, or a static command beyond ±1.
pub fn transfer_table<const N: usize>(plant: &FloatingPlant, pose: &TransferPose) -> Result<TransferTable<f64, N>, String> {
    let (theta0, theta1) = (pose.theta_floor, pose.edge.theta);
    let mut table = TransferTable { theta: [0.0; N], u1: [0.0; N], u2: [0.0; N], unload_u1: 0.0, alpha: pose.alpha, phi: pose.phi };
    for i in 0..N {
        let theta = theta0 + (theta1 - theta0) * i as f64 / (N - 1) as f64;
        let s = two_contact_statics(plant, pose, theta).ok_or("the floating plant cannot be evaluated on two contacts")?;
        let (lo, hi) = s.u1_range;
        if lo > hi || s.u2.abs() > 1.0 {
            return Err(format!(
                "no static squeeze at theta = {:.1} deg: u1 would need [{lo:.3}, {hi:.3}], u2 {:.3}",
                theta.to_degrees(),
                s.u2
            ));
        }
        table.theta[i] = theta;
        table.u1[i] = 0.5 * (lo + hi);
        table.u2[i] = s.u2;
        if i + 1 == N {
            table.unload_u1 = s.unload_u1;
        }
    }
    Ok(table)
}

/// Belt travel on its assembly that says the idler has lifted \[rad\]: 0.02 rad of the
/// sprocket, 16 counts of the 5000-CPR tread-shaft encoder, r × 0.02 m up the edge.
pub const LIFT_OFF: f64 = 0.02;

/// The transfer law's settings for robot `p`: the swing and unloading times, and a PD on the
/// chassis with natural frequency `omega` \[rad/s\], critically damped, on the chassis's inertia
/// about its joint with the assembly held (J_C + m_C L_C² + J_TM), with the back-EMF and the
/// joint's Coulomb friction fed forward.
#[must_use]
pub fn transfer_settings(p: &Params<f64>, swing_time: f64, unload_time: f64, omega: f64) -> TransferSettings<f64> {
    let inertia = p.j_c() + p.m_c() * p.l_c() * p.l_c() + p.j_tm();
    TransferSettings {
        h: sb_control::design::SAMPLE_TIME,
        swing_time,
        unload_time,
        kp: inertia * omega * omega / p.sigma_t(),
        kd: 2.0 * inertia * omega / p.sigma_t(),
        kv: p.zeta_t() / p.sigma_t(),
        kc: p.c_t() / p.sigma_t(),
        tolerance: 0.05,
        max_error: 0.3,
        timeout: 2.0,
        lift_off: LIFT_OFF,
        overshoot: 0.1,
        rehome: false,
        reland: None,
        blend: 0.0,
    }
}

/// Points of the swing's table.
pub const TABLE_POINTS: usize = 16;

/// Designs of the climb's gain schedule after the hand-over.
pub const GAIN_POINTS: usize = 17;

/// What the edge controller flies after the hand-over: first a lift of `lift` metres up the edge
/// at the perch's α in `lift_time` s (the perch at w_S(α) is where the idler just touches the
/// floor; the edge balance there wanders ±2.5 mm in w with the modelled sensors), then the
/// lifted perch held (`path` `None`) or, `settle` s later, a climb along `path` (from the
/// lifted perch) in `move_time` s ([`sb_control::Path::reference`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AfterHandover {
    /// How far up the edge the perch moves first \[m\] (0: none).
    pub lift: f64,
    /// Duration of the lift \[s\].
    pub lift_time: f64,
    /// Hold at the lifted perch before the path \[s\].
    pub settle: f64,
    /// The climb's path, from the lifted perch.
    pub path: Option<sb_control::Path<f64>>,
    /// Duration of the move along the path \[s\].
    pub move_time: f64,
    /// The edge controller's friction compensator (a_S, b_S, a_T, b_T) of eq (20).
    pub compensator: (f64, f64, f64, f64),
}

/// The balance preset's compensator (eq 20): no tread-assembly term.
const BALANCE_COMPENSATOR: (f64, f64, f64, f64) = (0.06, 0.04, 0.0, 0.04);

impl AfterHandover {
    /// Hold the edge perch where the transfer left it.
    pub const HOLD: Self = Self { lift: 0.0, lift_time: 1.0, settle: 0.0, path: None, move_time: 1.0, compensator: BALANCE_COMPENSATOR };
    /// Lift 2 cm up the edge in 2 s and hold there: what holds with the modelled sensors (the
    /// idler 19 mm clear of the floor at α = 164°).
    pub const LIFTED: Self = Self { lift: 0.02, lift_time: 2.0, settle: 0.0, path: None, move_time: 1.0, compensator: BALANCE_COMPENSATOR };
}

/// What a transfer flight keeps: the trace (all of it, or the latest instant when a log
/// streams it), the sink every instant goes to, the Foxglove scene, a progress callback.
pub struct Recording<'a> {
    /// Trace retention.
    pub retention: crate::trace::Retention,
    /// Where each instant is streamed (an MCAP log), if anywhere.
    pub sink: Option<&'a mut dyn crate::trace::StepSink>,
    /// The scene the log's Foxglove channels draw.
    pub scene: Option<crate::scene::Scene>,
    /// Called with the fraction done every control step, if given.
    pub progress: Option<&'a mut dyn FnMut(f64)>,
}

impl Recording<'_> {
    /// The whole trace in memory, nothing else.
    #[must_use]
    pub fn memory() -> Recording<'static> {
        Recording { retention: crate::trace::Retention::All, sink: None, scene: None, progress: None }
    }
}

/// Flies the transfer on `plant` (its floor the stair's lower floor, its edge at the origin)
/// from the two-contact pose at rest, the chassis at the floor perch's θ₀, for `duration` s
/// with `sensing` (modelled: the Kalman filter of the edge model, scheduled at five points like
/// the scenarios', or the paper's chain): the transfer law around the edge controller (the
/// paper's design path, a [`GAIN_POINTS`]-point gain schedule along `after`'s path, or the
/// design at the lifted perch; `after`'s friction compensator). Returns the run and the law's
/// phase at the end.
///
/// # Errors
/// No table (a θ without a static squeeze), no design along the path, invalid settings.
pub fn fly_transfer(
    plant: &FloatingPlant,
    pose: &TransferPose,
    settings: TransferSettings<f64>,
    after: AfterHandover,
    duration: f64,
    sensing: crate::closed_loop::Sensing,
    record: Recording<'_>,
) -> Result<(crate::closed_loop::Run, Phase), String> {
    let (mut law, perch, mut observer) = transfer_law(plant, pose, settings, after, sensing)?;
    let (z0, zd0) = two_contact_state(plant, pose, pose.theta_floor);
    // The belt free on its assembly (the two contacts hold it; in stiction its torque and the
    // contacts' forces would be indeterminate), the chassis in stiction at rest.
    let joints = Contacts {
        mode: Mode::Chassis,
        tread_slip: 0.0,
        chassis_slip: 0.0,
        impact_loss: 0.0,
    };
    let run = fly(
        plant,
        &z0,
        &zd0,
        two_contacts(joints),
        &mut law,
        observer.as_mut().map(|o| o as _),
        perch,
        duration,
        sensing,
        record,
    )?;
    Ok((run, law.phase()))
}

/// The approach before the transfer: where it starts and how it drives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ApproachStart {
    /// How far back from the touch the robot starts, perched at rest on the floor \[m\].
    pub back: f64,
    /// Driving speed along the floor \[m/s\] (reached in 1 s).
    pub speed: f64,
    /// The touch test and timeout ([`sb_control::approach`]).
    pub settings: ApproachSettings<f64>,
}

impl ApproachStart {
    /// 2 cm back, 1 cm/s, the touch when the sprocket's rate stays below a fifth of the
    /// commanded one for 5 steps behind the drive (while it is above 0.1 rad/s), armed after
    /// 0.2 s at the pace, 10 s timeout. With the modelled sensors a fifth and 5 steps hold 14 of
    /// seeds 1–20 where a third and 3 hold 6 (`examples/approach_rates.rs`, 3 cm back): the floor
    /// perch's speed dips to a third of a 1 cm/s pace without a touch, a held robot's estimate
    /// stays under 0.03 rad/s.
    pub const DEFAULT: Self = Self {
        back: 0.02,
        speed: 0.01,
        settings: ApproachSettings { h: 0.01, min_rate: 0.1, ratio: 0.2, confirm: 5, arm: 20, timeout: 10.0, min_push: 0.0 },
    };
}

/// Members of the approach's transfer family ([`sb_control::nearest`]): 41, α of the touch
/// ± 20 × [`FAMILY_STEP`].
pub const FAMILY: usize = 41;

/// Spacing of the family's α \[rad\]: 0.05°.
pub const FAMILY_STEP: f64 = 0.05 * core::f64::consts::PI / 180.0;

/// What an approach flight ended with: the run, the approach's phase, the transfer's phase and
/// when the touch was declared \[s\].
pub type ApproachFlight = (crate::closed_loop::Run, ApproachPhase, Phase, Option<f64>);

/// [`fly_transfer`] from further back: perched on the floor on the idler at the transfer's α,
/// `start.back` m short of the touch, the floor perch's design ([`super::floor_perch`]) drives
/// toward the step at `start.speed` until the run touches the edge, detected from the sensors
/// ([`sb_control::approach`]); then the transfer from its start, and `after`.
///
/// # Errors
/// As [`fly_transfer`]; no balance on the idler at the transfer's α; a non-positive `back` or
/// `speed`.
#[allow(clippy::too_many_arguments)]
pub fn fly_approach(
    plant: &FloatingPlant,
    pose: &TransferPose,
    start: ApproachStart,
    settings: TransferSettings<f64>,
    after: AfterHandover,
    duration: f64,
    sensing: crate::closed_loop::Sensing,
    record: Recording<'_>,
) -> Result<ApproachFlight, String> {
    use sb_control::Reference;
    if !(start.back.is_finite() && start.back > 0.0 && start.speed.is_finite() && start.speed > 0.0)
    {
        return Err(format!(
            "the approach needs a positive distance and speed, got {} m at {} m/s",
            start.back, start.speed
        ));
    }
    let p = *plant.params();
    // The transfer designed at the touch's α and at its neighbours (`sb_control::nearest`): the
    // floor perch's estimate of α at the hand-over picks one. The middle one is the touch's own
    // (its loop reference and Kalman filter are the flight's).
    let (mut perch, mut observer) = (Reference::from(pose.edge), None);
    let transfer = transfer_family(&p, pose, |at, own| {
        if own {
            let (law, r, o) = transfer_law(plant, at, settings, after, sensing)?;
            (perch, observer) = (r, o);
            Ok(law)
        } else {
            Ok(transfer_law(plant, at, settings, after, crate::closed_loop::Sensing::Ideal)?.0)
        }
    })?;
    let (z0, zd0, floor, drive) = approach_start(plant, pose, start)?;
    let floor_law = floor_controller(&floor)?;
    let mut law = Approach::new(
        floor_law,
        transfer,
        drive,
        ApproachSettings {
            h: settings.h,
            ..start.settings
        },
    );
    // With the Kalman filter: the floor perch's own on the floor, the edge model's from the
    // hand-over on (`sb_control::estimator`).
    let mut estimators = match observer.take() {
        Some(edge) => Some(sb_control::PerSupport::new(
            edge,
            floor_observer(&floor, settings.h)?,
            sb_control::Support::Floor,
        )),
        None => None,
    };
    let contacts = super::floor_perch::perched_contacts(Contacts::stuck());
    let run = fly(
        plant,
        &z0,
        &zd0,
        contacts,
        &mut law,
        estimators.as_mut().map(|o| o as _),
        perch,
        duration,
        sensing,
        record,
    )?;
    Ok((run, law.phase(), law.next().active().phase(), law.handed_at()))
}

/// The approach's transfer family ([`sb_control::nearest`]): `make` at the touch's pose (its
/// second argument `true`: the touch's own, whose loop reference and filter a flight takes) and
/// at [`FAMILY`] − 1 neighbours [`FAMILY_STEP`] apart in α, keyed by α (the floor perch's
/// estimate of α at the hand-over picks one).
///
/// # Errors
/// `make`'s, or a neighbour without a pose.
pub fn transfer_family<L: sb_control::Law<f64>>(
    p: &Params<f64>,
    pose: &TransferPose,
    mut make: impl FnMut(&TransferPose, bool) -> Result<L, String>,
) -> Result<sb_control::nearest::Nearest<f64, L, FAMILY>, String> {
    let mut keys = [0.0; FAMILY];
    let mut laws = Vec::with_capacity(FAMILY);
    for (k, key) in keys.iter_mut().enumerate() {
        if k == FAMILY / 2 {
            *key = pose.alpha;
            laws.push(make(pose, true)?);
        } else {
            *key = pose.alpha + (k as f64 - (FAMILY / 2) as f64) * FAMILY_STEP;
            laws.push(make(&pose.at(p, *key)?, false)?);
        }
    }
    let laws: [L; FAMILY] = laws.try_into().map_err(|_| "transfer family size".to_string())?;
    Ok(sb_control::nearest::Nearest::new(laws, keys, 1, FAMILY / 2))
}

/// Where an approach starts and what it drives: the touch pose (the two-contact state at the
/// floor perch's θ₀) rolled back along the floor by `start.back` (x and φ together, the idler
/// rolling), the floor perch on the idler at the pose's α, and the drive's reference φ*(τ) (the
/// rate eased in over 1 s by a smoothstep, then held at `start.speed`), τ since the start \[s\].
///
/// # Errors
/// No balance on the idler at the pose's α.
#[allow(clippy::type_complexity)]
pub fn approach_start(
    plant: &FloatingPlant,
    pose: &TransferPose,
    start: ApproachStart,
) -> Result<(FbCoords<f64>, FbCoords<f64>, super::floor_perch::FloorPerch, impl FnMut(f64) -> sb_control::Reference<f64> + Copy + use<>), String> {
    let p = *plant.params();
    let floor = super::floor_perch::FloorPerch::new(*plant, pose.alpha)?;
    let (z_touch, zd0) = two_contact_state(plant, pose, pose.theta_floor);
    let toward = -z_touch[0].signum();
    let mut z0 = z_touch;
    z0[0] -= toward * start.back;
    z0[3] -= toward * start.back / p.r();
    let (phi0, rate, ramp) = (z0[3], toward * start.speed / p.r(), 1.0);
    let eq = floor.equilibrium;
    let drive = move |tau: f64| {
        let (phi, phid) = eased_in(tau, phi0, rate, ramp);
        let mut r = sb_control::Reference::from(eq);
        r.x[0] = phi;
        r.x[3] = phid;
        r
    };
    Ok((z0, zd0, floor, drive))
}

/// The distance φ − φ₀ a rate eased in from 0 to `rate` by a smoothstep over `len` has covered
/// σ of the way in \[rad\].
fn eased_distance(sigma: f64, rate: f64, len: f64) -> f64 {
    rate * len * (sigma * sigma * sigma - 0.5 * sigma * sigma * sigma * sigma)
}

/// (φ, φ̇) at τ of a drive from φ₀ whose rate eases in from 0 to `rate` by a smoothstep over
/// `ramp` s, then holds.
fn eased_in(tau: f64, phi0: f64, rate: f64, ramp: f64) -> (f64, f64) {
    let sigma = (tau / ramp).clamp(0.0, 1.0);
    if tau < ramp { (phi0 + eased_distance(sigma, rate, ramp), rate * sigma * sigma * (3.0 - 2.0 * sigma)) } else { (phi0 + rate * (tau - 0.5 * ramp), rate) }
}

/// The approach of a step after the first ([`super::steps`]): the robot already perched on the
/// idler on the floor (the last step's top face) with the estimate `x` = (φ̂, α̂, θ̂, …), the
/// floor perch at the pose's α, and the drive's reference from where the estimate is, `back`
/// m short of the touch. φ* from φ̂: a drive of `back` − [`ApproachStart::DEFAULT`]'s distance
/// at `speed` (eased in and out over 1 s each), a hold of [`SETTLE_TIME`], then
/// [`approach_start`]'s drive (eased in over 1 s, then `speed`) on to the touch: the robot
/// arrives as the first step's does, from rest 2 cm back (driving at a steady pace it leans
/// ~1° in θ against the tread friction and the back-EMF, and the transfer started from that
/// tips in the swing). α* and θ* go from α̂, θ̂ to the perch's along a smoothstep over
/// [`BLEND_TIME`] (the last step's face perch is at 164°, the touch's at 162°).
///
/// # Errors
/// No balance on the idler at the pose's α.
#[allow(clippy::type_complexity)]
pub fn approach_from(
    plant: &FloatingPlant,
    pose: &TransferPose,
    x: &sb_model::State<f64>,
    back: f64,
    speed: f64,
) -> Result<(super::floor_perch::FloorPerch, impl FnMut(f64) -> sb_control::Reference<f64> + Copy + use<>), String> {
    let p = *plant.params();
    let floor = super::floor_perch::FloorPerch::new(*plant, pose.alpha)?;
    let (z_touch, _) = two_contact_state(plant, pose, pose.theta_floor);
    let toward = -z_touch[0].signum();
    let (phi0, alpha0, theta0, rate, ramp) = (x[0], x[1], x[2], toward * speed / p.r(), 1.0_f64);
    // The first drive's length in φ and its end (eased in and out: ω (T₁ − 1) = Φ₁).
    let far = (back - ApproachStart::DEFAULT.back).max(0.0);
    let phi1 = toward * far / p.r();
    // The first drive's ease in and out, each r1 ≤ 1 s: under 1 cm it never reaches the pace.
    let r1 = ramp.min(far / speed);
    let t1 = if far > 0.0 { phi1 / rate + r1 } else { 0.0 };
    let t2 = t1 + if far > 0.0 { SETTLE_TIME } else { 0.0 };
    let eq = floor.equilibrium;
    let drive = move |tau: f64| {
        let (phi, phid) = if tau < t1 - r1 {
            // Eased in over r1, then the pace (the ease out mirrors the ease in).
            eased_in(tau, phi0, rate, r1)
        } else if tau < t1 {
            let s = (t1 - tau) / r1;
            (phi0 + phi1 - eased_distance(s, rate, r1), rate * s * s * (3.0 - 2.0 * s))
        } else if tau < t2 {
            (phi0 + phi1, 0.0)
        } else {
            eased_in(tau - t2, phi0 + phi1, rate, ramp)
        };
        let b = (tau / BLEND_TIME).clamp(0.0, 1.0);
        let (s, ds) = (b * b * (3.0 - 2.0 * b), if tau < BLEND_TIME { 6.0 * b * (1.0 - b) / BLEND_TIME } else { 0.0 });
        let mut r = sb_control::Reference::from(eq);
        r.x[0] = phi;
        r.x[3] = phid;
        r.x[1] = alpha0 + (eq.alpha - alpha0) * s;
        r.x[4] = (eq.alpha - alpha0) * ds;
        r.x[2] = theta0 + (eq.theta - theta0) * s;
        r.x[5] = (eq.theta - theta0) * ds;
        r
    };
    Ok((floor, drive))
}

/// How long [`approach_from`] holds the robot still before its last 2 cm \[s\].
pub const SETTLE_TIME: f64 = 3.0;

/// How long [`approach_from`] takes α* and θ* from the estimate to the floor perch's \[s\].
pub const BLEND_TIME: f64 = 6.0;

/// Where the idler's axis is at the touch, x \[m\] in the edge's frame: the pose's (the
/// two-contact state at the floor perch's θ₀).
#[must_use]
pub fn touch_idler_x(plant: &FloatingPlant, pose: &TransferPose) -> f64 {
    let (z, _) = two_contact_state(plant, pose, pose.theta_floor);
    z[0] + plant.params().tread_length() * z[2].sin()
}

/// R_C's scale in the floor perch's design for the approach: 3. With the paper's weights
/// (scale 1) the floor law and the modelled sensors chatter at half the control rate (the
/// sprocket's rate steps ±0.4 rad/s, RMS step-to-step change 0.22–0.54 rad/s from 0.5 s to the
/// touch, seeds 1–5); at 3 it is 0.07–0.11, at 10 0.03–0.05 but the start lags the drive by
/// ~0.5 s (`examples/approach_rates.rs`, 2026-12-15). On the floor u₁ moves the sprocket 3×
/// harder than on the edge (B's φ̈ row −907 against −288 rad/s² at 164°).
pub const FLOOR_R_SCALE: f64 = 3.0;

/// The approach's law on the floor perch: the paper's design path at it (R_C × [`FLOOR_R_SCALE`])
/// with eq (20)'s compensator less its sprocket term: no edge presses the belt
/// ([`super::TreadFriction::EdgeNormal`]), and a_S / sin α at 164° (a slope of 5.4 in ũ₁) makes
/// the sprocket loop chatter at half the control rate (±0.35 in u₁ from step to step).
///
/// # Errors
/// No design at the perch.
pub fn floor_controller(
    floor: &super::floor_perch::FloorPerch,
) -> Result<sb_control::Controller<f64, 1>, String> {
    use sb_control::{
        Controller, ControllerSettings, DesignSettings, FrictionCompensator, GainSchedule,
    };
    let design = floor
        .design(&DesignSettings {
            r_scale: FLOOR_R_SCALE,
            ..DesignSettings::default()
        })
        .map_err(|e| e.to_string())?;
    let (_, b_s, a_t, b_t) = BALANCE_COMPENSATOR;
    let compensator = FrictionCompensator::new(0.0, b_s, a_t, b_t).map_err(|e| e.to_string())?;
    Ok(Controller::new(
        GainSchedule::constant(design.k_paper()),
        ControllerSettings {
            friction: compensator,
            ..ControllerSettings::default()
        },
    ))
}

/// The floor perch's Kalman filter ([`super::floor_perch::FloorPerch::observer_design`], the
/// default noise levels) at sample time `h` \[s\].
///
/// # Errors
/// No filter at the perch.
pub fn floor_observer(
    floor: &super::floor_perch::FloorPerch,
    h: f64,
) -> Result<sb_control::Observer<f64, 1>, String> {
    let d = floor
        .observer_design(h, &sb_control::ObserverSettings::default())
        .map_err(|e| format!("the floor perch's observer: {e}"))?;
    Ok(sb_control::Observer::new(
        sb_control::ObserverSchedule::constant(&d, floor.plant.params().g()),
    ))
}

/// The closed loop of a transfer flight from (z, ż) on `contacts`.
#[allow(clippy::too_many_arguments)]
fn fly(
    plant: &FloatingPlant,
    z0: &FbCoords<f64>,
    zd0: &FbCoords<f64>,
    contacts: super::plant::FbContacts,
    law: &mut dyn sb_control::Law<f64>,
    observer: Option<&mut dyn sb_control::Estimator<f64>>,
    perch: sb_control::Reference<f64>,
    duration: f64,
    sensing: crate::closed_loop::Sensing,
    record: Recording<'_>,
) -> Result<crate::closed_loop::Run, String> {
    let loop_settings = crate::closed_loop::LoopSettings { duration, sensing, retention: record.retention, scene: record.scene, ..Default::default() };
    let h = super::FloatingHybrid::from_state(plant, z0, zd0, contacts, loop_settings.tolerances).map_err(|e| e.to_string())?;
    let mut quiet = |_: f64| {};
    let progress = match record.progress {
        Some(p) => p,
        None => &mut quiet,
    };
    crate::closed_loop::run_flown(
        h,
        law,
        observer,
        &mut |_| Ok(perch),
        &loop_settings,
        progress,
        record.sink,
    )
    .map_err(|e| e.to_string())
}

/// The transfer law of a flight (the table, the edge controller and what follows the hand-over),
/// the loop's reference (the edge perch) and the Kalman filter when `sensing` asks for it.
#[allow(clippy::type_complexity)]
fn transfer_law(
    plant: &FloatingPlant,
    pose: &TransferPose,
    settings: TransferSettings<f64>,
    after: AfterHandover,
    sensing: crate::closed_loop::Sensing,
) -> Result<
    (
        Transfer<f64, TABLE_POINTS, sb_control::Controller<f64, GAIN_POINTS>, impl FnMut(f64, &sb_control::Reference<f64>) -> sb_control::Reference<f64> + use<>>,
        sb_control::Reference<f64>,
        Option<sb_control::Observer<f64, 5>>,
    ),
    String,
> {
    use sb_control::schedule::{NormRule, PAPER_POINTS, schedule};
    use sb_control::{Controller, ControllerSettings, DesignSettings, FrictionCompensator, GainSchedule, Reference};
    let p = *plant.params();
    let table = transfer_table::<TABLE_POINTS>(plant, pose)?;
    let design_settings = DesignSettings::default();
    let lifted = equilibrium_at_w(&p, pose.w + after.lift, pose.alpha).map_err(|e| format!("no perch {} m up the edge: {e}", after.lift))?;
    let lift = if after.lift > 0.0 {
        Some(sb_control::Path::from_climb(&sb_control::Climb::between(&p, pose.alpha, pose.w, pose.w + after.lift, 8).map_err(|e| e.to_string())?))
    } else {
        None
    };
    // Along the path, or the design at the lifted perch when the edge controller holds it.
    let (gains, perch_design) = match after.path {
        Some(path) => (schedule::<f64, GAIN_POINTS>(&p, &path, &design_settings, NormRule::None).map_err(|e| e.to_string())?.0, None),
        None => {
            let d = sb_control::design(&p, &lifted, &design_settings).map_err(|e| e.to_string())?;
            (GainSchedule::constant(d.k_paper()), Some(d))
        }
    };
    let (a_s, b_s, a_t, b_t) = after.compensator;
    let compensator = FrictionCompensator::new(a_s, b_s, a_t, b_t).map_err(|e| e.to_string())?;
    let edge = Controller::new(gains, ControllerSettings { friction: compensator, ..ControllerSettings::default() });
    let perch = Reference::from(pose.edge);
    let held = Reference::from(lifted);
    let next = move |tau: f64, r: &Reference<f64>| {
        let mut tau = tau;
        if let Some(lift) = lift {
            if tau < after.lift_time {
                return lift.reference(&p, tau, after.lift_time).unwrap_or(*r);
            }
            tau -= after.lift_time;
        }
        match after.path {
            Some(path) => path.reference(&p, (tau - after.settle).max(0.0), after.move_time).unwrap_or(*r),
            None => held,
        }
    };
    let law = Transfer::new(table, settings, edge, next);
    // The Kalman filter (when the sensing asks for it) is the edge model's, scheduled along the
    // path like the gains; on two contacts its model is wrong (the assembly is held), and its
    // measurements correct it.
    let kalman = matches!(sensing, crate::closed_loop::Sensing::Models(s) if s.state_estimator == crate::sensors::StateEstimator::Kalman);
    let observer = if kalman {
        let designs: Vec<_> = match after.path {
            Some(path) => schedule::<f64, PAPER_POINTS>(&p, &path, &design_settings, NormRule::None).map_err(|e| e.to_string())?.1.to_vec(),
            None => perch_design.into_iter().collect(),
        };
        Some(crate::scenario::scheduled_observer(&p, &designs, &design_settings, &sb_control::ObserverSettings::default())?.0)
    } else {
        None
    };
    Ok((law, perch, observer))
}
