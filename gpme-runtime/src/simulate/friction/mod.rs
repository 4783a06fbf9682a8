//! The friction loop. LuGre friction (eq. 7-8) is proportional to each joint's normal force
//! `f_n`, which Newton-Euler gives from `qdd`, which eq. (12) gives from the friction: a fixed
//! point in `f_n`. Newton-Euler is linear in `qdd`, so the caller evaluates the joint forces
//! across the joint axes once per state as an affine map of `qdd` ([`NormalForceMap`], generated
//! with the terms in one pass), and eq. (12) is factorised once per state: the fixed-point loop
//! re-solves for new forces only, and Newton's method works on the solve written as an affine map
//! of the forces.
//!
//! | file | what |
//! |---|---|
//! | `newton.rs` | Newton's method on `f_n`, where eq. (12) is projected: 1 or 2 evaluations |
//! | `fixed_point.rs` | substitution with Aitken relaxation: every form, and Newton's fallback |

mod fixed_point;
mod newton;

use super::{Settings, SimError};
use crate::gpme::Response;
use crate::lugre::LuGre;
use crate::model::NormalForceMap;
use crate::state::State;

/// The fixed point the loop found.
#[derive(Clone, Copy, Debug)]
pub(super) struct Resolved<const N: usize> {
    pub qdd: [f64; N],
    /// Generalised friction forces at the fixed point.
    pub friction: [f64; N],
    pub normal_force: [f64; N],
    pub iterations: usize,
    /// Whether Newton's method gave up and the fixed-point loop found it.
    pub fell_back: bool,
}

