//! Logged runs → uniform, gap-free segments of samples (t, q, q̇, u) with their setup.
//!
//! Channels read (see `sb_sim::log`): `/state` (true q, q̇; simulation only) or `/estimate`
//! (x̂ = (φ, α, θ, φ̇, α̇, θ̇) from the robot's estimators), `/command` (the saturated u sent,
//! held until the next control instant) and `/setup` (written by `switchblade excite`; a robot
//! logs the same when it is put on the fixture or on the edge):
//!
//! | `/setup` message | meaning |
//! |---|---|
//! | `{"t":..,"setup":"supported","alpha":A}` | from now on the tread assemblies are clamped at α = A \[rad\], sprocket axis fixed, treads off the ground, chassis free to swing |
//! | `{"t":..,"setup":"edge"}` | from now on the robot is on a step edge: no-slip (eq 7) holds |
//!
//! A file without `/setup` is one edge run (as the scenario commands log them), unless the caller
//! passes another default.
//!
//! **From the estimate on the fixture**, only the encoders are used: with α fixed at A,
//! φ = A + (φ − α) (tread-shaft encoder) and θ = A − (α − θ) (motor encoder), both read from x̂
//! as differences (φ̂ − α̂, α̂ − θ̂), which the fusion forms from the encoders alone. The IMU's
//! θ̂ would add its complementary-filter error for nothing. **On the edge** x̂ is used as it is,
//! with w, ẇ from the no-slip constraint (sb-model `full_state`), except θ, θ̇, which come from
//! the raw gyro of `/sensors` when it is logged (see [`from_messages`]: the complementary
//! filter's θ̂ lags too much for the dynamics).

use std::collections::BTreeMap;
use std::path::Path;

use sb_model::reduced::full_state;
use sb_model::{Coords, Params, State};
use sb_sim::log::Message;

use crate::IdentError;
use crate::json;

/// Where the robot was during a segment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Setup {
    /// On the fixture: tread assemblies clamped at α = `alpha` \[rad\] with the sprocket axis
    /// fixed and the treads off the ground; sprockets spin freely, the chassis swings on the
    /// pivot. Constraints ẇ = 0, α̇ = 0 replace no-slip.
    Supported {
        /// The clamped tread-assembly angle \[rad\].
        alpha: f64,
    },
    /// On a step edge: the no-slip constraint (eq 7) holds.
    Edge,
}

impl Setup {
    /// Short name for tables: "supported" or "edge".
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Supported { .. } => "supported",
            Self::Edge => "edge",
        }
    }
}

/// Which channel gives the motion.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// `/estimate`: what a robot logs (the default).
    Estimate,
    /// `/state`: the simulator's true state (for checks).
    State,
}

/// One control instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Time \[s\].
    pub t: f64,
    /// q = (w, φ, α, θ).
    pub q: Coords<f64>,
    /// q̇ as logged (replaced by the differentiator's if so chosen).
    pub qd: Coords<f64>,
    /// Command held from t to the next instant.
    pub u: [f64; 2],
    /// Raw gyro reading θ̇ from `/sensors` [rad/s] (NaN when not logged).
    pub gyro: f64,
}

/// A gap-free run of samples at a uniform step in one setup.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// Fixture or edge.
    pub setup: Setup,
    /// The samples, in time order.
    pub samples: Vec<Sample>,
}

impl Segment {
    /// The sample step \[s\] (the first interval; segments are uniform).
    #[must_use]
    pub fn step(&self) -> f64 {
        if self.samples.len() < 2 {
            f64::NAN
        } else {
            self.samples[1].t - self.samples[0].t
        }
    }
}

/// Reads an MCAP log into segments.
///
/// # Errors
/// [`IdentError::Log`] if the file cannot be read or has no usable samples.
pub fn read(
    path: &Path,
    source: Source,
    params: &Params<f64>,
    default_setup: Setup,
) -> Result<Vec<Segment>, IdentError> {
    let msgs = sb_sim::log::read_messages(path)
        .map_err(|e| IdentError::Log(format!("{}: {e}", path.display())))?;
    let segs = from_messages(&msgs, source, params, default_setup);
    if segs.iter().all(|s| s.samples.len() < 3) {
        let topic = match source {
            Source::Estimate => "/estimate",
            Source::State => "/state",
        };
        return Err(IdentError::Log(format!(
            "{}: no usable samples (needs {topic} and /command at the same instants)",
            path.display()
        )));
    }
    Ok(segs)
}

