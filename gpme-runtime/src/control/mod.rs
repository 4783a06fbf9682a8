//! Tracking controllers built on the reference dynamics: the paper's "tracking controllers ...
//! with minimum on-line computation". A reference run gives `q_r, qd_r, qdd_r` and the torques
//! the motion needs ([`Reference`]); a law adds feedback for what the model does not know
//! ([`Controller`]): [`FeedForwardPd`], [`ComputedTorque`] on the generated `M, h, g`, and
//! [`SlotineLi`] (passivity-based). Gains come from a natural frequency and damping per joint
//! ([`Gains`]). Allocation-free and `no_std`, so a tick can run in a fixed-rate loop.

mod law;
mod reference;

pub use law::{ComputedTorque, Controller, FeedForwardPd, Gains, OpenLoop, SlotineLi, UnderDamped};
pub use reference::{Reference, ReferenceError, ReferencePoint, Sampled};
