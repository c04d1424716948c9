//! Concrete `f32`/`f64` instantiations, compiled only with the `mono-check` feature, so the
//! thumbv7em build check generates machine code for the estimators in both scalar types.

use crate::{
    EncoderReading, FusedState, ImuSample, LikeEdge, SensorFusion, VelocityEstimator,
    encoder::Edge,
};

macro_rules! mono {
    ($t:ty, $edge:ident, $update:ident, $fuse:ident) => {
        /// Pushes one edge into the like-edge estimator (the capture interrupt).
        ///
        /// # Errors
        /// As [`VelocityEstimator::push_edge`].
        pub fn $edge(e: &mut LikeEdge<$t>, edge: Edge) -> Result<(), crate::EdgeError> {
            e.push_edge(edge)
        }
        /// One control step of the like-edge estimator.
        pub fn $update(e: &mut LikeEdge<$t>, now: u64) -> EncoderReading<$t> {
            e.update(now)
        }
        /// One step of the sensor fusion.
        pub fn $fuse(
            f: &mut SensorFusion<$t>,
            imu: ImuSample<$t>,
            tread: &EncoderReading<$t>,
            motor: &EncoderReading<$t>,
        ) -> FusedState<$t> {
            f.update(imu, tread, motor, None)
        }
    };
}
mono!(f32, push_edge_f32, like_edge_update_f32, fuse_f32);
mono!(f64, push_edge_f64, like_edge_update_f64, fuse_f64);

/// The capture ISR's push into a 64-slot edge queue.
pub fn edge_queue_push(p: &mut crate::edge_queue::EdgeProducer<'_>, edge: Edge) -> bool {
    p.push(edge)
}

/// The control task's drain of an edge queue into the f32 like-edge estimator.
pub fn edge_queue_drain(c: &mut crate::edge_queue::EdgeConsumer<'_>, e: &mut LikeEdge<f32>) -> crate::edge_queue::Drained {
    c.drain_into(e)
}

/// A queue in a `static`, as firmware holds it.
pub static EDGE_QUEUE_SIZE: usize = core::mem::size_of::<crate::edge_queue::EdgeQueue<64>>();
