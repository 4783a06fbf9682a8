//! gpme: reference dynamics of serial manipulators.
//!
//! `gpme_model!` turns a Denavit-Hartenberg table, link inertia, points and programmed
//! constraints into flat, allocation-free Rust for the terms of the generalised programmed motion
//! equations (GPME) of the reference-dynamics method: the mass matrix
//! `M`, velocity terms `h`, gravity `g`, constraint rows `A` and convective terms `b`, point
//! Jacobians and drifts, energies and Newton-Euler joint wrenches.
#![cfg_attr(not(feature = "std"), no_std)]

pub use gpme_derive::gpme_model;
pub use gpme_runtime as runtime;
pub use gpme_runtime::{Model, ModelInfo, PointKinematics, Terms, Wrench};
