//! The estimators of sb-estim (§IV-C): quadrature-encoder velocity from edge timestamps, the
//! edge generator of the sensor model, the complementary filter, the low-pass and the inertial
//! estimator. Batch methods (`run`) loop in Rust with the GIL released.

use crate::arrays::{samples, to_array1};
use crate::errors::{self, type_error, value};
use numpy::{AllowTypeChange, Element, PyArray1, PyArrayLike1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sb_estim::sensor_model::{EdgeGenerator, EncoderImperfections};
use sb_estim::{
    AnyVelocityEstimator, Channel, ComplementaryFilter, Edge, EncoderConfig, EncoderFaults, EncoderReading, EstimatorKind,
    ImuFaults, ImuSample, InertialConfig, InertialEstimator, Levels, LowPass, Pll, Polarity, VelocityEstimator,
};

// Signatures spell the default capture clock as a literal so that Python shows it.
const _: () = assert!(EncoderConfig::FPGA_CLOCK_HZ == 40_000_000);

/// A 1-D array argument of element type T (cast by numpy if needed).
fn column<T: Element + Copy>(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<T>>
where
    for<'a, 'py> Vec<T>: FromPyObject<'a, 'py>,
{
    let a: PyArrayLike1<'_, T, AllowTypeChange> = obj
        .extract()
        .map_err(|e| type_error(format!("{name} must be a one-dimensional array: {e}")))?;
    Ok(a.as_array().iter().copied().collect())
}

fn parse_kind(kind: &str) -> PyResult<EstimatorKind> {
    let k = kind.to_ascii_lowercase();
    match k.as_str() {
        "like-edge" | "like_edge" => Ok(EstimatorKind::LikeEdge),
        "any-edge" | "any_edge" => Ok(EstimatorKind::AnyEdge),
        "counts/step" | "counts-per-step" | "counts_per_step" => Ok(EstimatorKind::CountsPerStep),
        "m/t" | "mt" | "mt-method" => Ok(EstimatorKind::MtMethod),
        "pll" => Ok(EstimatorKind::Pll),
        _ => Err(value(format!(
            "kind must be one of \"like-edge\", \"any-edge\", \"counts-per-step\", \"mt\", \"pll\", got {kind:?}"
        ))),
    }
}

fn parse_channel(channel: &str) -> PyResult<Channel> {
    match channel {
        "A" | "a" => Ok(Channel::A),
        "B" | "b" => Ok(Channel::B),
        other => Err(value(format!("channel must be \"A\" or \"B\", got {other:?}"))),
    }
}

fn polarity(rising: bool) -> Polarity {
    if rising { Polarity::Rising } else { Polarity::Falling }
}

fn fault_names(f: EncoderFaults) -> Vec<&'static str> {
    EncoderFaults::NAMED.iter().filter(|(_, flag)| f.contains(*flag)).map(|(n, _)| *n).collect()
}

fn reading_dict<'py>(py: Python<'py>, r: &EncoderReading<f64>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("counts", r.counts)?;
    d.set_item("angle", r.angle)?;
    d.set_item("velocity", r.velocity)?;
    d.set_item("edges", r.edges)?;
    d.set_item("faults", r.faults.bits())?;
    d.set_item("fault_names", fault_names(r.faults))?;
    Ok(d)
}

/// One quadrature encoder and a velocity estimator (§IV-C-2): feed edge timestamps, read
/// counts, angle and velocity once per control step.
#[pyclass(module = "switchblade", name = "EncoderEstimator")]
#[derive(Clone, Debug)]
pub struct PyEncoderEstimator {
    inner: AnyVelocityEstimator<f64>,
    kind: EstimatorKind,
}

