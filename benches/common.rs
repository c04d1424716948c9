//! Shared set-up of the benchmarks and the allocation test: the firmware path of one 100 Hz
//! step (encoder estimators + fusion + gain-scheduled controller with friction compensation), with
//! the paper's chain (`step`) or the Kalman filter (`step_kalman`).

#![allow(dead_code)]

use switchblade::control::schedule::PAPER_POINTS;
use switchblade::control::{
    Climb, Command, Controller, ControllerSettings, DesignSettings, Measurement, NormRule, Observer, ObserverSchedule,
    ObserverSettings, Reference, observer_design, schedule,
};
use switchblade::estim::encoder::{Channel, Edge, Polarity};
use switchblade::estim::{
    EncoderConfig, FusionConfig, ImuSample, Levels, LikeEdge, Real, SensorFusion, StictionDetector, VelocityEstimator,
};
use switchblade::model::Params;

/// Everything the firmware holds between steps.
pub struct FirmwareLoop<T: Real> {
    pub tread: LikeEdge<T>,
    pub motor: LikeEdge<T>,
    pub fusion: SensorFusion<T>,
    pub controller: Controller<T, PAPER_POINTS>,
    pub observer: Observer<T, PAPER_POINTS>,
    pub stiction: [StictionDetector; 2],
    pub reference: Reference<T>,
    tick: u64,
    phase: usize,
}

const KINDS: [(Channel, Polarity); 4] = [
    (Channel::A, Polarity::Rising),
    (Channel::B, Polarity::Rising),
    (Channel::A, Polarity::Falling),
    (Channel::B, Polarity::Falling),
];

impl<T: Real> FirmwareLoop<T> {
    /// The climb schedule at α* = 150° (five points), the paper's compensator, like-edge
    /// estimators on the tread shaft and tread motor.
    pub fn new() -> Self {
        let p = Params::<f64>::switchblade();
        let climb = Climb::new(&p, 150f64.to_radians(), 20).expect("climb is feasible");
        let (table, designs) =
            schedule::<f64, PAPER_POINTS>(&p, &climb, &DesignSettings::default(), NormRule::None).expect("design");
        let e = designs[2].equilibrium;
        let reference = Reference { x: e.state().map(|v| T::lit(v)), u: e.u.map(|v| T::lit(v)) };
        let observers = designs.map(|d| observer_design(&p, &d.equilibrium, 0.01, &ObserverSettings::default()).expect("observer design"));
        let observer = Observer::new(ObserverSchedule::from_designs(&observers, p.g()).cast());
        Self {
            tread: LikeEdge::new(EncoderConfig::tread_shaft(), Levels::default()),
            motor: LikeEdge::new(EncoderConfig::motor_shaft(), Levels::default()),
            fusion: SensorFusion::new(FusionConfig::default()).expect("default fusion"),
            controller: Controller::new(table.cast(), ControllerSettings::default()),
            observer,
            stiction: [StictionDetector::default(); 2],
            reference,
            tick: 0,
            phase: 0,
        }
    }

    /// The edges of one step from the capture interrupt: `n` forward edges on each encoder,
    /// evenly spaced over the 10 ms (400 000 ticks at 40 MHz).
    pub fn push_edges(&mut self, n: u64) {
        let dt = 400_000 / (n + 1);
        for i in 0..n {
            let (channel, polarity) = KINDS[self.phase % 4];
            let edge = Edge::new(channel, polarity, self.tick + dt * (i + 1));
            let _ = self.tread.push_edge(edge);
            let _ = self.motor.push_edge(edge);
            self.phase += 1;
        }
        self.tick += 400_000;
    }

    /// One control step at the current tick: encoder updates, IMU fusion, controller.
    pub fn step(&mut self, imu: ImuSample<T>) -> [T; 2] {
        let tread = self.tread.update(self.tick);
        let motor = self.motor.update(self.tick);
        let fused = self.fusion.update(imu, &tread, &motor, None);
        let cmd = self.controller.step(&fused.x, &self.reference);
        [cmd.u[0], cmd.u[1]]
    }
}

impl<T: Real> FirmwareLoop<T> {
    /// One control step with the Kalman filter: encoder updates, the observer's correction, the
    /// controller (or the safe command), the observer's prediction.
    pub fn step_kalman(&mut self, imu: ImuSample<T>) -> [T; 2] {
        let tread = self.tread.update(self.tick);
        let motor = self.motor.update(self.tick);
        let [a, b] = &mut self.stiction;
        let y = Measurement::from_sensors(&self.fusion, &imu, &tread, &motor, a, b);
        let est = self.observer.correct(&y, &self.reference);
        let cmd = if est.faults.safe_stop() { Command::safe() } else { self.controller.step(&est.x, &self.reference) };
        self.observer.predict(&cmd.u);
        [cmd.u[0], cmd.u[1]]
    }
}

/// An IMU sample of a chassis at angle θ, at rest.
pub fn imu<T: Real>(theta: f64) -> ImuSample<T> {
    ImuSample { gyro: T::lit(0.01), accel_x: T::lit(9.81 * theta.sin()), accel_y: T::lit(9.81 * theta.cos()) }
}
