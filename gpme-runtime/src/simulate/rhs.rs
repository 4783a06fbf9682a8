//! The right-hand side at one state: eq. (12) with drives, extra forces and LuGre friction.
//!
//! One generated call gives `M, h, g, A, b` and eq. (12) projected onto the model's split
//! (`projected_terms`; with friction `projected_terms_and_normal_force_map`, which adds the
//! normal-force map); a model that does not project gives its terms and [`gpme::project`]
//! projects them. The projection is factorised once (or the multiplier form is used, see
//! [`Form`]); the friction loop then works on the solve's affine response to the forces (Newton's
//! method, [`gpme::Response`]) or re-solves for new forces (the fixed point). The warm start of
//! that loop and scratch (the terms, the projection and the normal-force map, which every call
//! writes in full) are all that is kept between calls, which is why this is a method of the
//! workspace [`Simulation`] rather than a free function.

use super::friction;
use super::stabilize::baumgarte_bias;
use super::{finite, Form, FrictionSolver, Problem, SimError, Simulation, Stabilization};
use crate::drive::Forces;
use crate::gpme::{self, Bias, Gpme, GpmeError};
use crate::state::{RightHandSide, Stage, State};
use crate::{LuGre, Model, Terms};

/// A right-hand side but for the terms, which the workspace holds.
struct Solved<const N: usize, const M: usize> {
    qdd: [f64; N],
    zdot: [f64; N],
    friction: [f64; N],
    normal_force: [f64; N],
    applied: [f64; N],
    bias: [f64; M],
    iterations: usize,
}

impl<const N: usize, const M: usize> Simulation<N, M> {
    /// The right-hand side at `s`: `qdd` from eq. (12) with friction resolved by the friction
    /// loop on the normal forces (Newton's method or the fixed point, [`super::FrictionSolver`]),
    /// `zdot` from eq. (6).
    // One of the runtime's two unsafe calls (the other is `stage`'s): into a copy compiled for a
    // feature the processor has.
    #[allow(unsafe_code)]
    pub fn evaluate<Mo: Model<N, M>, E: Forces<N>>(
        &mut self,
        p: &Problem<Mo, E, N>,
        s: &State<N>,
    ) -> Result<RightHandSide<N, M>, SimError<N>> {
        #[cfg(target_arch = "x86_64")]
        if crate::cpu::avx2() {
            // SAFETY: the processor has AVX2.
            return unsafe { self.evaluate_avx2(p, s) };
        }
        self.evaluate_baseline(p, s)
    }