/// Splits messages into segments (see the module doc).
#[must_use]
pub fn from_messages(
    msgs: &[Message],
    source: Source,
    params: &Params<f64>,
    default_setup: Setup,
) -> Vec<Segment> {
    let motion_topic = match source {
        Source::Estimate => "/estimate",
        Source::State => "/state",
    };
    // Setup changes, by log time.
    let mut setups: Vec<(u64, Setup)> = vec![(0, default_setup)];
    let mut motion: BTreeMap<u64, (f64, Vec<f64>, Vec<f64>)> = BTreeMap::new();
    let mut commands: BTreeMap<u64, [f64; 2]> = BTreeMap::new();
    let mut gyro: BTreeMap<u64, f64> = BTreeMap::new();
    for m in msgs {
        match m.topic.as_str() {
            "/setup" => {
                let setup = json::parse::<json::SetupMessage>(&m.data).and_then(|s| match s.setup.as_str() {
                    "supported" => s.alpha.map(|alpha| Setup::Supported { alpha }),
                    "edge" => Some(Setup::Edge),
                    _ => None,
                });
                if let Some(s) = setup {
                    setups.push((m.log_time, s));
                }
            }
            "/sensors" => {
                if let Some(json::SensorsMessage { gyro: Some(g) }) = json::parse(&m.data) {
                    gyro.insert(m.log_time, g);
                }
            }
            "/command" => {
                if let Some(c) = json::parse::<json::CommandMessage>(&m.data).filter(|c| c.u.len() == 2) {
                    let u = json::with_nan(&c.u);
                    commands.insert(m.log_time, [u[0], u[1]]);
                }
            }
            t if t == motion_topic => {
                let Some(msg) = json::parse::<json::MotionMessage>(&m.data) else {
                    continue;
                };
                let entry = match source {
                    Source::State => msg.q.as_deref().zip(msg.qd.as_deref()).map(|(q, qd)| (json::with_nan(q), json::with_nan(qd))),
                    Source::Estimate => msg.x.as_deref().map(|x| (json::with_nan(x), Vec::new())),
                };
                if let Some((a, b)) = entry {
                    motion.insert(m.log_time, (msg.t, a, b));
                }
            }
            _ => {}
        }
    }
    setups.sort_by_key(|s| s.0);
    let setup_at = |time: u64| {
        setups
            .iter()
            .rev()
            .find(|s| s.0 <= time)
            .map_or(default_setup, |s| s.1)
    };
    let mut out: Vec<Segment> = Vec::new();
    let mut current: Option<Segment> = None;
    let mut last_setup_index = usize::MAX;
    for (&time, (t, a, b)) in &motion {
        let setup_index = setups.iter().rposition(|s| s.0 <= time).unwrap_or(0);
        let setup = setup_at(time);
        let g = gyro.get(&time).copied().unwrap_or(f64::NAN);
        let sample = commands
            .get(&time)
            .and_then(|u| to_sample(*t, a, b, *u, g, source, setup, params));
        let continues = current.as_ref().is_some_and(|c| {
            let n = c.samples.len();
            let h = if n >= 2 {
                c.samples[1].t - c.samples[0].t
            } else {
                f64::NAN
            };
            let dt = sample.map_or(f64::NAN, |s| s.t - c.samples[n - 1].t);
            setup_index == last_setup_index
                && dt > 0.0
                && (n < 2 || (dt - h).abs() <= 1e-6 * h.max(1e-9))
        });
        if !continues {
            if let Some(c) = current.take() {
                out.push(c);
            }
        }
        last_setup_index = setup_index;
        match sample {
            Some(s) => current
                .get_or_insert_with(|| Segment {
                    setup,
                    samples: Vec::new(),
                })
                .samples
                .push(s),
            None => {
                if let Some(c) = current.take() {
                    out.push(c);
                }
            }
        }
    }
    if let Some(c) = current {
        out.push(c);
    }
    out.retain(|s| s.samples.len() >= 3);
    if source == Source::Estimate {
        for seg in &mut out {
            if seg.setup == Setup::Edge {
                theta_from_gyro(seg, params);
            }
        }
    }
    out
}

