//! Excitation runs: multisine commands on the fixture and on the edge, recorded as one MCAP log.
//!
//! `switchblade excite` runs, one after the other:
//! 1. **Supported** ([`crate::rig`]): tread assemblies clamped horizontal (α = π/2), chassis
//!    hanging (θ = π) and free to swing, open loop: u₁ and u₂ are multisines. The sprockets spin
//!    up and down both ways (σ_S, ζ_S, J_S, J_SM); the chassis swings through large angles
//!    (σ_T, ζ_T, c_T, J_C + J_TM against gravity).
//! 2. **Edge**: the `balance` scenario's plant and controller (horizontal equilibrium on a
//!    ρ = 0.011 m edge, paper friction compensator), with multisines added to the feedforward u*.
//!    The feedback keeps the robot up; the multisines move α and θ independently and slide the
//!    treads both ways (J_T, J_TM, J_C, μ_k).
//!
//! A multisine is u(t) = a · Σₖ cos(2π fₖ t + ψₖ) / peak, with K log-spaced frequencies in
//! [f_lo, f_hi], Schroeder phases ψₖ = −π k (k − 1)/K (low crest factor) and the sum scaled so
//! that its peak over the run is a. A half-second cosine ramp starts each signal.
//!
//! The log has the channels of `sb_sim::log` plus `/setup` ([`crate::recording`]); the edge part
//! follows the fixture part in time.

use std::collections::BTreeMap;
use std::path::Path;

use sb_control::schedule::PAPER_POINTS;
use sb_control::{
    Command, Controller, ControllerSettings, DesignSettings, GainSchedule, Reference, design,
};
use sb_model::{
    Coords, Input, Params, ParamsBuilder, State, horizontal_equilibrium, kinetic_energy,
    potential_energy,
};
use sb_model::reduced::reduced_state as reduced;
use sb_sim::closed_loop::{LoopSettings, Run, Sensing, run};
use sb_sim::integrator::{Integrator, Stats, Tolerances};
use sb_sim::log::Message;
use sb_sim::plant::{Contacts, Plant, join};
use sb_sim::sensors::{SensorChain, SensorSettings};
use sb_sim::trace::{EndReason, Trace};

use crate::rig::{ChassisContact, Rig, split};

/// A command signal for one motor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Signal {
    /// A multisine (see the module doc).
    Multisine {
        /// Peak amplitude a.
        amplitude: f64,
        /// Lowest frequency \[Hz\].
        f_lo: f64,
        /// Highest frequency \[Hz\].
        f_hi: f64,
        /// Number of frequencies K.
        count: usize,
    },
    /// A constant command (too little excitation, for checks).
    Constant(f64),
    /// Nothing added.
    Off,
}

/// A signal made ready for evaluation (peak normalisation done).
#[derive(Clone, Debug, PartialEq)]
pub struct Prepared {
    freqs: Vec<f64>,
    phases: Vec<f64>,
    gain: f64,
    constant: f64,
}

/// Length of the start ramp \[s\].
pub const RAMP: f64 = 0.5;

impl Signal {
    /// Prepares the signal for a run of `duration` seconds.
    #[must_use]
    pub fn prepare(self, duration: f64) -> Prepared {
        match self {
            Self::Multisine {
                amplitude,
                f_lo,
                f_hi,
                count,
            } => {
                let k = count.max(1);
                let freqs: Vec<f64> = (0..k)
                    .map(|i| {
                        if k == 1 {
                            f_lo
                        } else {
                            f_lo * (f_hi / f_lo).powf(i as f64 / (k - 1) as f64)
                        }
                    })
                    .collect();
                let phases: Vec<f64> = (0..k)
                    .map(|i| -core::f64::consts::PI * (i * (i + 1)) as f64 / k as f64)
                    .collect();
                let raw = Prepared {
                    freqs,
                    phases,
                    gain: 1.0,
                    constant: 0.0,
                };
                let n = ((duration.max(1.0)) * 2000.0) as usize;
                let peak = (0..=n)
                    .map(|j| raw.sum(duration * j as f64 / n as f64).abs())
                    .fold(0.0, f64::max);
                Prepared {
                    gain: amplitude / peak.max(1e-12),
                    ..raw
                }
            }
            Self::Constant(c) => Prepared {
                freqs: Vec::new(),
                phases: Vec::new(),
                gain: 0.0,
                constant: c,
            },
            Self::Off => Prepared {
                freqs: Vec::new(),
                phases: Vec::new(),
                gain: 0.0,
                constant: 0.0,
            },
        }
    }
}