#[pymethods]
impl PyEncoderEstimator {
    /// `kind`: "like-edge" (the paper's), "any-edge", "counts-per-step", "mt", "pll";
    /// `levels`: the channels' initial (A, B) levels (default both low).
    #[new]
    #[pyo3(signature = (kind = "like-edge", *, cpr = 360, clock_hz = 40_000_000, levels = None, pll_bandwidth = None))]
    fn new(kind: &str, cpr: u32, clock_hz: u64, levels: Option<(bool, bool)>, pll_bandwidth: Option<f64>) -> PyResult<Self> {
        let kind = parse_kind(kind)?;
        let config = EncoderConfig::new(cpr, clock_hz).map_err(errors::config)?;
        let (a, b) = levels.unwrap_or((false, false));
        let levels = Levels { a, b };
        let inner = match (kind, pll_bandwidth) {
            (EstimatorKind::Pll, Some(bw)) => {
                AnyVelocityEstimator::Pll(Pll::new(config, levels, bw).map_err(errors::config)?)
            }
            (_, Some(_)) => return Err(type_error("pll_bandwidth is only used with kind=\"pll\"")),
            (kind, None) => AnyVelocityEstimator::new(kind, config, levels),
        };
        Ok(Self { inner, kind })
    }
    /// The estimator's name ("like-edge", "any-edge", "counts/step", "M/T", "PLL").
    #[getter]
    fn kind(&self) -> &'static str {
        self.kind.name()
    }
    /// Cycles per revolution.
    #[getter]
    fn cpr(&self) -> u32 {
        self.inner.config().cpr()
    }
    /// Capture-clock frequency [Hz].
    #[getter]
    fn clock_hz(&self) -> u64 {
        self.inner.config().clock_hz()
    }
    /// Feeds one edge; raises EdgeError (state untouched) if it is rejected.
    fn push_edge(&mut self, channel: &str, rising: bool, tick: u64) -> PyResult<()> {
        let edge = Edge::new(parse_channel(channel)?, polarity(rising), tick);
        self.inner.push_edge(edge).map_err(errors::edge)
    }
    /// Feeds edges in order (channel 0 = A, 1 = B); returns how many were rejected (each is
    /// flagged in the next reading).
    fn push_edges(&mut self, channel: &Bound<'_, PyAny>, rising: &Bound<'_, PyAny>, tick: &Bound<'_, PyAny>) -> PyResult<usize> {
        let edges = edges_from(channel, rising, tick)?;
        Ok(edges.into_iter().filter(|e| self.inner.push_edge(*e).is_err()).count())
    }
    /// The reading at capture-clock time `now` [ticks]: counts, angle [rad], velocity
    /// [rad/s], edges, faults (bits) and fault_names.
    fn update<'py>(&mut self, py: Python<'py>, now: u64) -> PyResult<Bound<'py, PyDict>> {
        let r = self.inner.update(now);
        reading_dict(py, &r)
    }
    /// Feeds the edges (sorted by tick) and reads once at each of `update_ticks` (ascending),
    /// pushing before each reading the edges with tick ≤ that time. Returns a dict of arrays
    /// counts (int64), angle, velocity (float64), edges (uint32), faults (uint16), one per update.
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        channel: &Bound<'py, PyAny>,
        rising: &Bound<'py, PyAny>,
        tick: &Bound<'py, PyAny>,
        update_ticks: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let edges = edges_from(channel, rising, tick)?;
        let updates: Vec<u64> = column(update_ticks, "update_ticks")?;
        let mut est = self.inner.clone();
        let readings = py.detach(move || {
            let mut out = Vec::with_capacity(updates.len());
            let mut next = 0;
            for &now in &updates {
                while next < edges.len() && edges[next].tick <= now {
                    // A rejected edge is flagged in the reading; nothing else to do here.
                    let _ = est.push_edge(edges[next]);
                    next += 1;
                }
                out.push(est.update(now));
            }
            (out, est)
        });
        let (readings, est) = readings;
        self.inner = est;
        let d = PyDict::new(py);
        d.set_item("counts", to_array1(py, readings.iter().map(|r| r.counts).collect()))?;
        d.set_item("angle", to_array1(py, readings.iter().map(|r| r.angle).collect()))?;
        d.set_item("velocity", to_array1(py, readings.iter().map(|r| r.velocity).collect()))?;
        d.set_item("edges", to_array1(py, readings.iter().map(|r| r.edges).collect()))?;
        d.set_item("faults", to_array1(py, readings.iter().map(|r| r.faults.bits()).collect()))?;
        Ok(d)
    }
    fn __repr__(&self) -> String {
        format!("EncoderEstimator(kind={:?}, cpr={}, clock_hz={})", self.kind.name(), self.cpr(), self.clock_hz())
    }
}

fn edges_from(channel: &Bound<'_, PyAny>, rising: &Bound<'_, PyAny>, tick: &Bound<'_, PyAny>) -> PyResult<Vec<Edge>> {
    let ch: Vec<u8> = column(channel, "channel")?;
    let ri: Vec<bool> = column(rising, "rising")?;
    let ti: Vec<u64> = column(tick, "tick")?;
    if ch.len() != ri.len() || ch.len() != ti.len() {
        return Err(type_error(format!(
            "channel, rising and tick must have the same length, got {}, {} and {}",
            ch.len(),
            ri.len(),
            ti.len()
        )));
    }
    ch.iter()
        .zip(&ri)
        .zip(&ti)
        .map(|((&c, &r), &t)| {
            let channel = match c {
                0 => Channel::A,
                1 => Channel::B,
                other => return Err(value(format!("channel codes are 0 (A) and 1 (B), got {other}"))),
            };
            Ok(Edge::new(channel, polarity(r), t))
        })
        .collect()
}

