//! What is solved and how, as plain data: the model with its forces ([`Problem`]) and the
//! integration settings ([`Settings`]). Neither holds state or workspace, so one problem can be
//! run with several settings, or from several states, without rebuilding anything.

use crate::drive::Drive;
use crate::lugre::LuGre;

/// How constraint drift is handled. The paper integrates without stabilisation.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Stabilization {
    #[default]
    None,
    /// `A qdd + b + 2 alpha dPhi/dt + beta^2 Phi = 0`.
    Baumgarte { alpha: f64, beta: f64 },
    /// After every step, Newton on the dependent coordinates to `Phi = 0`, then the dependent
    /// velocities from `dPhi/dt = 0`.
    Projection,
}

/// Which form of the equations gives `qdd`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Form {
    /// The GPME of eq. (12): projected rows plus constraint rows, one `N`-by-`N` solve.
    #[default]
    Projected,
    /// The multiplier form `[M A'; A 0][qdd; -lambda] = [F; -b]` (see [`crate::gpme`]): an
    /// independent check of eq. (12).
    Multipliers,
}

/// How the friction loop finds the normal forces (see `friction/` in this module).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum FrictionSolver {
    /// Newton's method where eq. (12) is projected ([`Form::Projected`]), falling back to the
    /// fixed-point loop where it does not converge within a few evaluations; the multiplier
    /// form always iterates the fixed point.
    #[default]
    Newton,
    /// Substitution with Aitken's relaxation, every iteration a solve of eq. (12).
    FixedPoint,
}

/// Integration settings. Defaults are the paper's: RK4 with `h = 1e-4 s` for 1 s, no
/// stabilisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Step (s).
    pub h: f64,
    /// End time (s). [`Simulation::run`](super::Simulation::run) ends exactly here: when
    /// `t_end` is not a whole number of steps `h` after the initial time, its last step is
    /// shortened (a remainder below `1e-9 h` counts as round-off, not as a step).
    pub t_end: f64,
    pub stabilization: Stabilization,
    pub form: Form,
    /// The friction loop stops when no normal force changes by more than
    /// `friction_tolerance * (1 + |f_n|)` between iterations, or (Newton's method) where a bound
    /// shows that the next iteration would find no greater change.
    pub friction_tolerance: f64,
    /// Iteration cap of the friction loop (of Newton's method, which gives up sooner, and of
    /// the fixed-point loop, each). Newton stops at a certified step only where the cap leaves
    /// it the iteration the step replaces, so a stage it reports as taking `k` needed a cap of
    /// `k + 1`.
    pub friction_max_iterations: usize,
    pub friction_solver: FrictionSolver,
    /// Tolerance of the position projection (max |Phi|).
    pub projection_tolerance: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            h: 1e-4,
            t_end: 1.0,
            stabilization: Stabilization::None,
            form: Form::Projected,
            friction_tolerance: 1e-10,
            friction_max_iterations: 100,
            friction_solver: FrictionSolver::Newton,
            projection_tolerance: 1e-12,
        }
    }
}

/// A model with its drives, optional friction and extra forces.
#[derive(Clone, Copy, Debug)]
pub struct Problem<'a, Mo, E, const N: usize> {
    pub model: &'a Mo,
    pub drives: [Drive; N],
    /// LuGre parameters per joint; `None` runs without friction.
    pub friction: Option<[LuGre; N]>,
    pub extra: E,
}
