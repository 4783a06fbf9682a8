//! The friction loop. LuGre friction (eq. 7-8) is proportional to each joint's normal force
//! `f_n`, which Newton-Euler gives from `qdd`, which eq. (12) gives from the friction: a fixed
//! point in `f_n`. Newton-Euler is linear in `qdd`, so the caller evaluates the joint forces once
//! per state as an affine map of `qdd` (the generated joint-force map, with the terms in one
//! pass), and eq. (12) is factorised once per state, so the loop re-solves for new forces only.
//!
//! | file | what |
//! |---|---|
//! | `newton.rs` | Newton's method on `f_n`, where eq. (12) is projected: 2 or 3 evaluations |
//! | `fixed_point.rs` | substitution with Aitken relaxation: every form, and Newton's fallback |

mod fixed_point;
mod newton;

use super::{Settings, SimError};
use crate::gpme::Response;
use crate::lugre::LuGre;
use crate::state::State;

/// The joint forces as an affine map of `qdd` at one state ([`crate::Model::joint_force_map`]):
/// `force_j = f0[j] + f1[j] qdd`.
#[derive(Clone, Copy, Debug)]
pub(super) struct ForceMap<const N: usize> {
    pub f0: [[f64; 3]; N],
    pub f1: [[[f64; N]; 3]; N],
}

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
/// step: a zero normal force, a singular Jacobian), the fixed-point loop starts again from
/// `warm` with its own cap; the iterations returned count both. Inlined into the stage, so that
/// the solves index with the split's constants where the model declares them
/// ([`crate::Model::split`]).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(super) fn resolve<const N: usize, const M: usize>(
    map: &ForceMap<N>,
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

    /// Two joints whose friction is `0.5 f_n` and whose accelerations are their friction forces
    /// (`B = I`, `qdd_0 = 0`); joint 0's reaction is `qdd_1 - 1` and joint 1's `1 + 0.1 qdd_0`,
    /// both along x, so `f_n = (|0.5 f_n1 - 1|, |1 + 0.05 f_n0|)`.
    fn two_joints() -> (ForceMap<2>, Response<2, 0>, [LuGre; 2]) {
        let mut map = ForceMap { f0: [[0.0; 3]; 2], f1: [[[0.0; 2]; 3]; 2] };
        (map.f0[0][0], map.f1[0][0]) = (-1.0, [0.0, 1.0]);
        (map.f0[1][0], map.f1[1][0]) = (1.0, [0.1, 0.0]);
        let response = Response { qdd: [0.0; 2], b: [[1.0, 0.0], [0.0, 1.0]] };
        let lugre =
            LuGre { mu_s: 0.0, mu_k: 0.0, sigma0: 0.0, sigma1: 0.0, sigma2: 0.0, stribeck_velocity: 1.0, lever: 1.0 };
        (map, response, [lugre; 2])
    }

    fn resolve_from(warm: [f64; 2], newton: bool) -> Resolved<2> {
        let (map, response, lugre) = two_joints();
        let s = State { t: 0.0, q: [0.0; 2], qd: [0.0; 2], z: [0.0; 2] };
        let settings = Settings::default();
        let solve = |friction: &[f64; 2]| Ok(response.qdd_for(&response.reduce(friction)));
        // lugre.force(mu, f_n) = -mu f_n: mu = -0.5 gives 0.5 f_n.
        resolve(&map, &s, &lugre, &[-0.5; 2], warm, &settings, newton.then_some(&response), solve).unwrap()
    }

    /// The fixed point is `f_n1 = 1.05 / 1.025`, `f_n0 = 1 - 0.5 f_n1` (both reactions positive).
    fn check(r: &Resolved<2>) {
        let f1 = 1.05 / 1.025;
        assert!((r.normal_force[1] - f1).abs() < 1e-9 && (r.normal_force[0] - (1.0 - 0.5 * f1)).abs() < 1e-9, "{r:?}");
        assert!(
            (r.qdd[0] - 0.5 * r.normal_force[0]).abs() < 1e-9 && (r.friction[1] - 0.5 * r.normal_force[1]).abs() < 1e-9
        );
    }

    /// From the warm start `(1, 2)` joint 0's reaction is exactly zero, where `|r|` has no
    /// derivative: Newton gives up at its first evaluation and the fixed-point loop, starting
    /// again from the warm start, finds the fixed point; the iterations count both.
    #[test]
    fn newton_hands_a_stage_with_a_zero_normal_force_to_the_fixed_point() {
        let fixed = resolve_from([1.0, 2.0], false);
        let handed = resolve_from([1.0, 2.0], true);
        check(&fixed);
        check(&handed);
        assert!(!fixed.fell_back && handed.fell_back);
        assert_eq!(handed.iterations, fixed.iterations + 1);
        assert_eq!(handed.normal_force, fixed.normal_force);
        // From elsewhere Newton finds it itself, in fewer evaluations.
        let newton = resolve_from([1.0, 1.0], true);
        check(&newton);
        assert!(!newton.fell_back && newton.iterations < resolve_from([1.0, 1.0], false).iterations, "{newton:?}");
    }
}
