//! Newton's method on the normal forces, where eq. (12) is projected.
//!
//! Eq. (8) is linear in `f_n` (`friction_j = -mu_j lever_j f_n_j`), a solve of eq. (12) is
//! affine in the forces (`qdd = qdd_0 + B' P^-1 B friction`, [`Response`]) and the joint forces are
//! affine in `qdd`; so the reactions are `r_j = a_j + F_j y` with `y = V f_n` in the `N - M`
//! independent directions, and the fixed point is `f_n = |r(f_n)|`, joint by joint. An
//! evaluation of that map costs no solve. Its Jacobian `U V` (`U_j = r_j' F_j / |r_j|`) has rank
//! `N - M`, so the Newton step `(I - U V) d = |r| - f_n` is solved through the `N - M`-square
//! `I - V U` (Woodbury), whose unknown is the step's reduction `V d`: the loop steps `y` by it
//! and computes `f_n` beside, for the tolerance and the friction it returns. From the warm start
//! the first change is 3e-7 to 9e-5 at the median of an RK4 stage, up to 2e-3 in fast transients
//! of the bristle state (BENCHMARKS.md), and the map is nearly linear (`|r|` curves only across
//! `r`), so the step from the first or second evaluation lands within the tolerance where
//! substitution, contracting by about 0.1, needs four or five evaluations even with Aitken's
//! relaxation. The next evaluation's change is bounded by the norm's curvature across `r`; where
//! that bound is within the tolerance, the loop stops at the step without evaluating there
//! ([`certified`]), one evaluation sooner (its square roots and divisions were what the stage's
//! exit waited on: BENCHMARKS.md).

use super::super::{finite, Settings};
use super::Resolved;
use crate::gpme::{dot, Response};
use crate::linalg::{Lu, PIVOT_TOLERANCE};
use crate::lugre::LuGre;
use crate::model::NormalForceMap;

/// Evaluations Newton gets before the fixed-point loop takes over: converging, it needs one or
/// two from the warm start, the last usually followed by a certified step ([`certified`]).
const NEWTON_EVALUATIONS: usize = 6;

