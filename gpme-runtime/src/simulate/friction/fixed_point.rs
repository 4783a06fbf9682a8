//! Substitution on the normal forces with Aitken's relaxation: the loop for every form of
//! eq. (12), and where Newton's method ([`super::newton`]) does not converge.

use super::super::error::FRICTION_TREND_WINDOW;
use super::super::{finite, Settings, SimError};
use super::Resolved;
use crate::gpme;
use crate::lugre::LuGre;
use crate::model::NormalForceMap;
use crate::state::State;

/// Iterates from the normal forces `warm` (the last stage's, which are close) until no `f_n`
/// changes by more than `settings.friction_tolerance * (1 + |f_n|)`. `mu` are the LuGre
/// coefficients at `s`, which do not depend on `f_n`; `solve` gives `qdd` for friction forces.
/// Inlined into the stage, so that the solves index with the split's constants where the model
/// declares them ([`crate::Model::split`]).
#[inline(always)]
pub(super) fn resolve<const N: usize>(
    map: &NormalForceMap<N>,
    s: &State<N>,
    lugre: &[LuGre; N],
    mu: &[f64; N],
    warm: [f64; N],
    settings: &Settings,
    solve: impl Fn(&[f64; N]) -> Result<[f64; N], SimError<N>>,
) -> Result<Resolved<N>, SimError<N>> {
    let (force0, force1) = (&map.f0, &map.f1);
    let mut friction = [0.0; N];
    let mut normal = warm;
    let mut iterations = 0;
    let (mut relaxation, mut previous_residual) = (1.0f64, [0.0; N]);
    // The last FRICTION_TREND_WINDOW + 1 changes, ring-buffered, to report the trend on failure.
    let mut history = [0.0f64; FRICTION_TREND_WINDOW + 1];
    loop {
        for j in 0..N {
            friction[j] = lugre[j].force(mu[j], normal[j]);
        }
        let qdd = solve(&friction)?;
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
            return Err(SimError::NonFinite { t: s.t, stage_t: s.t, last: *s });
        }
        history[iterations % history.len()] = change;
        if change <= settings.friction_tolerance {
            return Ok(Resolved { qdd, friction, normal_force: f_new, iterations, fell_back: false });
        }
        // Plain substitution oscillates or diverges when friction feeds back strongly on the
        // normal forces: Aitken's dynamic relaxation (as in partitioned fluid-structure
        // coupling) scales each update by a factor fitted to the last two residuals
        // r = f_n(new) - f_n.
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
        if iterations >= settings.friction_max_iterations {
            // `iterations - FRICTION_TREND_WINDOW`, or the first iteration if there were fewer.
            let earlier = history[iterations.saturating_sub(FRICTION_TREND_WINDOW).max(1) % history.len()];
            return Err(SimError::FrictionNotConverged {
                t: s.t,
                stage_t: s.t,
                iterations,
                change,
                grew: change > earlier,
                last: *s,
            });
        }
    }
}