/// Quadrature edges of an encoder following the shaft angle samples (t [s], angle [rad]),
/// with duty-cycle and phase imperfections (sensor model). Returns a dict: channel (uint8,
/// 0 = A, 1 = B), rising (bool), tick (uint64) and levels, the (A, B) levels at t[0].
#[pyfunction]
#[pyo3(signature = (t, angle, *, cpr = 360, clock_hz = 40_000_000, duty_a = 0.5, duty_b = 0.5, phase_b_deg = 90.0))]
#[allow(clippy::too_many_arguments)]
fn generate_edges<'py>(
    py: Python<'py>,
    t: &Bound<'py, PyAny>,
    angle: &Bound<'py, PyAny>,
    cpr: u32,
    clock_hz: u64,
    duty_a: f64,
    duty_b: f64,
    phase_b_deg: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let (t, angle) = (samples(t, "t")?, samples(angle, "angle")?);
    if t.len() != angle.len() || t.is_empty() {
        return Err(type_error(format!(
            "t and angle must be non-empty and of the same length, got {} and {}",
            t.len(),
            angle.len()
        )));
    }
    if !t.iter().all(|x| x.is_finite()) || t.windows(2).any(|w| w[1] < w[0]) {
        return Err(value("t must be non-decreasing and finite"));
    }
    let imperfections = EncoderImperfections { duty_a, duty_b, phase_b_deg };
    let mut generator = EdgeGenerator::new(cpr, clock_hz, imperfections).map_err(errors::config)?;
    let (levels, edges) = py.detach(move || {
        let levels = generator.start(t[0], angle[0]);
        let mut edges = Vec::new();
        for (&ti, &ai) in t.iter().zip(&angle).skip(1) {
            generator.advance(ti, ai, |e| edges.push(e));
        }
        (levels, edges)
    });
    let d = PyDict::new(py);
    d.set_item("channel", to_array1(py, edges.iter().map(|e| u8::from(e.channel == Channel::B)).collect()))?;
    d.set_item("rising", to_array1(py, edges.iter().map(|e| e.polarity == Polarity::Rising).collect()))?;
    d.set_item("tick", to_array1(py, edges.iter().map(|e| e.tick).collect()))?;
    d.set_item("levels", (levels.a, levels.b))?;
    Ok(d)
}

/// The complementary filter for θ (§IV-C-1).
#[pyclass(module = "switchblade", name = "ComplementaryFilter")]
#[derive(Clone, Copy, Debug)]
pub struct PyComplementaryFilter {
    inner: ComplementaryFilter<f64>,
}

#[pymethods]
impl PyComplementaryFilter {
    /// Crossover ω_c [rad/s] (paper 0.5), step h [s] (paper 0.01), gyro-bias gain k_b [1/s²].
    #[new]
    #[pyo3(signature = (crossover = 0.5, h = 0.01, bias_gain = 0.0))]
    fn new(crossover: f64, h: f64, bias_gain: f64) -> PyResult<Self> {
        ComplementaryFilter::with_bias_gain(crossover, h, bias_gain).map(|inner| Self { inner }).map_err(errors::config)
    }
    /// μ_GHP.
    #[getter]
    fn mu_ghp(&self) -> f64 {
        self.inner.mu_ghp()
    }
    /// μ_ALP.
    #[getter]
    fn mu_alp(&self) -> f64 {
        self.inner.mu_alp()
    }
    /// The current θ [rad].
    #[getter]
    fn theta(&self) -> f64 {
        self.inner.theta()
    }
    /// The current gyro-bias estimate [rad/s].
    #[getter]
    fn bias(&self) -> f64 {
        self.inner.bias()
    }
    /// One step: gyro rate [rad/s], accelerometer angle [rad]; returns θ [rad].
    fn update(&mut self, gyro: f64, accel_angle: f64) -> f64 {
        self.inner.update(gyro, accel_angle)
    }
    /// Many steps; returns θ per step.
    fn run<'py>(&mut self, py: Python<'py>, gyro: &Bound<'py, PyAny>, accel_angle: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (g, a) = (samples(gyro, "gyro")?, samples(accel_angle, "accel_angle")?);
        if g.len() != a.len() {
            return Err(type_error(format!("gyro and accel_angle lengths differ: {} and {}", g.len(), a.len())));
        }
        let out = g.iter().zip(&a).map(|(&g, &a)| self.inner.update(g, a)).collect();
        Ok(to_array1(py, out))
    }
}

/// The first-order low-pass of §IV-C-1 (backward Euler).
#[pyclass(module = "switchblade", name = "LowPass")]
#[derive(Clone, Copy, Debug)]
pub struct PyLowPass {
    inner: LowPass<f64>,
}

