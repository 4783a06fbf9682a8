//! Runtime of gpme: the [`Model`] trait that generated models implement, the math shims their
//! code calls, and an independent numeric path over a run-time D-H chain.
#![cfg_attr(not(feature = "std"), no_std)]

#[cfg(feature = "std")]
pub mod eval;
pub mod math;
mod model;
#[cfg(feature = "std")]
pub mod numeric;

pub use model::{
    JointKind, Model, ModelInfo, OpCounts, ParamInfo, PointInfo, PointKinematics, Terms, UnknownParam, Wrench,
};
