//! Integration of the programmed motion: eq. (12) with drives and LuGre friction, classical RK4
//! with a fixed step over the state `(q, qd, z)`.
//!
//! The problem is plain data ([`Problem`]), the settings are `Copy` ([`Settings`]), the state is
//! passed in and out ([`State`]); [`Simulation`] holds only workspace. Nothing here allocates.

use crate::drive::{Drive, Forces};
use crate::gpme::{self, Gpme, GpmeError, Split};
use crate::lugre::LuGre;
use crate::record::{Recorder, Sample};
use crate::state::{RightHandSide, State};
use crate::{Model, Terms};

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
    /// `[M A'; A 0][qdd; -lambda] = [F; -b]`.
    Multipliers,
}

/// Integration settings. Defaults are the paper's: RK4 with `h = 1e-4 s` for 1 s, no
/// stabilisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Step (s).
    pub h: f64,
    /// End time (s).
    pub t_end: f64,
    pub stabilization: Stabilization,
    pub form: Form,
    /// The friction loop stops when no normal force changes by more than
    /// `friction_tolerance * (1 + |f_n|)` between iterations.
    pub friction_tolerance: f64,
    /// Iteration cap of the friction loop.
    pub friction_max_iterations: usize,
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

/// Workspace of a run: the warm start of the friction loop and the run's statistics.
#[derive(Clone, Copy, Debug)]
pub struct Simulation<const N: usize, const M: usize> {
    pub settings: Settings,
    warm_normal_force: [f64; N],
    pub max_friction_iterations: usize,
    pub steps: usize,
}

fn finite<const N: usize>(x: &[f64; N]) -> bool {
    x.iter().all(|v| v.is_finite())
}

impl<const N: usize, const M: usize> Simulation<N, M> {
    pub fn new(settings: Settings) -> Self {
        Simulation { settings, warm_normal_force: [0.0; N], max_friction_iterations: 0, steps: 0 }
    }

