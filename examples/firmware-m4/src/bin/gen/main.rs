//! Writes `src/generated/gains.rs` and `src/generated/stream.rs` for the firmware and the host.
//!
//! 1. Design (f64, §III-D/E): `sb_control::design` at the horizontal equilibrium of Table I
//!    (α* = θ* = π/2, the balance scenario of §IV-D); the gain is rounded to f32 for the image,
//!    so the firmware never runs the design (it would not fit the `.text` budget).
//!    The Kalman filter's tables (`sb_control::observer_design`, issue 12) likewise.
//! 2. Recording: the balance scenario's plant ([`plant::balance_plant`]: sb-sim's hybrid plant
//!    with stiction modes) starts off the equilibrium and is driven by the same [`FirmwareLoop`] in f64, at
//!    100 Hz with ten 1 ms plant sub-steps a period; the true angles become quadrature edges
//!    (`EdgeGenerator`, 40 MHz capture, 10 % duty / 10° phase errors) and IMU samples
//!    (`ImuModel`, seeded). The stream records exactly what the firmware's interrupts would see.
//! 3. Check: the recorded stream is replayed through `FirmwareLoop<f32>`; the largest
//!    difference from the f64 commands that drove the plant is printed (f32 precision is enough).
//!
//! Run: `cargo run --release --features host --bin gen` (from `examples/firmware-m4`).

mod plant;

use std::fmt::Write as _;
use std::path::Path;
use std::process::ExitCode;

use firmware_m4::{CaptureQueues, EncoderId, FirmwareLoop, Hooks, Output, Setup, Stream, StreamEdge, StreamStep, replay};
use sb_estim::edge_queue::EdgeQueue;
use plant::{Plant, balance_plant};
use sb_control::design::SAMPLE_TIME;
use sb_control::{Design, DesignSettings, ObserverSchedule, ObserverSettings, design, observer_design};
use sb_estim::sensor_model::{EdgeGenerator, EncoderImperfections, ImuModel, ImuModelConfig};
use sb_estim::{EncoderConfig, FusionConfig, ImuSample, Levels};
use sb_model::{Input, Params, State, horizontal_equilibrium};

/// Control steps recorded (3 s at 100 Hz).
const STEPS: usize = 300;
/// Plant sub-steps per control period (angle samples for the edge generators every 1 ms).
const SUBSTEPS: usize = 10;
/// IMU noise seed.
const IMU_SEED: u64 = 9;
/// Initial deviation from x* (φ̃, α̃, θ̃ [rad], rates 0): the balance scenario's start, chassis
/// pitched +0.05 rad, at rest with both stictions holding.
const DX0: [f64; 6] = [0.0, 0.0, 0.05, 0.0, 0.0, 0.0];
/// Encoder disc phase at power-up [cycles] (arbitrary: the count starts at 0 wherever the disc is).
const DISC_PHASE: f64 = 0.37;

struct Recording {
    setup: Setup<f64>,
    edges: Vec<StreamEdge>,
    steps: Vec<StreamStep>,
    u: Vec<Input<f64>>,
    truth: Vec<State<f64>>,
}

/// One encoder of the recording: generator plus the map from the true state to its shaft angle.
struct Encoder {
    id: EncoderId,
    generator: EdgeGenerator,
    /// Shaft turns per turn of the relative angle (1 for the tread shaft, γ_T for the motor).
    ratio: f64,
    /// The relative angle it measures at power-up \[rad\] (the homing offset).
    zero: f64,
    relative: fn(&State<f64>) -> f64,
}

impl Encoder {
    fn new(id: EncoderId, config: EncoderConfig, ratio: f64, relative: fn(&State<f64>) -> f64, x0: &State<f64>) -> (Self, Levels) {
        let mut generator = EdgeGenerator::new(config.cpr(), config.clock_hz(), EncoderImperfections::TEN_PERCENT_TEN_DEGREES)
            .expect("the 10 %/10° imperfections are a valid quadrature");
        let levels = generator.start(0.0, DISC_PHASE * config.cycle_rad());
        (Self { id, generator, ratio, zero: relative(x0), relative }, levels)
    }

    fn shaft_angle(&self, x: &State<f64>, disc_phase_rad: f64) -> f64 {
        self.ratio * ((self.relative)(x) - self.zero) + disc_phase_rad
    }
}