impl Prepared {
    fn sum(&self, t: f64) -> f64 {
        self.freqs
            .iter()
            .zip(&self.phases)
            .map(|(f, ph)| (2.0 * core::f64::consts::PI * f * t + ph).cos())
            .sum()
    }

    /// The value at time t (with the start ramp for multisines; constants start at once).
    #[must_use]
    pub fn value(&self, t: f64) -> f64 {
        let ramp = if t >= RAMP {
            1.0
        } else {
            0.5 - 0.5 * (core::f64::consts::PI * t.max(0.0) / RAMP).cos()
        };
        self.constant + self.gain * ramp * self.sum(t)
    }
}

/// Settings of `switchblade excite`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExciteSettings {
    /// The robot simulated (the truth the identification should find).
    pub params: ParamsBuilder,
    /// Fixture run length \[s\] (0: skip it). Default 6.
    pub supported_duration: f64,
    /// Edge run length \[s\] (0: skip it). Default 10.
    pub edge_duration: f64,
    /// Clamped tread angle on the fixture \[rad\] (default π/2).
    pub rig_alpha: f64,
    /// Initial chassis angle on the fixture \[rad\] (default π, hanging).
    pub rig_theta0: f64,
    /// Commands on the fixture (u₁, u₂).
    pub rig_u: [Signal; 2],
    /// Signals added to u* on the edge (u₁, u₂).
    pub edge_u: [Signal; 2],
    /// The controller sees the true state (and the log's `/estimate` is the truth).
    pub ideal_sensors: bool,
    /// Noise seed of the sensor models.
    pub seed: u64,
    /// Integrator tolerances.
    pub tolerances: Tolerances,
}

impl Default for ExciteSettings {
    fn default() -> Self {
        Self {
            params: ParamsBuilder::default(),
            supported_duration: 6.0,
            edge_duration: 10.0,
            rig_alpha: core::f64::consts::FRAC_PI_2,
            rig_theta0: core::f64::consts::PI,
            rig_u: [
                Signal::Multisine {
                    amplitude: 0.8,
                    f_lo: 0.3,
                    f_hi: 12.0,
                    count: 12,
                },
                Signal::Multisine {
                    amplitude: 0.5,
                    f_lo: 0.2,
                    f_hi: 6.0,
                    count: 10,
                },
            ],
            edge_u: [
                Signal::Multisine {
                    amplitude: 0.25,
                    f_lo: 1.0,
                    f_hi: 15.0,
                    count: 12,
                },
                Signal::Multisine {
                    amplitude: 0.3,
                    f_lo: 0.5,
                    f_hi: 10.0,
                    count: 12,
                },
            ],
            ideal_sensors: false,
            seed: 1,
            tolerances: Tolerances::default(),
        }
    }
}

/// The recorded runs.
#[derive(Clone, Debug)]
pub struct Excitation {
    /// The fixture run, if any.
    pub supported: Option<Run>,
    /// The edge run, if any.
    pub edge: Option<Run>,
    /// The settings.
    pub settings: ExciteSettings,
}

fn sensing(s: &ExciteSettings) -> Sensing {
    if s.ideal_sensors {
        Sensing::Ideal
    } else {
        Sensing::Models(SensorSettings {
            seed: s.seed,
            ..SensorSettings::default()
        })
    }
}

/// Runs the excitation.
///
/// # Errors
/// A message for invalid parameters, a failed design or a run that did not complete (e.g. the
/// robot tipped over on the edge: lower the edge amplitudes).
pub fn excite(s: &ExciteSettings) -> Result<Excitation, String> {
    let p: Params<f64> = s.params.build().map_err(|e| e.to_string())?;
    let supported = if s.supported_duration > 0.0 {
        Some(run_supported(&p, s)?)
    } else {
        None
    };
    let edge = if s.edge_duration > 0.0 {
        Some(run_edge(&p, s)?)
    } else {
        None
    };
    Ok(Excitation {
        supported,
        edge,
        settings: *s,
    })
}