    /// The right-hand side at `s`: `qdd` from eq. (12) with friction resolved by fixed-point
    /// iteration on the normal forces.
    pub fn evaluate<Mo: Model<N, M>, E: Forces<N>>(
        &mut self,
        p: &Problem<Mo, E, N>,
        s: &State<N>,
    ) -> Result<RightHandSide<N, M>, SimError<N>> {
        let model = p.model;
        let info = model.info();
        let split = Split { independent: info.independent, dependent: info.dependent };
        let mut terms = Terms::<N, M>::default();
        model.terms(&s.q, &s.qd, s.t, &mut terms);
        let mut bias = terms.b;
        if let Stabilization::Baumgarte { alpha, beta } = self.settings.stabilization {
            let (mut phi, mut a, mut phi_t) = ([0.0; M], [[0.0; N]; M], [0.0; M]);
            model.constraints(&s.q, s.t, &mut phi);
            model.constraint_jacobian(&s.q, s.t, &mut a, &mut phi_t);
            for k in 0..M {
                let rate = gpme::dot(&a[k], &s.qd) + phi_t[k];
                bias[k] += 2.0 * alpha * rate + beta * beta * phi[k];
            }
        }
        let mut applied = [0.0; N];
        for j in 0..N {
            applied[j] = p.drives[j].force(s.t, s.q[j], s.qd[j]);
        }
        p.extra.add(s.t, &s.q, &s.qd, &mut applied);
        let (mut mu, mut zdot) = ([0.0; N], [0.0; N]);
        if let Some(fr) = &p.friction {
            for j in 0..N {
                (mu[j], zdot[j]) = fr[j].coefficient(s.qd[j], s.z[j]);
            }
        }
        let gpme_sys = match self.settings.form {
            Form::Projected => {
                Some(Gpme::assemble(&terms, split).map_err(|reason| SimError::Singular { t: s.t, reason, last: *s })?)
            }
            Form::Multipliers => None,
        };
        let solve = |friction: &[f64; N]| -> Result<[f64; N], SimError<N>> {
            let mut f = [0.0; N];
            for j in 0..N {
                f[j] = applied[j] + friction[j] - terms.coriolis[j] - terms.gravity[j];
            }
            match &gpme_sys {
                Some(g) => Ok(g.solve(split, &f, &bias)),
                None => gpme::multiplier_form(&terms, &f, &bias)
                    .map(|(qdd, _)| qdd)
                    .map_err(|reason| SimError::Singular { t: s.t, reason, last: *s }),
            }
        };
        let mut friction = [0.0; N];
        let mut normal = self.warm_normal_force;
        let mut iterations = 0;
        let (mut force0, mut force1) = ([[0.0; 3]; N], [[[0.0; N]; 3]; N]);
        let (mut relaxation, mut previous_residual) = (1.0f64, [0.0; N]);
        let mut qdd;
        match &p.friction {
            None => qdd = solve(&friction)?,
            Some(fr) => loop {
                if iterations == 0 {
                    model.joint_force_map(&s.q, &s.qd, &mut force0, &mut force1);
                }
                for j in 0..N {
                    friction[j] = fr[j].force(mu[j], normal[j]);
                }
                qdd = solve(&friction)?;
                iterations += 1;
                let mut f_new = [0.0; N];
                let mut change = 0.0f64;
                for j in 0..N {
                    let fx = force0[j][0] + gpme::dot(&force1[j][0], &qdd);
                    let fy = force0[j][1] + gpme::dot(&force1[j][1], &qdd);
                    f_new[j] = crate::math::sqrt(fx * fx + fy * fy);
                    change = change.max((f_new[j] - normal[j]).abs() / (1.0 + f_new[j].abs()));
                }
                if !change.is_finite() || !finite(&qdd) {
                    return Err(SimError::NonFinite { t: s.t, last: *s });
                }
                if change <= self.settings.friction_tolerance {
                    normal = f_new;
                    break;
                }
                // Plain substitution oscillates or diverges when friction feeds back strongly on
                // the normal forces: Aitken's dynamic relaxation (as in partitioned
                // fluid-structure coupling) scales each update by a factor fitted to the last
                // two residuals r = f_n(new) - f_n.
                let mut r = [0.0; N];
                for j in 0..N {
                    r[j] = f_new[j] - normal[j];
                }
                if iterations > 1 {
                    let (mut num, mut den) = (0.0, 0.0);
                    for j in 0..N {
                        let dr = r[j] - previous_residual[j];
                        num += previous_residual[j] * dr;
                        den += dr * dr;
                    }
                    if den > 0.0 {
                        relaxation = (-relaxation * num / den).clamp(-2.0, 2.0);
                    }
                }
                previous_residual = r;
                for j in 0..N {
                    normal[j] += relaxation * r[j];
                }
                if iterations >= self.settings.friction_max_iterations {
                    return Err(SimError::FrictionNotConverged { t: s.t, iterations, change, last: *s });
                }
            },
        }
        if !finite(&qdd) || !finite(&zdot) {
            return Err(SimError::NonFinite { t: s.t, last: *s });
        }
        self.warm_normal_force = normal;
        self.max_friction_iterations = self.max_friction_iterations.max(iterations);
        Ok(RightHandSide {
            terms,
            qdd,
            zdot,
            friction,
            normal_force: normal,
            applied,
            bias,
            friction_iterations: iterations,
        })
    }

    /// One RK4 step from `s`; returns the new state and the evaluation at `s` (its first stage).
    pub fn step<Mo: Model<N, M>, E: Forces<N>>(
        &mut self,
        p: &Problem<Mo, E, N>,
        s: &State<N>,
    ) -> Result<(State<N>, RightHandSide<N, M>), SimError<N>> {
        let h = self.settings.h;
        let k1 = self.evaluate(p, s)?;
        let stage = |d: &RightHandSide<N, M>, dqd: &[f64; N], c: f64| {
            let mut x = *s;
            x.t = s.t + c;
            for j in 0..N {
                x.q[j] = s.q[j] + c * dqd[j];
                x.qd[j] = s.qd[j] + c * d.qdd[j];
                x.z[j] = s.z[j] + c * d.zdot[j];
            }
            x
        };
        let s2 = stage(&k1, &s.qd, h / 2.0);
        let k2 = self.evaluate(p, &s2)?;
        let s3 = stage(&k2, &s2.qd, h / 2.0);
        let k3 = self.evaluate(p, &s3)?;
        let s4 = stage(&k3, &s3.qd, h);
        let k4 = self.evaluate(p, &s4)?;
        let mut next = *s;
        next.t = s.t + h;
        for j in 0..N {
            next.q[j] = s.q[j] + h / 6.0 * (s.qd[j] + 2.0 * s2.qd[j] + 2.0 * s3.qd[j] + s4.qd[j]);
            next.qd[j] = s.qd[j] + h / 6.0 * (k1.qdd[j] + 2.0 * k2.qdd[j] + 2.0 * k3.qdd[j] + k4.qdd[j]);
            next.z[j] = s.z[j] + h / 6.0 * (k1.zdot[j] + 2.0 * k2.zdot[j] + 2.0 * k3.zdot[j] + k4.zdot[j]);
        }
        if !finite(&next.q) || !finite(&next.qd) || !finite(&next.z) {
            return Err(SimError::NonFinite { t: s.t, last: *s });
        }
        if self.settings.stabilization == Stabilization::Projection {
            project(p.model, &mut next, self.settings.projection_tolerance)
                .map_err(|residual| SimError::ConstraintsNotSatisfied { t: next.t, residual, last: *s })?;
        }
        self.steps += 1;
        Ok((next, k1))
    }