/// The fixed point, or the number of evaluations spent when Newton gives up: a normal force is
/// not finite, the change did not shrink, `I - V U` is singular, or [`NEWTON_EVALUATIONS`] (or
/// the settings' cap, if lower) were not enough.
#[inline(always)]
pub(super) fn resolve<const N: usize, const M: usize>(
    map: &NormalForceMap<N>,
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
    // The joint forces' x and y rows over the independent directions, F_j = F1_j B'
    // ([`Response::reduce_row`]): r_j = a_j + F_j y.
    let (mut a, mut fb) = ([[0.0; 2]; N], [[[0.0; N]; 2]; N]);
    for j in 0..N {
        for c in 0..2 {
            a[j][c] = map.f0[j][c] + dot(&map.f1[j][c], &response.qdd);
            fb[j][c] = response.reduce_row(&map.f1[j][c]);
        }
    }
    // The iterate is kept in both spaces: `normal`, whose change the tolerance is on and whose
    // friction is returned, and `y = V normal`, which the map reads. Newton's step moves `y` by
    // `z` directly (below), so that the next evaluation does not wait on `V normal`: the loop's
    // dependent chain is the map, the square root (with `1 / r^2` beside it), `U` and `I - V U`,
    // their `N - M`-square solve and one addition.
    let mut normal = warm;
    let mut y = [0.0; N];
    for r in 0..n {
        y[r] = dot(&v[r], &normal);
    }
    let (mut last_change, mut found) = (f64::INFINITY, None);
    let limit = NEWTON_EVALUATIONS.min(settings.friction_max_iterations);
    for evaluation in 1..=limit {
        let (mut reaction, mut squared, mut f_new, mut change) = ([[0.0; 2]; N], [0.0; N], [0.0; N], 0.0f64);
        for j in 0..N {
            for c in 0..2 {
                let mut x = a[j][c];
                for r in 0..n {
                    x += fb[j][c][r] * y[r];
                }
                reaction[j][c] = x;
            }
            let [x, y] = reaction[j];
            squared[j] = x * x + y * y;
            f_new[j] = crate::math::sqrt(squared[j]);
            change = change.max((f_new[j] - normal[j]).abs() / (1.0 + f_new[j]));
        }
        // (`f64::max` skips a NaN, so the forces themselves are checked.)
        if !finite(&f_new) || !finite(&normal) || change >= last_change {
            return Err(evaluation);
        }
        if change <= settings.friction_tolerance {
            found = Some((f_new, evaluation));
            break;
        }
        last_change = change;
        // U_j = d|r_j|/dy, and the step through I - V U: d = R + U (I - V U)^-1 V R. Where
        // r_j = 0, |r_j| has no derivative; 0 is in its subdifferential and is exact for a joint
        // that carries no load whatever the friction (an iterate that only lands there once is
        // caught by the change not shrinking). `1 / |r_j|` is `|r_j| / r_j^2`, whose division
        // runs beside the square root rather than after it; below |r_j| = 1e-154, `1 / r_j^2`
        // overflows, `I - V U` is not finite, and the stage goes to the fixed-point loop.
        let mut u = [[0.0; N]; N];
        for j in 0..N {
            if f_new[j] > 0.0 {
                let inv = f_new[j] * (1.0 / squared[j]);
                for r in 0..n {
                    u[j][r] = (reaction[j][0] * fb[j][0][r] + reaction[j][1] * fb[j][1][r]) * inv;
                }
            }
        }
        // z = (I - V U)^-1 (V |r| - y): with y = V f_n, the reduction of Newton's step from f_n
        // to f_n + d = |r| + U z, and y + z = V (f_n + d).
        let (mut s, mut z) = ([[0.0; N]; N], [0.0; N]);
        for r in 0..n {
            for q in 0..n {
                let mut x = if r == q { 1.0 } else { 0.0 };
                for j in 0..N {
                    x -= v[r][j] * u[j][q];
                }
                s[r][q] = x;
            }
            z[r] = dot(&v[r], &f_new) - y[r];
        }
        if !solve_small(&s, &mut z, n) {
            return Err(evaluation);
        }
        for j in 0..N {
            let mut x = f_new[j];
            for r in 0..n {
                x += u[j][r] * z[r];
            }
            normal[j] = x;
        }
        for r in 0..n {
            y[r] += z[r];
        }
        if evaluation < limit && certified(&reaction, &squared, &fb, &z, n, &normal, settings.friction_tolerance) {
            found = Some((normal, evaluation));
            break;
        }
    }
    // Either way the friction is the iterate's and `qdd` its reduction's; the normal forces
    // reported are the evaluation's where it met the tolerance, the iterate where a step was
    // certified.
    let Some((normal_force, iterations)) = found else { return Err(limit) };
    let mut friction = [0.0; N];
    for j in 0..N {
        friction[j] = lugre[j].force(mu[j], normal[j]);
    }
    let qdd = response.qdd_for(&y);
    Ok(Resolved { qdd, friction, normal_force, iterations, fell_back: false })
}