/// The fixture run (open loop).
///
/// # Errors
/// A message if the integration or the sensor chain fails.
pub fn run_supported(p: &Params<f64>, s: &ExciteSettings) -> Result<Run, String> {
    let rig = Rig {
        params: *p,
        alpha: s.rig_alpha,
    };
    let h = sb_control::design::SAMPLE_TIME;
    let duration = s.supported_duration;
    let signals = s.rig_u.map(|sig| sig.prepare(duration));
    let mut integrator = Integrator::new(s.tolerances).map_err(|e| e.to_string())?;
    let mut y = rig.start(s.rig_theta0);
    let (q0, _) = split(&y);
    let mut chain = match sensing(s) {
        Sensing::Ideal => None,
        Sensing::Models(ss) => Some(SensorChain::new(ss, 0.0, &q0).map_err(|e| e.to_string())?),
    };
    let mut contact = ChassisContact {
        stuck: true,
        slip: 0.0,
    };
    let steps = (duration / h).round() as usize;
    let mut trace = Trace::with_capacity(steps + 1);
    let mut u_prev = Input::zeros();
    trace.energy0 = kinetic_energy(p, &q0, &Coords::zeros()) + potential_energy(p, &q0);
    let zero_ref = Reference {
        x: State::zeros(),
        u: Input::zeros(),
    };
    for k in 0..=steps {
        let t = k as f64 * h;
        let (q, qd) = split(&y);
        let (x_hat, readings) = match chain.as_mut() {
            None => (reduced(&q, &qd), None),
            Some(c) => {
                let qdd = rig
                    .evaluate(&contact, &q, &qd, &u_prev)
                    .map_or(Coords::zeros(), |e| e.qdd);
                let a = rig.chassis_acceleration(&q, &qd, &qdd);
                let sensed = c.measure(t, &q, &qd, sb_sim::sensors::ChassisMotion::at(q[3], (a.x, a.y)));
                let (x, r) = (sensed.x, sensed.readings);
                (x, Some(r))
            }
        };
        let u = Input::new(
            signals[0].value(t).clamp(-1.0, 1.0),
            signals[1].value(t).clamp(-1.0, 1.0),
        );
        let cmd = Command {
            u,
            u_feedback: Input::zeros(),
            u_friction: Input::zeros(),
            faults: Default::default(),
        };
        let contacts = Contacts {
            mode: if contact.stuck {
                sb_model::Mode::Chassis
            } else {
                sb_model::Mode::NoSlip
            },
            tread_slip: 0.0,
            chassis_slip: contact.slip,
            impact_loss: 0.0,
        };
        let energy = kinetic_energy(p, &q, &qd) + potential_energy(p, &q);
        trace.push(
            t,
            &join(&q, &qd),
            &contacts,
            &x_hat,
            &zero_ref,
            &cmd,
            energy,
            readings.as_ref(),
        );
        if k == steps {
            break;
        }
        u_prev = u;
        let sub = chain.as_ref().map_or(1, |c| {
            ((h / c.settings().edge_sample_dt).ceil() as usize).max(1)
        });
        for j in 1..=sub {
            let t0 = t + h * (j - 1) as f64 / sub as f64;
            let t1 = if j == sub {
                (k + 1) as f64 * h
            } else {
                t + h * j as f64 / sub as f64
            };
            rig.advance(&mut integrator, &mut contact, &mut y, t0, t1, &u)
                .map_err(|e| format!("supported run, t = {t0:.3} s: {e}"))?;
            if let Some(c) = chain.as_mut() {
                c.sample(t1, &split(&y).0);
            }
        }
    }
    let (q, qd) = split(&y);
    trace.energy_end = kinetic_energy(p, &q, &qd) + potential_energy(p, &q);
    let edge_errors = chain.map_or(0, |c| c.edge_errors());
    Ok(Run {
        trace,
        end: EndReason::Completed,
        stats: integrator.stats(),
        edge_errors,
        scene: None,
        edge_load: None,
        stair: None,
    })
}

/// The edge run: balance at the horizontal equilibrium with the multisines on u*.
///
/// # Errors
/// A message if the design fails or the run does not complete.
pub fn run_edge(p: &Params<f64>, s: &ExciteSettings) -> Result<Run, String> {
    let e = horizontal_equilibrium(p).map_err(|e| e.to_string())?;
    let d = design(p, &e, &DesignSettings::<f64>::default()).map_err(|e| e.to_string())?;
    let mut controller = Controller::new(
        GainSchedule::<f64, PAPER_POINTS>::constant(d.k_paper()),
        ControllerSettings::default(),
    );
    let r0 = Reference::from(e);
    let signals = s.edge_u.map(|sig| sig.prepare(s.edge_duration));
    let mut reference = move |t: f64| -> Result<Reference<f64>, String> {
        Ok(Reference {
            x: r0.x,
            u: r0.u + Input::new(signals[0].value(t), signals[1].value(t)),
        })
    };
    let settings = LoopSettings {
        duration: s.edge_duration,
        tolerances: s.tolerances,
        sensing: sensing(s),
        ..LoopSettings::default()
    };
    let run = run(
        &Plant::new(*p),
        &e.coords(),
        &Coords::zeros(),
        Contacts::stuck(),
        &mut controller,
        &mut reference,
        &settings,
    )
    .map_err(|e| e.to_string())?;
    if !run.end.completed() {
        return Err(format!(
            "edge excitation: {} (lower the edge amplitudes)",
            run.end
        ));
    }
    Ok(run)
}