/// The normal forces at which no `f_n` changes by more than `settings.friction_tolerance *
/// (1 + |f_n|)` when friction, `qdd` and the joint forces are computed from them, starting at
/// `warm` (the last stage's, which are close). `mu` are the LuGre coefficients at `s`, which do
/// not depend on `f_n`; `solve` gives `qdd` for friction forces, and `response`, where eq. (12)
/// is projected and [`super::FrictionSolver::Newton`] is chosen, the same as an affine map, for
/// Newton's method. Where Newton does not converge within a few evaluations (or cannot take a
/// step: a singular `I - J`, a change that does not shrink), the fixed-point loop starts again
/// from `warm` with its own cap; the iterations returned count both. Inlined into the stage, so
/// that the solves index with the split's constants where the model declares them
/// ([`crate::Model::split`]).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(super) fn resolve<const N: usize, const M: usize>(
    map: &NormalForceMap<N>,
    s: &State<N>,
    lugre: &[LuGre; N],
    mu: &[f64; N],
    warm: [f64; N],
    settings: &Settings,
    response: Option<&Response<N, M>>,
    solve: impl Fn(&[f64; N]) -> Result<[f64; N], SimError<N>>,
) -> Result<Resolved<N>, SimError<N>> {
    let Some(response) = response else {
        return fixed_point::resolve(map, s, lugre, mu, warm, settings, solve);
    };
    match newton::resolve(map, lugre, mu, warm, settings, response) {
        Ok(resolved) => Ok(resolved),
        Err(spent) => {
            let resolved = fixed_point::resolve(map, s, lugre, mu, warm, settings, solve)?;
            Ok(Resolved { iterations: resolved.iterations + spent, fell_back: true, ..resolved })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A loop whose accelerations are the friction forces (`B = I`, `qdd_0 = 0`), friction
    /// `c f_n` at every joint (`lugre.force(mu, f_n) = -mu f_n`, so `mu = -c`), and reactions
    /// along x: `r_j = f0_j + f1_j qdd`.
    fn problem<const N: usize>(f0: [f64; N], f1: [[f64; N]; N]) -> (NormalForceMap<N>, Response<N, 0>, [LuGre; N]) {
        let mut map = NormalForceMap::default();
        for j in 0..N {
            (map.f0[j][0], map.f1[j][0]) = (f0[j], f1[j]);
        }
        let identity: [[f64; N]; N] = core::array::from_fn(|r| core::array::from_fn(|k| f64::from(u8::from(r == k))));
        let response = Response::<N, 0> {
            qdd: [0.0; N],
            b: identity,
            inv_pivot: [1.0; N],
            split: crate::model::fixed_split::<N, 0>(&core::array::from_fn::<usize, N, _>(|k| k), &[]).unwrap(),
            d: [],
            reduced: crate::linalg::Ldlt::new_partial(&identity, N).unwrap(),
        };
        let lugre =
            LuGre { mu_s: 0.0, mu_k: 0.0, sigma0: 0.0, sigma1: 0.0, sigma2: 0.0, stribeck_velocity: 1.0, lever: 1.0 };
        (map, response, [lugre; N])
    }

    fn resolve_with<const N: usize>(
        f0: [f64; N],
        f1: [[f64; N]; N],
        c: f64,
        warm: [f64; N],
        newton: bool,
    ) -> Result<Resolved<N>, SimError<N>> {
        let (map, response, lugre) = problem(f0, f1);
        let s = State { t: 0.0, q: [0.0; N], qd: [0.0; N], z: [0.0; N] };
        let solve = |friction: &[f64; N]| Ok(response.qdd_for(&response.reduce(friction)));
        let newton = newton.then_some(&response);
        resolve(&map, &s, &lugre, &[-c; N], warm, &Settings::default(), newton, solve)
    }

    /// Two joints with friction `0.5 f_n`, reactions `0.5 f_n1 - 1` and `1 + 0.05 f_n0`: the
    /// fixed point is `f_n1 = 1.05 / 1.025`, `f_n0 = 1 - 0.5 f_n1`. From `(1, 2)` joint 0's
    /// reaction is exactly zero, where `|r|` has no derivative: Newton takes 0 there and finds
    /// the fixed point itself, in fewer evaluations than the fixed-point loop.
    #[test]
    fn newton_steps_over_a_zero_reaction() {
        let two = |newton| resolve_with([-1.0, 1.0], [[0.0, 1.0], [0.1, 0.0]], 0.5, [1.0, 2.0], newton).unwrap();
        let (newton, fixed) = (two(true), two(false));
        let f1 = 1.05 / 1.025;
        for r in [&newton, &fixed] {
            assert!(
                (r.normal_force[1] - f1).abs() < 1e-9 && (r.normal_force[0] - (1.0 - 0.5 * f1)).abs() < 1e-9,
                "{r:?}"
            );
            assert!(
                (r.qdd[0] - 0.5 * r.normal_force[0]).abs() < 1e-9
                    && (r.friction[1] - 0.5 * r.normal_force[1]).abs() < 1e-9
            );
            assert!(!r.fell_back);
        }
        assert!(newton.iterations < fixed.iterations, "{newton:?} vs {fixed:?}");
    }

    /// `f_n = |f_n - 1|` from 2: on the branch Newton starts on the map's slope is 1, so
    /// `I - V U` is singular and Newton gives up at its first evaluation; the fixed-point loop,
    /// starting again from the warm start, finds `f_n = 0.5`, and the iterations count both.
    #[test]
    fn newton_hands_a_stage_it_cannot_step_to_the_fixed_point() {
        let one = |newton| resolve_with([-1.0], [[1.0]], 1.0, [2.0], newton).unwrap();
        let (handed, fixed) = (one(true), one(false));
        assert!((handed.normal_force[0] - 0.5).abs() < 1e-9, "{handed:?}");
        assert!(handed.fell_back && !fixed.fell_back);
        assert_eq!(handed.iterations, fixed.iterations + 1);
        assert_eq!(handed.normal_force, fixed.normal_force);
    }

    /// `f_n = |1 + 2 f_n|` has no fixed point: Newton's change does not shrink at its second
    /// evaluation (from 0: 1, then -1, whose map is 1 again) and it gives up there, not at its
    /// limit; the fixed-point loop then reports what it saw at its own cap.
    #[test]
    fn without_a_fixed_point_both_give_up() {
        let (map, response, lugre) = problem([1.0], [[2.0]]);
        let newton = newton::resolve(&map, &lugre, &[-1.0], [0.0], &Settings::default(), &response);
        assert_eq!(newton.err(), Some(2));
        let err = resolve_with([1.0], [[2.0]], 1.0, [0.0], true).unwrap_err();
        let SimError::FrictionNotConverged { iterations, change, .. } = err else { panic!("{err}") };
        assert_eq!(iterations, Settings::default().friction_max_iterations);
        assert!(change > 1e-3, "{err}");
    }
}
