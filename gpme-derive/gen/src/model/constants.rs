//! Numeric checks: every expression lowered once, as the later stages will lower it, so that
//! division by zero, non-finite values and overflowing constants are spanned errors here and
//! never reach the arena of a validated model.

use super::Model;
use crate::chain::{self, lower, Env, Problem, Symbols};
use crate::expr::{Arena, SymKind};
use crate::linalg::V3;

/// The largest magnitude of a literal or of a constant that an expression folds to. Products of
/// a few such constants (masses times lengths squared, and so on) stay far from overflow.
pub const MAX_CONSTANT: f64 = 1e15;

/// The largest exponent, written or made by nesting powers.
pub const MAX_EXPONENT: i32 = 1024;

/// Lowers the chain, the points and the constraints of a resolved model in a scratch arena, the
/// constraints over the points' world coordinates (so that a zero that only appears there is
/// found too), and returns what lowering refused, each once.
pub(super) fn check(model: &Model) -> Vec<Problem> {
    let mut a = Arena::new();
    let syms = Symbols::new(&mut a, model);
    let (chain, mut problems) = chain::build_checked(&mut a, model, &syms);
    let world = chain::world_frames(&mut a, &chain, &syms);
    let env = Env::new(&syms, &[]);
    let points: Vec<V3> = model
        .points
        .iter()
        .map(|p| {
            let r = [0, 1, 2].map(|k| lower(&mut a, &env, &p.position[k]));
            chain::point_world(&mut a, &chain, &world, p.link, r)
        })
        .collect();
    problems.extend(env.problems.into_inner());
    // Constraints twice: over stand-ins for the point coordinates, as they are differentiated,
    // and over the world coordinates they stand for.
    let stand_in: Vec<V3> = (0..model.points.len())
        .map(|k| [0, 1, 2].map(|r| a.sym(&format!("P{k}.{r}"), SymKind::Placeholder(3 * k + r))))
        .collect();
    for points in [&stand_in, &points] {
        let env = Env::new(&syms, points);
        for c in &model.constraints {
            let l = lower(&mut a, &env, &c.lhs);
            let r = lower(&mut a, &env, &c.rhs);
            a.sub(l, r);
        }
        problems.extend(env.problems.into_inner());
    }
    let mut seen = std::collections::BTreeSet::new();
    problems.retain(|(span, msg)| seen.insert((format!("{span:?}"), msg.clone())));
    problems
}