#[pymethods]
impl PyLowPass {
    /// Cutoff ω_c [rad/s], step h [s].
    #[new]
    fn new(cutoff: f64, h: f64) -> PyResult<Self> {
        LowPass::new(cutoff, h).map(|inner| Self { inner }).map_err(errors::config)
    }
    /// μ = h / (1/ω_c + h).
    #[getter]
    fn mu(&self) -> f64 {
        self.inner.mu()
    }
    /// The current output.
    #[getter]
    fn output(&self) -> f64 {
        self.inner.output()
    }
    /// One sample in, the new output out.
    fn update(&mut self, x: f64) -> f64 {
        self.inner.update(x)
    }
    /// Many samples; the outputs.
    fn run<'py>(&mut self, py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let x = samples(x, "x")?;
        let out = x.iter().map(|&v| self.inner.update(v)).collect();
        Ok(to_array1(py, out))
    }
}

/// θ, θ̇ from gyro and two-axis accelerometer (§IV-C-1), with sample validation.
#[pyclass(module = "switchblade", name = "InertialEstimator")]
#[derive(Clone, Copy, Debug)]
pub struct PyInertialEstimator {
    inner: InertialEstimator<f64>,
}

#[pymethods]
impl PyInertialEstimator {
    /// Defaults are the paper's (h = 0.01 s, 60 rad/s gyro low-pass, ω_c = 0.5 rad/s) and
    /// typical parts' full scales.
    #[new]
    #[pyo3(signature = (*, h = None, gyro_cutoff = None, crossover = None, bias_gain = None, gyro_range = None, accel_range = None, accel_min_norm = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        h: Option<f64>,
        gyro_cutoff: Option<f64>,
        crossover: Option<f64>,
        bias_gain: Option<f64>,
        gyro_range: Option<f64>,
        accel_range: Option<f64>,
        accel_min_norm: Option<f64>,
    ) -> PyResult<Self> {
        let d = InertialConfig::<f64>::default();
        let config = InertialConfig {
            h: h.unwrap_or(d.h),
            gyro_cutoff: gyro_cutoff.unwrap_or(d.gyro_cutoff),
            crossover: crossover.unwrap_or(d.crossover),
            bias_gain: bias_gain.unwrap_or(d.bias_gain),
            gyro_range: gyro_range.unwrap_or(d.gyro_range),
            accel_range: accel_range.unwrap_or(d.accel_range),
            accel_min_norm: accel_min_norm.unwrap_or(d.accel_min_norm),
        };
        InertialEstimator::new(config).map(|inner| Self { inner }).map_err(errors::config)
    }
    /// One sample: returns (theta [rad], thetad [rad/s], faults (bits)).
    fn update(&mut self, gyro: f64, accel_x: f64, accel_y: f64) -> (f64, f64, u16) {
        let e = self.inner.update(ImuSample { gyro, accel_x, accel_y });
        (e.theta, e.thetad, e.faults.bits())
    }
    /// Many samples: dict of arrays theta, thetad, faults (uint16).
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        gyro: &Bound<'py, PyAny>,
        accel_x: &Bound<'py, PyAny>,
        accel_y: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (g, ax, ay) = (samples(gyro, "gyro")?, samples(accel_x, "accel_x")?, samples(accel_y, "accel_y")?);
        if g.len() != ax.len() || g.len() != ay.len() {
            return Err(type_error("gyro, accel_x and accel_y must have the same length"));
        }
        let est: Vec<_> = (0..g.len())
            .map(|i| self.inner.update(ImuSample { gyro: g[i], accel_x: ax[i], accel_y: ay[i] }))
            .collect();
        let d = PyDict::new(py);
        d.set_item("theta", to_array1(py, est.iter().map(|e| e.theta).collect()))?;
        d.set_item("thetad", to_array1(py, est.iter().map(|e| e.thetad).collect()))?;
        d.set_item("faults", to_array1(py, est.iter().map(|e| e.faults.bits()).collect()))?;
        Ok(d)
    }
    /// Names of the IMU fault bits, in bit order.
    #[staticmethod]
    fn fault_names() -> Vec<&'static str> {
        ImuFaults::NAMED.iter().map(|(n, _)| *n).collect()
    }
}

/// Names of the encoder fault bits, in bit order.
#[pyfunction]
fn encoder_fault_names() -> Vec<&'static str> {
    EncoderFaults::NAMED.iter().map(|(n, _)| *n).collect()
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyEncoderEstimator>()?;
    m.add_class::<PyComplementaryFilter>()?;
    m.add_class::<PyLowPass>()?;
    m.add_class::<PyInertialEstimator>()?;
    m.add_function(wrap_pyfunction!(generate_edges, m)?)?;
    m.add_function(wrap_pyfunction!(encoder_fault_names, m)?)?;
    Ok(())
}
