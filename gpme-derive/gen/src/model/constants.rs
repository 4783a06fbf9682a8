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

#[cfg(test)]
mod tests {
    use std::str::FromStr;

    /// The first error message for a two-link arm with `mass` on link 1 and `cons = 0` as its
    /// constraint, or `None` if it validates.
    fn error(mass: &str, cons: &str) -> Option<String> {
        let src = "pub mod m { params { a: 0.3 } coordinates { q1, q2 }
            link revolute { theta: q1, a: 0.5, alpha: 0 deg, mass: MASS }
            link revolute { theta: q2, a: 0.4, alpha: 0 deg, mass: 1.0 }
            point E: link 2, [0, 0, 0]; constraint c: CONS = 0; independent { q1 } }";
        let src = src.replace("MASS", mass).replace("CONS", cons);
        let tokens = proc_macro2::TokenStream::from_str(&src).ok()?;
        crate::parse(tokens).err().map(|e| e.to_string())
    }

    #[test]
    fn division_by_zero_also_after_folding() {
        for (mass, cons) in [("1/0", "E.x"), ("1/(2-2)", "E.x"), ("a/(a-a)", "E.x"), ("1", "1/(q1-q1)")] {
            assert!(error(mass, cons).is_some_and(|e| e.contains("division by zero")), "{mass}, {cons}");
        }
        // Zero only as a point coordinate (E.z of a planar arm), or only over the stand-ins.
        assert!(error("1", "1/E.z").is_some_and(|e| e.contains("division by zero")));
        assert!(error("1", "1/(E.x - E.x)").is_some_and(|e| e.contains("division by zero")));
        assert!(error("1", "E.z^-2").is_some_and(|e| e.contains("negative power")));
        assert!(error("1", "sqrt(E.z)").is_some_and(|e| e.contains("infinite derivative")));
        assert!(error("1", "ln(E.z)").is_some_and(|e| e.contains("not a finite number")));
    }

    #[test]
    fn constants_stay_finite_and_in_range() {
        assert!(error("1e400", "E.x").is_some_and(|e| e.contains("not a finite number")));
        assert!(error("1e300", "E.x").is_some_and(|e| e.contains("too large")));
        assert!(error("1e-320", "E.x").is_some_and(|e| e.contains("too small")));
        assert!(error("1e10 * 1e10", "E.x").is_some_and(|e| e.contains("folds to a constant")));
        assert!(error("1", "exp(1000)").is_some_and(|e| e.contains("not a finite number")));
        assert!(error("1", "E.x / 1e-10 / 1e-10").is_some_and(|e| e.contains("folds to a constant")));
        assert!(error("2^5000", "E.x").is_some_and(|e| e.contains("exponent")));
        assert!(error("((a^100)^100)^100", "E.x").is_some_and(|e| e.contains("exponent")));
        assert_eq!(error("1.0", "(E.x / a)^2 - 1"), None);
        // The bounds the README states: magnitudes up to 1e15, down to 1e-15.
        assert_eq!(error("1e15", "E.x"), None);
        assert!(error("2e15", "E.x").is_some_and(|e| e.contains("too large")));
        assert_eq!(error("1e-15", "E.x"), None);
        assert!(error("5e-16", "E.x").is_some_and(|e| e.contains("too small")));
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_stack_overflow() {
        let deep = format!("{}1{}", "(".repeat(500), ")".repeat(500));
        assert!(error(&deep, "E.x").is_some_and(|e| e.contains("nested deeper")));
        let minus = format!("{}1", "- ".repeat(500));
        assert!(error(&minus, "E.x").is_some_and(|e| e.contains("nested deeper")));
    }
}
