//! Concrete `f32`/`f64` instantiations, compiled only with the `mono-check` feature, so the
//! thumbv7em build check generates machine code for the firmware step and the design path in
//! both scalar types.

use crate::{Command, Controller, Design, DesignError, DesignSettings, Estimate, Measurement, Observer, Reference};
use sb_model::Input;
use sb_model::{Equilibrium, Params, State};

macro_rules! mono {
    ($t:ty, $step:ident, $design:ident, $observe:ident) => {
        /// The observer's two calls around the step, with the paper's five-point schedule.
        pub fn $observe(o: &mut Observer<$t, 5>, y: &Measurement<$t>, r: &Reference<$t>, u: &Input<$t>) -> Estimate<$t> {
            let e = o.correct(y, r);
            o.predict(u);
            e
        }
        /// The firmware step with the paper's five-point schedule.
        pub fn $step(c: &mut Controller<$t, 5>, x: &State<$t>, r: &Reference<$t>) -> Command<$t> {
            c.step(x, r)
        }
        /// The design path.
        ///
        /// # Errors
        /// As [`crate::design`].
        pub fn $design(p: &Params<$t>, e: &Equilibrium<$t>) -> Result<Design<$t>, DesignError> {
            crate::design(p, e, &DesignSettings::default())
        }
    };
}
mono!(f32, step_f32, design_f32, observe_f32);
mono!(f64, step_f64, design_f64, observe_f64);

/// The transfer law's step (issue 16) around the five-point edge controller, f32 and f64.
pub fn transfer_step_f32(
    t: &mut crate::transfer::Transfer<f32, 16, Controller<f32, 5>, fn(f32, &Reference<f32>) -> Reference<f32>>,
    x: &State<f32>,
    r: &Reference<f32>,
) -> Command<f32> {
    crate::Law::step(t, x, r)
}

/// See [`transfer_step_f32`].
pub fn transfer_step_f64(
    t: &mut crate::transfer::Transfer<f64, 16, Controller<f64, 5>, fn(f64, &Reference<f64>) -> Reference<f64>>,
    x: &State<f64>,
    r: &Reference<f64>,
) -> Command<f64> {
    crate::Law::step(t, x, r)
}

/// The approach's step (issue 16): the floor controller, then the transfer, f32 and f64.
pub type ApproachF32 = crate::approach::Approach<
    f32,
    Controller<f32, 1>,
    crate::transfer::Transfer<f32, 16, Controller<f32, 5>, fn(f32, &Reference<f32>) -> Reference<f32>>,
    fn(f32) -> Reference<f32>,
>;
/// See [`ApproachF32`].
pub type ApproachF64 = crate::approach::Approach<
    f64,
    Controller<f64, 1>,
    crate::transfer::Transfer<f64, 16, Controller<f64, 5>, fn(f64, &Reference<f64>) -> Reference<f64>>,
    fn(f64) -> Reference<f64>,
>;

/// [`ApproachF32`]'s step.
pub fn approach_step_f32(a: &mut ApproachF32, x: &State<f32>, r: &Reference<f32>) -> Command<f32> {
    crate::Law::step(a, x, r)
}

/// [`ApproachF64`]'s step.
pub fn approach_step_f64(a: &mut ApproachF64, x: &State<f64>, r: &Reference<f64>) -> Command<f64> {
    crate::Law::step(a, x, r)
}

/// The staircase's edge → arc → face hand-overs (issue 16), f32.
pub type StepChainF32 = crate::handover::HandOver<
    f32,
    Controller<f32, 5>,
    crate::handover::HandOver<f32, Controller<f32, 5>, crate::handover::OnSupport<Controller<f32, 1>>>,
>;
/// See [`StepChainF32`].
pub type StepChainF64 = crate::handover::HandOver<
    f64,
    Controller<f64, 5>,
    crate::handover::HandOver<f64, Controller<f64, 5>, crate::handover::OnSupport<Controller<f64, 1>>>,
>;

/// [`StepChainF32`]'s step.
pub fn step_chain_f32(c: &mut StepChainF32, x: &State<f32>, r: &Reference<f32>) -> Command<f32> {
    crate::Law::step(c, x, r)
}

/// [`StepChainF64`]'s step.
pub fn step_chain_f64(c: &mut StepChainF64, x: &State<f64>, r: &Reference<f64>) -> Command<f64> {
    crate::Law::step(c, x, r)
}

/// The step chain watched as a sequence of three phases (issue 16), f32.
pub fn step_sequence_f32(s: &mut crate::sequence::Sequence<f32, StepChainF32, 3>, x: &State<f32>, r: &Reference<f32>) -> Command<f32> {
    crate::Law::step(s, x, r)
}

/// See [`step_sequence_f32`].
pub fn step_sequence_f64(s: &mut crate::sequence::Sequence<f64, StepChainF64, 3>, x: &State<f64>, r: &Reference<f64>) -> Command<f64> {
    crate::Law::step(s, x, r)
}