    /// Integrates from `initial` to `settings.t_end`, recording every step and the end state.
    /// On error the recorder holds the trajectory up to the last good state.
    pub fn run<Mo: Model<N, M>, E: Forces<N>, R: Recorder<N, M>>(
        &mut self,
        p: &Problem<Mo, E, N>,
        initial: State<N>,
        recorder: &mut R,
    ) -> Result<State<N>, SimError<N>> {
        let (h, t_end) = (self.settings.h, self.settings.t_end);
        if !(h > 0.0 && h.is_finite() && t_end >= 0.0 && t_end.is_finite()) {
            return Err(SimError::BadSettings);
        }
        let steps = libm::round(t_end / h) as usize;
        let mut s = initial;
        for k in 0..steps {
            let (next, eval) = self.step(p, &s)?;
            recorder.record(p.model, &Sample::new(p.model, &s, &eval));
            s = next;
            s.t = (k + 1) as f64 * h;
        }
        let eval = self.evaluate(p, &s)?;
        recorder.record(p.model, &Sample::new(p.model, &s, &eval));
        Ok(s)
    }
}

/// Newton on the dependent coordinates to `Phi = 0`, then dependent velocities from
/// `A qd + phi_t = 0`. Returns the final residual on failure.
pub fn project<const N: usize, const M: usize, Mo: Model<N, M>>(
    model: &Mo,
    s: &mut State<N>,
    tolerance: f64,
) -> Result<(), f64> {
    let info = model.info();
    let (ind, dep) = (info.independent, info.dependent);
    let split = Split { independent: ind, dependent: dep };
    let (mut phi, mut a, mut phi_t) = ([0.0; M], [[0.0; N]; M], [0.0; M]);
    let mut residual = f64::INFINITY;
    for _ in 0..50 {
        model.constraints(&s.q, s.t, &mut phi);
        residual = phi.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if !residual.is_finite() {
            return Err(residual);
        }
        model.constraint_jacobian(&s.q, s.t, &mut a, &mut phi_t);
        if residual <= tolerance {
            break;
        }
        let lu = gpme::factor_kdc(&a, split).map_err(|_| residual)?;
        let mut dx = phi;
        lu.solve(&mut dx);
        for (l, &j) in dep.iter().enumerate() {
            s.q[j] -= dx[l];
        }
    }
    if residual > tolerance {
        return Err(residual);
    }
    let lu = gpme::factor_kdc(&a, split).map_err(|_| residual)?;
    let mut rhs = [0.0; M];
    for k in 0..M {
        rhs[k] = -phi_t[k] - ind.iter().map(|&i| a[k][i] * s.qd[i]).sum::<f64>();
    }
    lu.solve(&mut rhs);
    for (l, &j) in dep.iter().enumerate() {
        s.qd[j] = rhs[l];
    }
    Ok(())
}

/// A consistent initial state from the independent coordinates and velocities: the dependent
/// coordinates are solved from `Phi = 0` starting at `q_guess`, their velocities from
/// `dPhi/dt = 0`. Bristle states start at zero.
pub fn consistent_initial_state<const N: usize, const M: usize, Mo: Model<N, M>>(
    model: &Mo,
    t: f64,
    q_guess: [f64; N],
    qd_guess: [f64; N],
) -> Result<State<N>, SimError<N>> {
    let mut s = State { t, q: q_guess, qd: qd_guess, z: [0.0; N] };
    project(model, &mut s, 1e-13).map_err(|residual| SimError::ConstraintsNotSatisfied { t, residual, last: s })?;
    Ok(s)
}
