//! Runtime of gpme: the [`Model`] trait that generated models implement, the math shims their
//! code calls, the reference dynamics (eq. 12 of the paper with drives and LuGre friction,
//! integrated by RK4), and an independent numeric path over a run-time D-H chain.
//!
//! Each module uses only modules further down this table, so there are no import cycles:
//!
//! | module | what |
//! |---|---|
//! | [`control`] | tracking controllers on the reference: references, feed-forward PD, computed torque, Slotine-Li |
//! | `numeric`, `eval` (`std`) | the numeric path; one evaluation of every term, any size |
//! | [`simulate`] | one right-hand side, the friction loop, RK4, stabilisation and initial conditions |
//! | [`record`] | samples of a run, recorders, the run's summary |
//! | [`state`] | the integrated state and the right-hand side at a state |
//! | [`gpme`] | eq. (11) (`K_dc`, `D`) and eq. (12), and the multiplier form |
//! | [`drive`], [`lugre`] | applied forces: drives, user forces, LuGre friction (eq. 6-8) |
//! | `model` | the [`Model`] trait and the types generated code writes into |
//! | [`time_law`] | time laws `s(t)` of timed patterns (a model holds one) |
//! | [`linalg`], [`math`], [`cpu`] | fixed-size LU and `L P L'`; float functions from `std` or `libm`; whether the CPU has AVX2 |
#![cfg_attr(not(feature = "std"), no_std)]

pub mod control;
pub mod cpu;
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
pub mod time_law;

/// Task patterns (line, circle, ellipse, helix, a held axis) as equations over any scalar.
pub use gpme_pattern as pattern;

pub use drive::{Drive, Forces, Profile};
pub use lugre::LuGre;
pub use model::{
    fixed_split, Convention, FixedSplit, JointKind, Model, ModelInfo, NormalForceMap, OpCounts, ParamInfo, PointInfo,
    PointKinematics, Projected, Terms, UnknownParam, Untimed, Wrench,
};
#[cfg(feature = "std")]
pub use record::VecRecorder;
pub use record::{PointMotion, Recorder, Sample, Summary};
pub use simulate::{
    consistent_initial_state, Form, FrictionSolver, Problem, Settings, SimError, Simulation, Stabilization,
};
pub use state::{RightHandSide, Stage, State};
pub use time_law::{NotALawParam, PathParameter, TimeLaw, TimeLawError};