fn record(p: &Params<f64>, design: &Design<f64>, observer: ObserverSchedule<f64, 1>) -> Recording {
    let eq = design.equilibrium;
    let mut plant = balance_plant(p, design, State::from_column_slice(&DX0));
    let x0 = plant.state();
    let gamma_t = FusionConfig::<f64>::default().gamma_t;
    let (shaft, shaft_levels) =
        Encoder::new(EncoderId::TreadShaft, EncoderConfig::tread_shaft(), 1.0, |x| x[0] - x[1], &x0);
    let (motor, motor_levels) =
        Encoder::new(EncoderId::TreadMotor, EncoderConfig::motor_shaft(), gamma_t, |x| x[1] - x[2], &x0);
    let mut encoders = [
        (shaft, DISC_PHASE * EncoderConfig::tread_shaft().cycle_rad()),
        (motor, DISC_PHASE * EncoderConfig::motor_shaft().cycle_rad()),
    ];
    let k = design.k_paper();
    let setup = Setup {
        k: [0, 1].map(|r| core::array::from_fn(|c| k[(r, c)])),
        x_star: core::array::from_fn(|i| eq.state()[i]),
        u_star: [eq.u[0], eq.u[1]],
        phi_minus_alpha_offset: encoders[0].0.zero,
        alpha_minus_theta_offset: encoders[1].0.zero,
        tread_shaft_levels: shaft_levels,
        tread_motor_levels: motor_levels,
        observer,
        driven_threshold: sb_sim::closed_loop::driven_thresholds(p, eq.alpha),
    };
    let mut fw = FirmwareLoop::new(&setup).expect("default fusion settings are valid");
    let mut imu = ImuModel::new(ImuModelConfig::default(), IMU_SEED);
    let ticks_per_step = ticks_per_step();
    let dt = SAMPLE_TIME / SUBSTEPS as f64;

    let mut rec = Recording { setup, edges: Vec::new(), steps: Vec::new(), u: Vec::new(), truth: Vec::new() };
    let mut pending: Vec<StreamEdge> = Vec::new();
    // The f64 loop takes its edges through the same queues as the firmware (a period's worth
    // fits: the balance run gives at most a few dozen edges a step).
    let mut tread_queue: EdgeQueue<1024> = EdgeQueue::new();
    let mut motor_queue: EdgeQueue<1024> = EdgeQueue::new();
    let (mut tread_isr, tread_task) = tread_queue.split();
    let (mut motor_isr, motor_task) = motor_queue.split();
    let mut queues = CaptureQueues { tread_shaft: tread_task, tread_motor: motor_task };
    for k in 0..STEPS {
        let now = k as u64 * ticks_per_step;
        let x = plant.state();
        // An edge belongs to the first tick at or after its capture time.
        pending.sort_by_key(|e| e.tick);
        let due = pending.partition_point(|e| e.tick <= now);
        for e in pending.drain(..due) {
            let queued = match e.encoder {
                EncoderId::TreadShaft => tread_isr.push(e.edge()),
                EncoderId::TreadMotor => motor_isr.push(e.edge()),
            };
            assert!(queued, "a generator queue holds a period of edges");
            rec.edges.push(e);
        }
        let sample: ImuSample<f64> = imu.sample(x[2], x[5], plant.imu_acceleration());
        // The stream holds the f32 sample the firmware reads; the f64 loop gets the same values.
        let sample32 = ImuSample { gyro: sample.gyro as f32, accel_x: sample.accel_x as f32, accel_y: sample.accel_y as f32 };
        let edges_end = u32::try_from(rec.edges.len()).expect("fewer than 2^32 edges");
        rec.steps.push(StreamStep { edges_end, imu: sample32 });
        let widened = ImuSample { gyro: f64::from(sample32.gyro), accel_x: f64::from(sample32.accel_x), accel_y: f64::from(sample32.accel_y) };
        let u = fw.control_step(&mut queues, Some(widened), now).command.u;
        rec.u.push(u);
        rec.truth.push(x);
        for j in 1..=SUBSTEPS {
            plant.advance(&u, dt);
            let t = (k * SUBSTEPS + j) as f64 * dt;
            let x = plant.state();
            for (enc, phase) in &mut encoders {
                let angle = enc.shaft_angle(&x, *phase);
                let id = enc.id;
                enc.generator.advance(t, angle, |e| pending.push(StreamEdge::new(id, e.kind_index() as u8, e.tick)));
            }
        }
    }
    rec
}