/// On the edge, θ from the raw gyro instead of the complementary filter (whose low-passed gyro
/// lags by ~1/60 s, a large error against 50 ms windows): θ = ∫ gyro dt (trapezoid) plus the
/// straight line c₀ + c₁ t that best fits θ̂ − ∫ gyro over the segment (the filter's absolute
/// level; c₁ absorbs a constant gyro bias). α and φ follow from the encoders' relative angles
/// and w from no-slip. Segments without gyro readings keep x̂.
fn theta_from_gyro(seg: &mut Segment, p: &Params<f64>) {
    let n = seg.samples.len();
    if n < 3 || seg.samples.iter().any(|s| !s.gyro.is_finite()) {
        return;
    }
    let mut integral = vec![0.0; n];
    for i in 1..n {
        let (a, b) = (&seg.samples[i - 1], &seg.samples[i]);
        integral[i] = integral[i - 1] + 0.5 * (a.gyro + b.gyro) * (b.t - a.t);
    }
    // Least-squares line through (t, θ̂ − ∫gyro).
    let t0 = seg.samples[0].t;
    let (mut st, mut sy, mut stt, mut sty) = (0.0, 0.0, 0.0, 0.0);
    for (s, int) in seg.samples.iter().zip(&integral) {
        let (x, y) = (s.t - t0, s.q[3] - int);
        st += x;
        sy += y;
        stt += x * x;
        sty += x * y;
    }
    let nf = n as f64;
    let c1 = (nf * sty - st * sy) / (nf * stt - st * st);
    let c0 = (sy - c1 * st) / nf;
    for (s, int) in seg.samples.iter_mut().zip(&integral) {
        let (tread_rel, chassis_rel) = (s.q[1] - s.q[2], s.q[2] - s.q[3]);
        let (tread_rate, chassis_rate) = (s.qd[1] - s.qd[2], s.qd[2] - s.qd[3]);
        let theta = int + c0 + c1 * (s.t - t0);
        let thetad = s.gyro;
        let alpha = theta + chassis_rel;
        let alphad = thetad + chassis_rate;
        let x = State::new(
            alpha + tread_rel,
            alpha,
            theta,
            alphad + tread_rate,
            alphad,
            thetad,
        );
        let (q, qd) = full_state(p, &x);
        s.q = q;
        s.qd = qd;
    }
}

#[allow(clippy::too_many_arguments)]
fn to_sample(
    t: f64,
    a: &[f64],
    b: &[f64],
    u: [f64; 2],
    gyro: f64,
    source: Source,
    setup: Setup,
    p: &Params<f64>,
) -> Option<Sample> {
    let (q, qd) = match source {
        Source::State => {
            if a.len() != 4 || b.len() != 4 {
                return None;
            }
            (Coords::from_column_slice(a), Coords::from_column_slice(b))
        }
        Source::Estimate => {
            if a.len() != 6 {
                return None;
            }
            let x = State::from_column_slice(a);
            match setup {
                Setup::Edge => full_state(p, &x),
                Setup::Supported { alpha } => {
                    // Encoders only: relative angles and rates (see the module doc).
                    let (tread_rel, chassis_rel) = (x[0] - x[1], x[1] - x[2]);
                    let (tread_rate, chassis_rate) = (x[3] - x[4], x[4] - x[5]);
                    (
                        Coords::new(0.0, alpha + tread_rel, alpha, alpha - chassis_rel),
                        Coords::new(0.0, tread_rate, 0.0, -chassis_rate),
                    )
                }
            }
        }
    };
    let finite = q
        .iter()
        .chain(qd.iter())
        .chain(u.iter())
        .all(|v| v.is_finite())
        && t.is_finite();
    finite.then_some(Sample { t, q, qd, u, gyro })
}