/// Whether the next evaluation would meet the tolerance, known without it: the step moves
/// reaction `r_j` by `delta_j = F_j z`, and the Newton iterate is `n_j = |r_j| + r_j' delta_j /
/// |r_j|`, the norm linearised at `r_j`, which is `r_j + delta_j` projected on `r_j`. So
/// `|r_j + delta_j|^2 = n_j^2 + |delta_perp|^2`, with `|delta_perp| = |r_j x delta_j| / |r_j|`
/// the part of the step across `r_j`, and where `n_j > 0` the next evaluation exceeds the iterate
/// by `|delta_perp|^2 / (|r_j + delta_j| + n_j)`, at most `|delta_perp|^2 / (2 n_j)` (the
/// projection is no longer than the vector): `(r_j x delta_j)^2 / (2 n_j |r_j|^2)`, which
/// is the excess itself within a factor `1 + excess / (2 n_j)`. Where that is within
/// `tol (1 + n_j)` at every joint, the next change would be too (it divides by `1 + |r_j +
/// delta_j|`, no less), and the iterate is the fixed point the evaluation would confirm.
/// Multiplications only (no square root or division); a NaN fails the comparisons. Checked only
/// where the loop has an evaluation left (`evaluation < limit`), so that it replaces exactly the
/// evaluation it makes unnecessary.
#[inline(always)]
fn certified<const N: usize>(
    reaction: &[[f64; 2]; N],
    squared: &[f64; N],
    fb: &[[[f64; N]; 2]; N],
    z: &[f64; N],
    n: usize,
    normal: &[f64; N],
    tolerance: f64,
) -> bool {
    // A joint at a time, each refusing at once: combined across the joints without a branch,
    // the tests were vectorised and their masks packed into one in a chain of shuffles that the
    // stage's exit waited on (BENCHMARKS.md); the branches are predicted.
    for j in 0..N {
        let (mut dx, mut dy) = (0.0, 0.0);
        for r in 0..n {
            dx += fb[j][0][r] * z[r];
            dy += fb[j][1][r] * z[r];
        }
        let cross = reaction[j][0] * dy - reaction[j][1] * dx;
        // A step that reverses a reaction (`n_j <= 0`) has the norm's kink between; the bound's
        // side overflows for reactions above about 1e79, or for an iterate that overflowed,
        // where it would pass any step: both refused.
        let within = 2.0 * tolerance * (1.0 + normal[j]) * squared[j] * normal[j];
        if !(cross * cross <= within && within < f64::INFINITY && normal[j] > 0.0) {
            return false;
        }
    }
    true
}