fn ticks_per_step() -> u64 {
    (EncoderConfig::FPGA_CLOCK_HZ as f64 * SAMPLE_TIME).round() as u64
}

/// The f32 replay of the recording: commands per step.
fn replay_f32(rec: &Recording) -> Vec<Input<f32>> {
    struct Collect(Vec<Input<f32>>);
    impl Hooks for Collect {
        fn after_step(&mut self, _: usize, _: u64, output: &Output<f32>) {
            self.0.push(output.command.u);
        }
    }
    let stream = Stream {
        edges: rec.edges.clone().leak(),
        steps: rec.steps.clone().leak(),
        ticks_per_step: ticks_per_step(),
    };
    let mut fw = FirmwareLoop::<f32>::new(&rec.setup.cast()).expect("default fusion settings are valid");
    let mut c = Collect(Vec::new());
    replay(&mut fw, &stream, usize::MAX, &mut c);
    c.0
}

fn bits(v: f32) -> String {
    format!("f32::from_bits(0x{:08x})", v.to_bits())
}

/// `SMatrix::from_array_storage(ArrayStorage([[column], ...]))` of f32 bit patterns (nalgebra
/// stores columns).
fn matrix<const R: usize, const C: usize>(m: &nalgebra::SMatrix<f32, R, C>) -> String {
    let cols: Vec<String> = (0..C)
        .map(|c| format!("[{}]", (0..R).map(|r| bits(m[(r, c)])).collect::<Vec<_>>().join(", ")))
        .collect();
    format!("SMatrix::from_array_storage(ArrayStorage([{}]))", cols.join(", "))
}

fn observer_rs(o: &ObserverSchedule<f32, 1>) -> String {
    let mut out = String::new();
    writeln!(out, "    observer: ObserverSchedule {{").unwrap();
    writeln!(out, "        phi: [{}],", bits(o.phi[0])).unwrap();
    writeln!(out, "        f: [{}],", matrix(&o.f[0])).unwrap();
    writeln!(out, "        g: [{}],", matrix(&o.g[0])).unwrap();
    writeln!(out, "        m: [[").unwrap();
    for m in &o.m[0] {
        writeln!(out, "            {},", matrix(m)).unwrap();
    }
    writeln!(out, "        ]],").unwrap();
    writeln!(out, "        reference_rates: [{}],", matrix(&o.reference_rates[0])).unwrap();
    writeln!(out, "        accel: [{}],", matrix(&o.accel[0])).unwrap();
    writeln!(out, "        accel_u: [{}],", matrix(&o.accel_u[0])).unwrap();
    writeln!(out, "        gravity: {},", bits(o.gravity)).unwrap();
    writeln!(out, "    }},").unwrap();
    out
}

