//! [`SimError`]: a small `Copy` enum with fields rather than a boxed error, so that it works
//! without `std` and does not allocate in the step loop.

use crate::gpme::GpmeError;
use crate::state::State;

/// How many iterations back the friction loop looks to tell divergence from slow convergence
/// (see [`SimError::FrictionNotConverged`]).
pub const FRICTION_TREND_WINDOW: usize = 10;

/// Why a run stopped early.
///
/// Every run-stopping variant carries `t`, the time of the last completed step, `last`, the
/// state at `t` (the state the failed step started from), and `stage_t`, the time of the RK4
/// stage where the failure was observed (`t <= stage_t <= t + h`). Only `last` is a state the
/// integrator produced and accepted; the stage state is an intermediate RK4 point and is not
/// reported as a result. When `stage_t > t` the recorder's last sample is the one at `t`; when
/// the first stage failed (`stage_t == t`) no sample could be built at `t` and the recorder ends
/// one step earlier. [`Simulation::evaluate`](super::Simulation::evaluate) on its own reports the
/// state it was given, with `t == stage_t`; [`consistent_initial_state`](super::consistent_initial_state)
/// reports the guess it was given.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum SimError<const N: usize> {
    /// A factorisation met a pivot below [`crate::linalg::PIVOT_TOLERANCE`] of its matrix's
    /// largest entry (`K_dc`, the projected eq. (12), or the multipliers' `A A'`), or `K_dc`'s
    /// condition number exceeds its inverse ([`crate::gpme::Gpme::factor`]).
    Singular { t: f64, stage_t: f64, reason: GpmeError, last: State<N> },
    /// A derivative or the new state is not finite.
    NonFinite { t: f64, stage_t: f64, last: State<N> },
    /// The friction loop reached its iteration cap. `change` is the relative change of the
    /// normal forces at the last iteration; `grew` says whether it was larger than
    /// [`FRICTION_TREND_WINDOW`] iterations earlier (at the first iteration, when there were
    /// fewer). The message calls the loop diverged or oscillating when it grew or when `change`
    /// is at least 1 (the normal forces still moving by their own size per iteration, whatever
    /// their trend), and else still converging, too slowly for the cap.
    FrictionNotConverged { t: f64, stage_t: f64, iterations: usize, change: f64, grew: bool, last: State<N> },
    /// Newton on the dependent coordinates did not reach the tolerance (initial conditions or
    /// projection): `residual` is the last max |Phi|.
    ConstraintsNotSatisfied { t: f64, stage_t: f64, residual: f64, last: State<N> },
    /// Settings that cannot be integrated (non-positive or non-finite step, non-finite end time
    /// or one before the initial time).
    BadSettings,
    /// The model's time law has numbers it cannot be run with (see [`crate::TimeLaw::validate`]).
    BadTimeLaw(crate::TimeLawError),
}

impl<const N: usize> SimError<N> {
    /// The same failure, observed in a stage of the step that starts at `start`: `t` and `last`
    /// become the step's start, `stage_t` keeps the time where it was observed.
    pub(super) fn in_step_from(self, start: &State<N>) -> Self {
        let (t, last) = (start.t, *start);
        match self {
            SimError::Singular { stage_t, reason, .. } => SimError::Singular { t, stage_t, reason, last },
            SimError::NonFinite { stage_t, .. } => SimError::NonFinite { t, stage_t, last },
            SimError::FrictionNotConverged { stage_t, iterations, change, grew, .. } => {
                SimError::FrictionNotConverged { t, stage_t, iterations, change, grew, last }
            }
            SimError::ConstraintsNotSatisfied { stage_t, residual, .. } => {
                SimError::ConstraintsNotSatisfied { t, stage_t, residual, last }
            }
            SimError::BadSettings => SimError::BadSettings,
            SimError::BadTimeLaw(e) => SimError::BadTimeLaw(e),
        }
    }
}

impl<const N: usize> core::fmt::Display for SimError<N> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let at = |f: &mut core::fmt::Formatter<'_>, t: f64, stage_t: f64| {
            write!(f, "stopped in the step from t = {t:.6} s (last completed), at the stage t = {stage_t:.6} s: ")
        };
        match self {
            SimError::Singular { t, stage_t, reason, .. } => {
                at(f, *t, *stage_t)?;
                f.write_str(match reason {
                    GpmeError::SingularKdc => {
                        "K_dc was singular to working precision (the dependent coordinates cannot be solved for here)"
                    }
                    GpmeError::SingularSystem => {
                        "the assembled equations of motion were singular to working precision (rank-deficient constraint rows or mass matrix)"
                    }
                    GpmeError::SingularMultipliers => {
                        "A A' was singular to working precision, so the constraint multipliers are not determined"
                    }
                    GpmeError::Split => {
                        "the model's split does not name N - M independent and M dependent coordinates, each once"
                    }
                })
            }
            SimError::NonFinite { t, stage_t, .. } => {
                at(f, *t, *stage_t)?;
                f.write_str("a derivative or the new state was not finite")
            }
            SimError::FrictionNotConverged { t, stage_t, iterations, change, grew, .. } => {
                at(f, *t, *stage_t)?;
                let diverging = *grew || *change >= 1.0;
                write!(
                    f,
                    "the friction loop stopped at its cap of {iterations} iterations with relative change {change:.3e} in the normal forces, which {} over the last {} iterations ({})",
                    if *grew { "grew" } else { "did not grow" },
                    FRICTION_TREND_WINDOW.min(iterations.saturating_sub(1)),
                    if diverging { "the iteration diverged or oscillated" } else { "converging too slowly for the cap" }
                )
            }
            SimError::ConstraintsNotSatisfied { t, stage_t, residual, .. } => {
                at(f, *t, *stage_t)?;
                write!(
                    f,
                    "Newton on the dependent coordinates stopped at max |Phi| = {residual:.3e}, above the tolerance"
                )
            }
            SimError::BadSettings => write!(
                f,
                "the step must be positive and finite, and the end time finite and not before the initial time"
            ),
            SimError::BadTimeLaw(e) => write!(f, "the model's time law cannot be run: {e}"),
        }
    }
}

#[cfg(feature = "std")]
impl<const N: usize> std::error::Error for SimError<N> {}