/// Solves `S w = b` in place for the leading `n`-by-`n` block (`n = N - M`, a constant once
/// monomorphised, so the other branches fold away); `false` where `S` is singular by the LU's
/// tests ([`Lu::new_partial`]). `S = I - V U` is close to the identity (friction is a small
/// fraction of the forces), so for one or two independent coordinates, the usual, Cramer's rule
/// is accurate and puts one division on the step's critical path where a pivoted LU puts two,
/// after a pivot search.
#[inline(always)]
fn solve_small<const N: usize>(s: &[[f64; N]; N], b: &mut [f64; N], n: usize) -> bool {
    match n {
        1 => {
            // As the LU's test: zero, NaN or infinite fails (a NaN fails the comparison).
            let regular = s[0][0].abs() > 0.0 && s[0][0].is_finite();
            if !regular {
                return false;
            }
            b[0] /= s[0][0];
            true
        }
        2 => {
            let det = s[0][0] * s[1][1] - s[0][1] * s[1][0];
            let scale = s[0][0].abs().max(s[0][1].abs()).max(s[1][0].abs()).max(s[1][1].abs());
            // The LU's tests on its pivots: the first is the larger entry of column 0, the second
            // `det / first` (up to rounding), each above the tolerance times the largest entry.
            // Any NaN makes `det` NaN; a `det` that overflows is refused too, where the LU would
            // go on (entries near 1e155: never near the identity).
            let first = s[0][0].abs().max(s[1][0].abs());
            let regular = scale.is_finite()
                && first > PIVOT_TOLERANCE * scale
                && det.is_finite()
                && det.abs() > PIVOT_TOLERANCE * scale * first;
            if !regular {
                return false;
            }
            let inv = 1.0 / det;
            let (b0, b1) = (b[0], b[1]);
            b[0] = (s[1][1] * b0 - s[0][1] * b1) * inv;
            b[1] = (s[0][0] * b1 - s[1][0] * b0) * inv;
            true
        }
        _ => match Lu::new_partial(s, n) {
            Ok(lu) => {
                lu.solve_partial(b, n);
                true
            }
            Err(_) => false,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::{certified, solve_small};
    use crate::linalg::Lu;

    /// Numbers uniform in [-0.5, 0.5) from a xorshift generator.
    fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        }
    }

    /// Where a step is certified, the evaluation it replaces would find every normal force
    /// within the tolerance of the iterate: on random reactions, reduced rows and steps from far
    /// below to far above the tolerance's scale, `|r + F z|` (the next evaluation) is checked
    /// against the iterate `|r| + r' F z / |r|` for every certified step. Steps well below the
    /// tolerance are all certified, steps of a tenth of the reaction none, and the steps near its
    /// scale both ways, so that a bound too loose or too strict shows.
    #[test]
    fn a_certified_step_is_one_the_next_evaluation_confirms() {
        let mut next = uniform(0x2545f4914f6cdd1d);
        let tolerance = 1e-10;
        for (scale, all, none) in [(1e-9, true, false), (3e-5, false, false), (1e-4, false, false), (0.1, false, true)]
        {
            let mut count = 0;
            for _ in 0..2000 {
                let mut reaction = [[0.0; 2]; 3];
                let mut fb = [[[0.0; 3]; 2]; 3];
                let size = [0.1, 10.0, 300.0];
                for j in 0..3 {
                    reaction[j] = [size[j] * next(), size[j] * next()];
                    for c in 0..2 {
                        fb[j][c] = [size[j] * next(), size[j] * next(), 0.0];
                    }
                }
                let z = [scale * next(), scale * next(), 0.0];
                let (mut squared, mut length, mut normal, mut next_length) = ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
                for j in 0..3 {
                    let [x, y] = reaction[j];
                    let dx = fb[j][0][0] * z[0] + fb[j][0][1] * z[1];
                    let dy = fb[j][1][0] * z[0] + fb[j][1][1] * z[1];
                    squared[j] = x * x + y * y;
                    length[j] = squared[j].sqrt();
                    normal[j] = length[j] + (x * dx + y * dy) / length[j];
                    next_length[j] = (x + dx).hypot(y + dy);
                }
                if certified(&reaction, &squared, &fb, &z, 2, &normal, tolerance) {
                    count += 1;
                    for j in 0..3 {
                        let excess = next_length[j] - normal[j];
                        // Rounding of the reactions, about 1e-16 of them, on top of the bound.
                        let rounding = 1e-14 * (1.0 + length[j]);
                        assert!(excess >= -rounding, "the norm is convex: {excess:e}");
                        assert!(excess <= tolerance * (1.0 + next_length[j]) + rounding, "scale {scale:e}: {excess:e}");
                    }
                }
            }
            match (all, none) {
                (true, _) => assert_eq!(count, 2000, "scale {scale:e}"),
                (_, true) => assert_eq!(count, 0, "scale {scale:e}"),
                _ => assert!(count > 100 && count < 1900, "scale {scale:e}: {count} certified"),
            }
        }
        // A step that reverses a reaction moves it along itself (no part across it), yet the
        // norm's kink lies between: `|r + F z|` is 0.5 where the iterate is -0.5, and 2 where
        // it is -2 (which the bound's side, positive there, would pass).
        for (step, iterate) in [(-1.5, -0.5), (-3.0, -2.0)] {
            let reverses = certified(&[[1.0, 0.0]], &[1.0], &[[[1.0], [0.0]]], &[step], 1, &[iterate], tolerance);
            assert!(!reverses, "{step}");
        }
        // An iterate that overflowed is refused although the bound, multiplied by it, holds.
        let step = |normal| certified(&[[1.0, 0.0]], &[1.0], &[[[1.0], [0.0]]], &[1e-12], 1, &[normal], tolerance);
        assert!(step(1.0 + 1e-12) && !step(f64::INFINITY));
        // So is a step across a reaction so large that the bound's side overflows: the next
        // change would be about 0.07.
        let across = certified(&[[1e80, 0.0]], &[1e160], &[[[0.0], [1.0]]], &[4e79], 1, &[1e80], tolerance);
        assert!(!across);
        // The bound is the next change to within its own relative size: a step whose part across
        // `r` puts the bound at 0.999 of the tolerance is certified and one at 1.001 refused, as
        // the next evaluation decides, for a step across `r` alone and one that also halves it
        // (a bound with `|r|` for `2 n`, or `4 n`, decides one of them otherwise). Joint 1 is
        // moved by neither coordinate.
        let identity = [[[1.0, 0.0], [0.0, 1.0]], [[0.0; 2]; 2]];
        for along in [0.0, -0.5] {
            for (k, yes) in [(0.999, true), (1.001, false)] {
                let n = 1.0 + along;
                let z = [along, (k * 2.0 * tolerance * (1.0 + n) * n).sqrt()];
                let (normal, r) = ([n, 1.0], [[1.0, 0.0]; 2]);
                assert_eq!(certified(&r, &[1.0; 2], &identity, &z, 2, &normal, tolerance), yes, "{z:?}");
                let next = (1.0 + z[0]).hypot(z[1]);
                assert_eq!((next - normal[0]) / (1.0 + next) <= tolerance, yes, "{z:?}");
            }
        }
    }

    /// Cramer's rule for one and two coordinates solves what the pivoted LU solves, and refuses
    /// what it refuses.
    #[test]
    fn small_solves_agree_with_the_lu() {
        let mut next = uniform(0x9e3779b97f4a7c15);
        for n in 1..=3 {
            for _ in 0..1000 {
                let mut s = [[0.0; 3]; 3];
                for r in 0..n {
                    for c in 0..n {
                        s[r][c] = f64::from(u8::from(r == c)) + 0.3 * next();
                    }
                }
                let b = [next(), next(), next()];
                let (mut x, mut y) = (b, b);
                assert!(solve_small(&s, &mut x, n));
                Lu::new_partial(&s, n).unwrap().solve_partial(&mut y, n);
                for r in 0..n {
                    assert!((x[r] - y[r]).abs() < 1e-13, "n = {n}: {x:?} vs {y:?}");
                }
                assert_eq!(x[n..], b[n..]);
            }
        }
        let singular = [[1.0, 2.0, 0.0], [0.5, 1.0, 0.0], [0.0; 3]];
        for n in 1..=2 {
            let mut s = singular;
            if n == 1 {
                s[0][0] = 0.0;
            }
            assert!(!solve_small(&s, &mut [1.0; 3], n));
            assert!(Lu::new_partial(&s, n).is_err());
        }
        assert!(!solve_small(&[[f64::INFINITY, 0.0], [0.0, 1.0]], &mut [1.0; 2], 2));
        assert!(!solve_small(&[[1.0, f64::NAN], [0.0, 1.0]], &mut [1.0; 2], 2));
        // Where a pivot is small, not the determinant alone: the LU's decisions.
        let edges = [[[1e-6, 1.0], [0.0, 1e-6]], [[1e-12, 1.0], [-1e-12, 1.0]], [[1e-9, 1.0], [1e-9, 1.0 + 1e-20]]];
        for s in edges {
            assert_eq!(solve_small(&s, &mut [1.0; 2], 2), Lu::new_partial(&s, 2).is_ok(), "{s:?}");
        }
        // Nearly singular both ways: `a b'` plus `e` times noise, the second pivot about `e`.
        for e in [1e-10, 1e-14] {
            for _ in 0..1000 {
                let (a, b) = ([next(), next()], [next(), next()]);
                let s: [[f64; 2]; 2] = core::array::from_fn(|r| core::array::from_fn(|c| a[r] * b[c] + e * next()));
                assert_eq!(solve_small(&s, &mut [1.0; 2], 2), Lu::new_partial(&s, 2).is_ok(), "{s:?}");
            }
        }
        for x in [f64::NAN, f64::INFINITY] {
            assert!(!solve_small(&[[x]], &mut [1.0], 1));
        }
    }
}