fn gains_rs(rec: &Recording, design: &Design<f64>) -> String {
    let s = rec.setup.cast::<f32>();
    let row = |r: &[f32]| r.iter().map(|&v| bits(v)).collect::<Vec<_>>().join(", ");
    let levels = |l: Levels| format!("Levels {{ a: {}, b: {} }}", l.a, l.b);
    let mut o = String::new();
    let eq = design.equilibrium;
    writeln!(o, "//! Generated by `cargo run --release --features host --bin gen`; do not edit.").unwrap();
    writeln!(o, "//!").unwrap();
    writeln!(o, "//! The balance scenario (§IV-D): horizontal equilibrium of Table I, α* = θ* = π/2, φ* = {:.6} rad,", eq.phi).unwrap();
    writeln!(o, "//! u* = ({:.6}, {:.6}); K from `sb_control::design` (Bryson weights, h = 0.01 s, consistent", eq.u[0], eq.u[1]).unwrap();
    writeln!(o, "//! Jacobian) in f64, rounded to f32. Spectral radius of F − GK: {:.6}. Paper convention ũ = K x̄:", design.spectral_radius).unwrap();
    for r in 0..2 {
        let vals: Vec<String> = (0..8).map(|c| format!("{:8.4}", s.k[r][c])).collect();
        writeln!(o, "//!     [{} ]", vals.join("")).unwrap();
    }
    writeln!(o, "//! Encoder offsets: the relative angles at power-up (homing), the stream's initial pose.").unwrap();
    writeln!(o, "//! Observer: `sb_control::observer_design` at the same equilibrium (default noise model), f32.").unwrap();
    writeln!(o).unwrap();
    writeln!(o, "use firmware_m4::Setup;").unwrap();
    writeln!(o, "use nalgebra::{{ArrayStorage, SMatrix}};").unwrap();
    writeln!(o, "use sb_control::ObserverSchedule;").unwrap();
    writeln!(o, "use sb_estim::Levels;").unwrap();
    writeln!(o).unwrap();
    writeln!(o, "/// Gains, reference and encoder homing of the balance scenario.").unwrap();
    writeln!(o, "pub const SETUP: Setup<f32> = Setup {{").unwrap();
    writeln!(o, "    k: [").unwrap();
    for r in 0..2 {
        writeln!(o, "        [{}],", row(&s.k[r])).unwrap();
    }
    writeln!(o, "    ],").unwrap();
    writeln!(o, "    x_star: [{}],", row(&s.x_star)).unwrap();
    writeln!(o, "    u_star: [{}],", row(&s.u_star)).unwrap();
    writeln!(o, "    phi_minus_alpha_offset: {},", bits(s.phi_minus_alpha_offset)).unwrap();
    writeln!(o, "    alpha_minus_theta_offset: {},", bits(s.alpha_minus_theta_offset)).unwrap();
    writeln!(o, "    tread_shaft_levels: {},", levels(s.tread_shaft_levels)).unwrap();
    writeln!(o, "    tread_motor_levels: {},", levels(s.tread_motor_levels)).unwrap();
    o.push_str(&observer_rs(&s.observer));
    writeln!(o, "    driven_threshold: [{}],", row(&s.driven_threshold)).unwrap();
    writeln!(o, "}};").unwrap();
    o
}

fn stream_rs(rec: &Recording, report: &str) -> String {
    let mut o = String::new();
    writeln!(o, "//! Generated by `cargo run --release --features host --bin gen`; do not edit.").unwrap();
    writeln!(o, "//!").unwrap();
    for line in report.lines() {
        writeln!(o, "//! {line}").unwrap();
    }
    writeln!(o).unwrap();
    writeln!(o, "use firmware_m4::{{EncoderId, Stream, StreamEdge, StreamStep}};").unwrap();
    writeln!(o, "use sb_estim::ImuSample;").unwrap();
    writeln!(o).unwrap();
    writeln!(o, "/// The recorded balance run: {} steps, {} edges.", rec.steps.len(), rec.edges.len()).unwrap();
    writeln!(o, "pub static STREAM: Stream = Stream {{ edges: &EDGES, steps: &STEPS, ticks_per_step: {} }};", ticks_per_step()).unwrap();
    writeln!(o).unwrap();
    writeln!(o, "/// Tread-shaft edge of kind `kind` at `tick`.").unwrap();
    writeln!(o, "const fn t(kind: u8, tick: u64) -> StreamEdge {{ StreamEdge::new(EncoderId::TreadShaft, kind, tick) }}").unwrap();
    writeln!(o, "/// Tread-motor edge of kind `kind` at `tick`.").unwrap();
    writeln!(o, "const fn m(kind: u8, tick: u64) -> StreamEdge {{ StreamEdge::new(EncoderId::TreadMotor, kind, tick) }}").unwrap();
    writeln!(o, "/// A step: edges up to index `edges_end`, IMU sample as f32 bit patterns.").unwrap();
    writeln!(o, "const fn s(edges_end: u32, gyro: u32, accel_x: u32, accel_y: u32) -> StreamStep {{").unwrap();
    writeln!(o, "    let imu = ImuSample {{ gyro: f32::from_bits(gyro), accel_x: f32::from_bits(accel_x), accel_y: f32::from_bits(accel_y) }};").unwrap();
    writeln!(o, "    StreamStep {{ edges_end, imu }}").unwrap();
    writeln!(o, "}}").unwrap();
    writeln!(o).unwrap();
    writeln!(o, "#[rustfmt::skip]").unwrap();
    writeln!(o, "static EDGES: [StreamEdge; {}] = [", rec.edges.len()).unwrap();
    for chunk in rec.edges.chunks(6) {
        let items: Vec<String> = chunk
            .iter()
            .map(|e| {
                let f = match e.encoder {
                    EncoderId::TreadShaft => 't',
                    EncoderId::TreadMotor => 'm',
                };
                format!("{f}({}, {})", e.kind, e.tick)
            })
            .collect();
        writeln!(o, "    {},", items.join(", ")).unwrap();
    }
    writeln!(o, "];").unwrap();
    writeln!(o).unwrap();
    writeln!(o, "#[rustfmt::skip]").unwrap();
    writeln!(o, "static STEPS: [StreamStep; {}] = [", rec.steps.len()).unwrap();
    for chunk in rec.steps.chunks(3) {
        let items: Vec<String> = chunk
            .iter()
            .map(|s| {
                format!(
                    "s({}, 0x{:08x}, 0x{:08x}, 0x{:08x})",
                    s.edges_end,
                    s.imu.gyro.to_bits(),
                    s.imu.accel_x.to_bits(),
                    s.imu.accel_y.to_bits()
                )
            })
            .collect();
        writeln!(o, "    {},", items.join(", ")).unwrap();
    }
    writeln!(o, "];").unwrap();
    o
}