    /// [`Simulation::evaluate`] compiled for AVX2 (see [`Simulation::stage_avx2`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn evaluate_avx2<Mo: Model<N, M>, E: Forces<N>>(
        &mut self,
        p: &Problem<Mo, E, N>,
        s: &State<N>,
    ) -> Result<RightHandSide<N, M>, SimError<N>> {
        self.evaluate_baseline(p, s)
    }

    /// [`Simulation::evaluate`] for the x86-64 baseline, whatever the processor: public for the
    /// test that both copies compute the same bits.
    #[doc(hidden)]
    #[inline(always)]
    pub fn evaluate_baseline<Mo: Model<N, M>, E: Forces<N>>(
        &mut self,
        p: &Problem<Mo, E, N>,
        s: &State<N>,
    ) -> Result<RightHandSide<N, M>, SimError<N>> {
        // Both forms inlined, each with its own constant (see [`Simulation::stage_apart`]): a
        // sample is recorded once a step, so the copy's size matters less than the stage's.
        match self.settings.form {
            Form::Projected => self.evaluate_in::<true, Mo, E>(p, s),
            Form::Multipliers => self.evaluate_in::<false, Mo, E>(p, s),
        }
    }

    /// [`Simulation::evaluate`] in one form (`PROJECTED`, else the multiplier form).
    #[inline(always)]
    fn evaluate_in<const PROJECTED: bool, Mo: Model<N, M>, E: Forces<N>>(
        &mut self,
        p: &Problem<Mo, E, N>,
        s: &State<N>,
    ) -> Result<RightHandSide<N, M>, SimError<N>> {
        let r = self.solve::<true, PROJECTED, Mo, E>(p, s, p.friction.as_ref())?;
        Ok(RightHandSide {
            terms: self.terms,
            qdd: r.qdd,
            zdot: r.zdot,
            friction: r.friction,
            normal_force: r.normal_force,
            applied: r.applied,
            bias: r.bias,
            friction_iterations: r.iterations,
        })
    }

    /// What integration reads of [`Simulation::evaluate`] at `s`, computed the same way (the
    /// same statistics and warm start), without copying out the terms and forces.
    // One of the runtime's two unsafe calls (the other is `evaluate`'s): into a copy compiled
    // for a feature the processor has.
    #[allow(unsafe_code)]
    pub fn stage<Mo: Model<N, M>, E: Forces<N>>(
        &mut self,
        p: &Problem<Mo, E, N>,
        s: &State<N>,
    ) -> Result<Stage<N>, SimError<N>> {
        #[cfg(target_arch = "x86_64")]
        if crate::cpu::avx2() {
            // SAFETY: the processor has AVX2.
            return unsafe { self.stage_avx2(p, s) };
        }
        self.stage_baseline(p, s)
    }

    /// [`Simulation::stage`] compiled for AVX2, as the generated functions are: the stage's
    /// solves, Newton's friction loop and the drives are inlined into its four copies (with
    /// friction or without, in each form: [`Simulation::stage_apart`]), so they are too (the
    /// fixed-point loop's solve, a closure, may be compiled apart, for the baseline). It enables
    /// no FMA, and Rust does not reassociate floating point, so it computes the baseline copy's
    /// bits (`tests/reference_dynamics.rs`).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn stage_avx2<Mo: Model<N, M>, E: Forces<N>>(
        &mut self,
        p: &Problem<Mo, E, N>,
        s: &State<N>,
    ) -> Result<Stage<N>, SimError<N>> {
        match (p.friction.is_some(), self.settings.form) {
            (true, Form::Projected) => self.stage_apart_avx2::<true, true, _, _>(p, s),
            (true, Form::Multipliers) => self.stage_apart_avx2::<true, false, _, _>(p, s),
            (false, Form::Projected) => self.stage_apart_avx2::<false, true, _, _>(p, s),
            (false, Form::Multipliers) => self.stage_apart_avx2::<false, false, _, _>(p, s),
        }
    }

    /// [`Simulation::stage_apart`] compiled for AVX2, with friction or without, in each form.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    #[inline(never)]
    fn stage_apart_avx2<const FRICTION: bool, const PROJECTED: bool, Mo: Model<N, M>, E: Forces<N>>(
        &mut self,
        p: &Problem<Mo, E, N>,
        s: &State<N>,
    ) -> Result<Stage<N>, SimError<N>> {
        self.stage_apart::<FRICTION, PROJECTED, Mo, E>(p, s)
    }

    /// [`Simulation::stage`] for the x86-64 baseline, whatever the processor: public for the
    /// test that both copies compute the same bits.
    #[doc(hidden)]
    #[inline(always)]
    pub fn stage_baseline<Mo: Model<N, M>, E: Forces<N>>(
        &mut self,
        p: &Problem<Mo, E, N>,
        s: &State<N>,
    ) -> Result<Stage<N>, SimError<N>> {
        match (p.friction.is_some(), self.settings.form) {
            (true, Form::Projected) => self.stage_apart_baseline::<true, true, _, _>(p, s),
            (true, Form::Multipliers) => self.stage_apart_baseline::<true, false, _, _>(p, s),
            (false, Form::Projected) => self.stage_apart_baseline::<false, true, _, _>(p, s),
            (false, Form::Multipliers) => self.stage_apart_baseline::<false, false, _, _>(p, s),
        }
    }

    /// [`Simulation::stage_apart`] for the baseline, with friction or without, in each form.
    #[inline(never)]
    fn stage_apart_baseline<const FRICTION: bool, const PROJECTED: bool, Mo: Model<N, M>, E: Forces<N>>(
        &mut self,
        p: &Problem<Mo, E, N>,
        s: &State<N>,
    ) -> Result<Stage<N>, SimError<N>> {
        self.stage_apart::<FRICTION, PROJECTED, Mo, E>(p, s)
    }

    /// A stage with friction (`FRICTION`, where the problem has it) or without, in the projected
    /// form (`PROJECTED`) or the multiplier form, each copy compiled as a function of its own:
    /// the frictionless stage is then laid out and register-allocated for itself, not as the
    /// short branch of the friction stage (the Puma's stage 290 -> 274 ns, BENCHMARKS.md). The
    /// form is a constant of the copy, not a setting read inside it: read at run time, it left
    /// the solves reading the split's indices from the factorisation through a pointer, which
    /// was null in the multiplier form, so a generated model's constant split (`Model::split`)
    /// did not reach them and `qdd` was assembled by stores indexed through the stack (the
    /// Puma's stage 247 -> 210 ns, BENCHMARKS.md).
    #[inline(always)]
    fn stage_apart<const FRICTION: bool, const PROJECTED: bool, Mo: Model<N, M>, E: Forces<N>>(
        &mut self,
        p: &Problem<Mo, E, N>,
        s: &State<N>,
    ) -> Result<Stage<N>, SimError<N>> {
        let friction = match FRICTION {
            true => p.friction.as_ref(),
            false => None,
        };
        let r = self.solve::<FRICTION, PROJECTED, Mo, E>(p, s, friction)?;
        Ok(Stage { qdd: r.qdd, zdot: r.zdot, normal_force: r.normal_force })
    }

    /// Inlined into both callers, so that what [`Simulation::stage`] does not return is not
    /// stored. `friction` is the problem's, or `None` for a copy compiled without it
    /// (`FRICTION` false). The form (`PROJECTED`) is the caller's constant.
    #[inline(always)]
    fn solve<const FRICTION: bool, const PROJECTED: bool, Mo: Model<N, M>, E: Forces<N>>(
        &mut self,
        p: &Problem<Mo, E, N>,
        s: &State<N>,
        friction: Option<&[LuGre; N]>,
    ) -> Result<Solved<N, M>, SimError<N>> {
        let model = p.model;
        let singular = |reason| SimError::Singular { t: s.t, stage_t: s.t, reason, last: *s };
        let split = match PROJECTED {
            true => Some(model.split().ok_or_else(|| singular(GpmeError::Split))?),
            false => None,
        };
        // One pass gives the terms, the projection of eq. (12) where the model computes it, and
        // (the friction loop needs it at this state too) the normal-force map.
        let (terms, projected, map) = (&mut self.terms, &mut self.projected, &mut self.map);
        let (lugre_and_map, have_projection) = match friction {
            Some(lugre) => {
                let have =
                    PROJECTED && model.projected_terms_and_normal_force_map(&s.q, &s.qd, s.t, terms, projected, map);
                if !have {
                    model.terms_and_normal_force_map(&s.q, &s.qd, s.t, terms, map);
                }
                (Some((lugre, &*map)), have)
            }
            None => {
                let have = PROJECTED && model.projected_terms(&s.q, &s.qd, s.t, terms, projected);
                if !have {
                    model.terms(&s.q, &s.qd, s.t, terms);
                }
                (None, have)
            }
        };
        let terms = &*terms;
        let mut bias = terms.b;
        if let Stabilization::Baumgarte { alpha, beta } = self.settings.stabilization {
            baumgarte_bias(model, s, alpha, beta, &mut bias);
        }
        let mut applied = [0.0; N];
        for j in 0..N {
            applied[j] = p.drives[j].force(s.t, s.q[j], s.qd[j]);
        }
        p.extra.add(s.t, &s.q, &s.qd, &mut applied);
        let (mut mu, mut zdot) = ([0.0; N], [0.0; N]);
        if let Some((fr, _)) = &lugre_and_map {
            for j in 0..N {
                (mu[j], zdot[j]) = fr[j].coefficient(s.qd[j], s.z[j]);
            }
        }
        if let (Some(split), false) = (&split, have_projection) {
            gpme::project(terms, split, projected).map_err(singular)?;
        }
        let gpme_sys = match &split {
            Some(split) => Some(Gpme::factor(projected, &terms.a, split).map_err(singular)?),
            None => None,
        };
        // The bias is the same for every solve of this stage: its part is computed once.
        let projected = gpme_sys.as_ref().map(|g| (g, g.bias(&bias)));
        // Closures for the friction loop. The copy without friction calls the functions
        // directly: a closure is one function per instance of `solve`, shared by the AVX2 and the
        // baseline copies that inline `solve`, so it was compiled apart, for the baseline (`solve`
        // has no target feature), and called (BENCHMARKS.md).
        let forces = |friction: &[f64; N]| generalised_forces(terms, &applied, friction);
        let solve = |friction: &[f64; N]| -> Result<[f64; N], SimError<N>> {
            solve_for(&projected, terms, &bias, &forces(friction)).map_err(singular)
        };
        let (qdd, friction, normal, iterations, fell_back) = match &lugre_and_map {
            None if !FRICTION => {
                let f = generalised_forces(terms, &applied, &[0.0; N]);
                (solve_for(&projected, terms, &bias, &f).map_err(singular)?, [0.0; N], self.warm_normal_force, 0, false)
            }
            // A copy with friction on a problem without: `evaluate`'s, for a recorded sample.
            None => (solve(&[0.0; N])?, [0.0; N], self.warm_normal_force, 0, false),
            Some((fr, map)) => {
                let response = match (&projected, self.settings.friction_solver) {
                    (Some((g, prepared)), FrictionSolver::Newton) => Some(g.response(&forces(&[0.0; N]), prepared)),
                    _ => None,
                };
                let warm = self.warm_normal_force;
                let r = friction::resolve(map, s, fr, &mu, warm, &self.settings, response.as_ref(), solve)?;
                (r.qdd, r.friction, r.normal_force, r.iterations, r.fell_back)
            }
        };
        if !finite(&qdd) || !finite(&zdot) {
            return Err(SimError::NonFinite { t: s.t, stage_t: s.t, last: *s });
        }
        self.warm_normal_force = normal;
        self.max_friction_iterations = self.max_friction_iterations.max(iterations);
        self.stages += 1;
        self.friction_iterations += iterations;
        self.friction_fallbacks += usize::from(fell_back);
        Ok(Solved { qdd, zdot, friction, normal_force: normal, applied, bias, iterations })
    }
}

/// `Q - h - g` with friction forces added: the right-hand side of eq. (12).
#[inline(always)]
fn generalised_forces<const N: usize, const M: usize>(
    terms: &Terms<N, M>,
    applied: &[f64; N],
    friction: &[f64; N],
) -> [f64; N] {
    let mut f = [0.0; N];
    for j in 0..N {
        f[j] = applied[j] + friction[j] - terms.coriolis[j] - terms.gravity[j];
    }
    f
}

/// `qdd` for forces `f`: eq. (12) projected, with the stage's factorisation and prepared bias,
/// or in the multiplier form.
#[inline(always)]
fn solve_for<const N: usize, const M: usize>(
    projected: &Option<(&Gpme<'_, N, M>, Bias<N, M>)>,
    terms: &Terms<N, M>,
    bias: &[f64; M],
    f: &[f64; N],
) -> Result<[f64; N], GpmeError> {
    match projected {
        Some((g, prepared)) => Ok(g.solve_with(f, prepared)),
        None => gpme::multiplier_form(terms, f, bias).map(|(qdd, _)| qdd),
    }
}