fn setup_message(t: f64, data: String) -> Message {
    Message {
        topic: "/setup".into(),
        log_time: (t * 1e9).round() as u64,
        data,
    }
}

/// Shifts a message (log time and its `"t"` field) by `dt` seconds (serde_json, key order kept).
fn shifted(m: &Message, dt: f64) -> Message {
    let mut data = m.data.clone();
    if let Ok(serde_json::Value::Object(mut fields)) = serde_json::from_str::<serde_json::Value>(&m.data) {
        if let Some(t) = fields.get("t").and_then(serde_json::Value::as_f64) {
            fields.insert("t".into(), serde_json::json!(t + dt));
            data = serde_json::Value::Object(fields).to_string();
        }
    }
    Message {
        topic: m.topic.clone(),
        log_time: m.log_time + (dt * 1e9).round() as u64,
        data,
    }
}

impl Excitation {
    /// Start time of the edge part in the log \[s\].
    #[must_use]
    pub fn edge_offset(&self) -> f64 {
        self.supported
            .as_ref()
            .map_or(0.0, |r| r.trace.t.last().copied().unwrap_or(0.0) + 1.0)
    }

    /// All messages of the log, fixture part first.
    #[must_use]
    pub fn messages(&self) -> Vec<Message> {
        let mut out = Vec::new();
        if let Some(r) = &self.supported {
            out.push(setup_message(
                0.0,
                serde_json::json!({"t": 0.0, "setup": "supported", "alpha": self.settings.rig_alpha}).to_string(),
            ));
            out.extend(sb_sim::log::messages(r, "completed"));
        }
        if let Some(r) = &self.edge {
            let dt = self.edge_offset();
            out.push(setup_message(dt, serde_json::json!({"t": dt, "setup": "edge"}).to_string()));
            out.extend(
                sb_sim::log::messages(r, &r.end.to_string())
                    .iter()
                    .map(|m| shifted(m, dt)),
            );
        }
        out
    }

    /// Metadata for the log: the settings and the true parameters.
    #[must_use]
    pub fn metadata(&self) -> BTreeMap<String, String> {
        let s = &self.settings;
        let mut m = BTreeMap::new();
        m.insert("scenario".into(), "excite".into());
        m.insert(
            "supported_duration_s".into(),
            format!("{:?}", s.supported_duration),
        );
        m.insert("edge_duration_s".into(), format!("{:?}", s.edge_duration));
        m.insert("rig_alpha_rad".into(), format!("{:?}", s.rig_alpha));
        m.insert("rig_u".into(), format!("{:?}", s.rig_u));
        m.insert("edge_u".into(), format!("{:?}", s.edge_u));
        m.insert("ideal_sensors".into(), s.ideal_sensors.to_string());
        m.insert("seed".into(), s.seed.to_string());
        for name in ParamsBuilder::NAMES {
            if let Some(v) = s.params.get(name) {
                m.insert(format!("param.{name}"), format!("{v:?}"));
            }
        }
        m
    }

    /// Writes the log.
    ///
    /// # Errors
    /// The log writer's error.
    pub fn write(&self, path: &Path) -> Result<usize, sb_sim::log::LogError> {
        use std::io::Write as _;
        let msgs = self.messages();
        let file = std::io::BufWriter::new(std::fs::File::create(path)?);
        let mut file = sb_sim::log::write_messages(file, &msgs, &self.metadata())?;
        file.flush()?;
        Ok(msgs.len())
    }

    /// Integrator counters of both runs.
    #[must_use]
    pub fn stats(&self) -> Vec<Stats> {
        self.supported
            .iter()
            .chain(self.edge.iter())
            .map(|r| r.stats)
            .collect()
    }
}