/// Writes `text` to `path` unless it is already there; returns whether the file changed.
fn write_if_changed(path: &Path, text: &str) -> std::io::Result<bool> {
    if std::fs::read_to_string(path).is_ok_and(|old| old == text) {
        return Ok(false);
    }
    std::fs::write(path, text)?;
    Ok(true)
}

fn main() -> ExitCode {
    let p = Params::<f64>::switchblade();
    let design = match horizontal_equilibrium(&p).map_err(|e| e.to_string()).and_then(|eq| {
        design(&p, &eq, &DesignSettings::default()).map_err(|e| e.to_string())
    }) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("gen: design at the horizontal equilibrium failed: {e}");
            return ExitCode::FAILURE;
        }
    };
    let observer = match observer_design(&p, &design.equilibrium, SAMPLE_TIME, &ObserverSettings::default()) {
        Ok(o) => ObserverSchedule::constant(&o, p.g()),
        Err(e) => {
            eprintln!("gen: observer design at the horizontal equilibrium failed: {e}");
            return ExitCode::FAILURE;
        }
    };
    let rec = record(&p, &design, observer);
    let u32s = replay_f32(&rec);
    let max_diff = rec
        .u
        .iter()
        .zip(&u32s)
        .flat_map(|(a, b)| (0..2).map(move |i| (a[i] - f64::from(b[i])).abs()))
        .fold(0.0, f64::max);
    let x_star = design.equilibrium.state();
    let dev = |range: std::ops::Range<usize>, i: usize| {
        rec.truth[range].iter().map(|x| (x[i] - x_star[i]).abs()).fold(0.0, f64::max)
    };
    let tail = STEPS - STEPS / 3..STEPS;
    let saturated = rec.u.iter().filter(|u| u.iter().any(|v| v.abs() >= 1.0)).count();
    let mut report = String::new();
    writeln!(report, "Balance run: {STEPS} steps of {SAMPLE_TIME} s from x* + {DX0:?} [rad]; plant: sb-sim hybrid plant (gen/plant.rs),").unwrap();
    writeln!(report, "stiction modes, at rest in TC at the start. IMU seed {IMU_SEED}, encoders 10 %/10° imperfect,").unwrap();
    writeln!(report, "40 MHz capture; {} edges.", rec.edges.len()).unwrap();
    writeln!(
        report,
        "max |θ − θ*| first third {:.2e} rad, last third {:.2e} rad; max |φ − φ*| last third {:.2e} rad; saturated steps {saturated}.",
        dev(0..STEPS / 3, 2),
        dev(tail.clone(), 2),
        dev(tail, 0)
    )
    .unwrap();
    writeln!(report, "f32 replay vs the f64 commands that drove the plant: max |Δu| = {max_diff:.2e}.").unwrap();
    eprint!("{report}");

    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/generated");
    let mut changed = Vec::new();
    for (name, text) in [("gains.rs", gains_rs(&rec, &design)), ("stream.rs", stream_rs(&rec, &report))] {
        match write_if_changed(&dir.join(name), &text) {
            Ok(true) => changed.push(name),
            Ok(false) => {}
            Err(e) => {
                eprintln!("gen: cannot write {}: {e}", dir.join(name).display());
                return ExitCode::FAILURE;
            }
        }
    }
    if changed.is_empty() {
        eprintln!("gen: src/generated is current");
    } else {
        eprintln!("gen: rewrote src/generated/{}", changed.join(", src/generated/"));
    }
    ExitCode::SUCCESS
}
