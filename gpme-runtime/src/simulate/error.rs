//! [`SimError`]: a small `Copy` enum with fields rather than a boxed error, so that it works
//! without `std` and does not allocate in the step loop.

use crate::gpme::GpmeError;
use crate::state::State;

/// Why a run stopped early. Every variant carries the time and the last good state; the
/// recorder keeps the trajectory up to there.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum SimError<const N: usize> {
    /// `K_dc` or the assembled system became singular.
    Singular { t: f64, reason: GpmeError, last: State<N> },
    /// A derivative or the new state is not finite.
    NonFinite { t: f64, last: State<N> },
    /// The friction loop did not converge within the cap: `change` is the last relative change
    /// of the normal forces.
    FrictionNotConverged { t: f64, iterations: usize, change: f64, last: State<N> },
    /// Newton on the dependent coordinates did not converge (initial conditions or projection).
    ConstraintsNotSatisfied { t: f64, residual: f64, last: State<N> },
    /// Settings that cannot be integrated (non-positive or non-finite step or end time).
    BadSettings,
}

impl<const N: usize> core::fmt::Display for SimError<N> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            SimError::Singular { t, reason, .. } => write!(
                f,
                "at t = {t:.6} s: {}",
                match reason {
                    GpmeError::SingularKdc => "K_dc is singular: the dependent coordinates are not determined by the constraints",
                    GpmeError::SingularSystem => "the equations of motion are singular (rank-deficient constraints)",
                }
            ),
            SimError::NonFinite { t, .. } => write!(f, "at t = {t:.6} s: the state is no longer finite"),
            SimError::FrictionNotConverged { t, iterations, change, .. } => write!(
                f,
                "at t = {t:.6} s: the friction loop did not converge in {iterations} iterations (last change {change:.3e}): no motion satisfies friction and constraints together"
            ),
            SimError::ConstraintsNotSatisfied { t, residual, .. } => {
                write!(f, "at t = {t:.6} s: cannot satisfy the constraints (residual {residual:.3e})")
            }
            SimError::BadSettings => write!(f, "the step and the end time must be positive and finite"),
        }
    }
}

#[cfg(feature = "std")]
impl<const N: usize> std::error::Error for SimError<N> {}
