//! Runtime of gpme: the [`Model`] trait that generated models implement, the math shims their
//! code calls, the reference dynamics (eq. 12 of the paper with drives and LuGre friction,
//! integrated by RK4), and an independent numeric path over a run-time D-H chain.
#![cfg_attr(not(feature = "std"), no_std)]

pub mod drive;
#[cfg(feature = "std")]
pub mod eval;
pub mod gpme;
pub mod linalg;
pub mod lugre;
pub mod math;
mod model;
#[cfg(feature = "std")]
pub mod numeric;
pub mod record;
pub mod simulate;
pub mod state;

pub use drive::{Drive, Forces, Profile};
pub use lugre::LuGre;
pub use model::{
    Convention, JointKind, Model, ModelInfo, OpCounts, ParamInfo, PointInfo, PointKinematics, Terms, UnknownParam,
    Wrench,
};
#[cfg(feature = "std")]
pub use record::VecRecorder;
pub use record::{PointMotion, Recorder, Sample, Summary};
pub use simulate::{consistent_initial_state, Form, Problem, Settings, SimError, Simulation, Stabilization};
pub use state::{RightHandSide, State};
