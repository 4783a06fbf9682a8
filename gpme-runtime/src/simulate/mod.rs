//! Integration of the programmed motion: eq. (12) with drives and LuGre friction, classical RK4
//! with a fixed step over the state `(q, qd, z)`.
//!
//! The problem is plain data ([`Problem`]), the settings are `Copy` ([`Settings`]), the state is
//! passed in and out ([`State`](crate::State)); [`Simulation`] holds only workspace. Nothing here
//! allocates. One file per algorithm:
//!
//! | file | what |
//! |---|---|
//! | `problem.rs` | [`Problem`], [`Settings`], [`Form`], [`FrictionSolver`], [`Stabilization`]: plain data |
//! | `rhs.rs` | the right-hand side at one state ([`Simulation::evaluate`]) |
//! | `friction/` | the loop on the normal forces: Newton's method, and the fixed point |
//! | `rk4.rs` | [`Simulation`], the RK4 step and the run loop |
//! | `stabilize.rs` | Baumgarte terms, [`project`], [`consistent_initial_state`] |
//! | `error.rs` | [`SimError`] |

mod error;
mod friction;
mod problem;
mod rhs;
mod rk4;
mod stabilize;

pub use error::{SimError, FRICTION_TREND_WINDOW};
pub use problem::{Form, FrictionSolver, Problem, Settings, Stabilization};
pub use rk4::Simulation;
pub use stabilize::{consistent_initial_state, project};

fn finite<const N: usize>(x: &[f64; N]) -> bool {
    x.iter().all(|v| v.is_finite())
}
