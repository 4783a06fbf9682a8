//! Newton's method on the normal forces, where eq. (12) is projected.
//!
//! Eq. (8) is linear in `f_n` (`friction_j = -mu_j lever_j f_n_j`), a solve of eq. (12) is
//! affine in the forces (`qdd = qdd_0 + B' P^-1 B friction`, [`Response`]) and the joint forces are
//! affine in `qdd`; so the reactions are `r_j = a_j + F_j y` with `y = V f_n` in the `N - M`
//! independent directions, and the fixed point is `f_n = |r(f_n)|`, joint by joint. An
//! evaluation of that map costs no solve. Its Jacobian `U V` (`U_j = r_j' F_j / |r_j|`) has rank
//! `N - M`, so the Newton step `(I - U V) d = |r| - f_n` is solved through the `N - M`-square
//! `I - V U` (Woodbury). From the warm start the first change is 3e-7 to 9e-5 at the median of
//! an RK4 stage, up to 2e-3 in fast transients of the bristle state (BENCHMARKS.md),
//! and the map is nearly linear (`|r|` curves only across `r`), so the second or third
//! evaluation meets the tolerance where substitution, contracting by about 0.1, needs four or
//! five even with Aitken's relaxation.

use super::super::{finite, Settings};
use super::{ForceMap, Resolved};
use crate::gpme::{dot, Response};
use crate::linalg::Lu;
use crate::lugre::LuGre;

/// Evaluations Newton gets before the fixed-point loop takes over: converging, it needs two or
/// three from the warm start.
const NEWTON_EVALUATIONS: usize = 6;

/// The fixed point, or the number of evaluations spent when Newton gives up: a normal force is
/// not finite, the change did not shrink, `I - V U` is singular, or [`NEWTON_EVALUATIONS`] (or
/// the settings' cap, if lower) were not enough.
#[inline(always)]
pub(super) fn resolve<const N: usize, const M: usize>(
    map: &ForceMap<N>,
    lugre: &[LuGre; N],
    mu: &[f64; N],
    warm: [f64; N],
    settings: &Settings,
    response: &Response<N, M>,
) -> Result<Resolved<N>, usize> {
    let n = N.saturating_sub(M);
    // V = P^-1 B diag(friction per unit normal force), so that y = P^-1 B friction = V f_n.
    let mut v = [[0.0; N]; N];
    for j in 0..N {
        let per_normal = lugre[j].force(mu[j], 1.0);
        for r in 0..n {
            v[r][j] = response.inv_pivot[r] * response.b[r][j] * per_normal;
        }
    }
    // The joint forces' x and y rows over the independent directions, F_j = F1_j B':
    // r_j = a_j + F_j y.
    let (mut a, mut fb) = ([[0.0; 2]; N], [[[0.0; N]; 2]; N]);
    for j in 0..N {
        for c in 0..2 {
            a[j][c] = map.f0[j][c] + dot(&map.f1[j][c], &response.qdd);
            for r in 0..n {
                fb[j][c][r] = dot(&map.f1[j][c], &response.b[r]);
            }
        }
    }
    let mut normal = warm;
    let mut last_change = f64::INFINITY;
    let limit = NEWTON_EVALUATIONS.min(settings.friction_max_iterations);
    for evaluation in 1..=limit {
        let mut y = [0.0; N];
        for r in 0..n {
            y[r] = dot(&v[r], &normal);
        }
        let (mut reaction, mut f_new, mut change) = ([[0.0; 2]; N], [0.0; N], 0.0f64);
        for j in 0..N {
            for c in 0..2 {
                let mut x = a[j][c];
                for r in 0..n {
                    x += fb[j][c][r] * y[r];
                }
                reaction[j][c] = x;
            }
            let [x, y] = reaction[j];
            f_new[j] = crate::math::sqrt(x * x + y * y);
            change = change.max((f_new[j] - normal[j]).abs() / (1.0 + f_new[j]));
        }
        // (`f64::max` skips a NaN, so the forces themselves are checked.)
        if !finite(&f_new) || !finite(&normal) || change >= last_change {
            return Err(evaluation);
        }
        if change <= settings.friction_tolerance {
            let mut friction = [0.0; N];
            for j in 0..N {
                friction[j] = lugre[j].force(mu[j], normal[j]);
            }
            let qdd = response.qdd_for(&y);
            return Ok(Resolved { qdd, friction, normal_force: f_new, iterations: evaluation, fell_back: false });
        }
        last_change = change;
        // U_j = d|r_j|/dy, and the step through I - V U: d = R + U (I - V U)^-1 V R. Where
        // r_j = 0, |r_j| has no derivative; 0 is in its subdifferential and is exact for a joint
        // that carries no load whatever the friction (an iterate that only lands there once is
        // caught by the change not shrinking).
        let mut u = [[0.0; N]; N];
        for j in 0..N {
            if f_new[j] > 0.0 {
                let inv = 1.0 / f_new[j];
                for r in 0..n {
                    u[j][r] = (reaction[j][0] * fb[j][0][r] + reaction[j][1] * fb[j][1][r]) * inv;
                }
            }
        }
        let (mut s, mut w) = ([[0.0; N]; N], [0.0; N]);
        for r in 0..n {
            for q in 0..n {
                let mut x = if r == q { 1.0 } else { 0.0 };
                for j in 0..N {
                    x -= v[r][j] * u[j][q];
                }
                s[r][q] = x;
            }
            for j in 0..N {
                w[r] += v[r][j] * (f_new[j] - normal[j]);
            }
        }
        let Ok(lu) = Lu::new_partial(&s, n) else { return Err(evaluation) };
        lu.solve_partial(&mut w, n);
        // f_n + d = |r| + U z.
        for j in 0..N {
            let mut x = f_new[j];
            for r in 0..n {
                x += u[j][r] * w[r];
            }
            normal[j] = x;
        }
    }
    Err(limit)
}
