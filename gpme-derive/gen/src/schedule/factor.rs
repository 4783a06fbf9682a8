//! Factoring sums: a factor that several terms of a sum share is multiplied once.
//!
//! The recursions build products of monomials, so the arena holds their expansions:
//! `c1*c2*c3 - c1*s2*s3` where one would write `c1*(c2*c3 - s2*s3)`, and the inner sum is often
//! a node of its own already (here the cosine of `q2 + q3`, which hash-consing then shares).
//! Pairing in `share.rs` cannot see this: the two products have no pair of factors in common
//! but `c1` with different partners. This pass rewrites every sum greedily, in the manner of
//! multivariate Horner schemes: the factor in the most terms (a symbol or computed node, or a
//! coefficient's magnitude), if at least two, is taken out of them, and the quotient and the
//! other terms are factored again. `k` terms sharing a factor cost `k` multiplications by it
//! before and one after.
//!
//! It changes only how a value is grouped, so results agree with the unfactored program up to
//! rounding. Since a product that another expression also needs is computed anyway, taking a
//! factor out of it can cost more than it saves; [`super::Program::cheapest`] schedules the
//! roots as built and factored two ways, and keeps a factored program only where it is clearly
//! cheaper.

use crate::expr::{reachable, Arena, Id, Node};
use crate::num::Num;
use std::collections::BTreeMap;

/// The nodes of `roots`, rebuilt with every sum factored (new nodes go to the end of the
/// arena). A term that something else among the roots' nodes also reads is computed anyway;
/// with `own_terms_only`, only terms read by their sum alone have a factor taken out of them.
pub fn factor_roots(a: &mut Arena, roots: &[Id], own_terms_only: bool) -> Vec<Id> {
    let live = reachable(a, roots);
    let mut readers = vec![0usize; live.len()];
    for r in roots {
        readers[r.index()] += 1;
    }
    for i in (0..live.len()).filter(|&i| live[i]) {
        let mut kids = a.children(Id::from_index(i));
        kids.dedup();
        for c in kids {
            readers[c.index()] += 1;
        }
    }
    let mut memo: BTreeMap<Id, Id> = BTreeMap::new();
    for i in (0..live.len()).filter(|&i| live[i]) {
        let id = Id::from_index(i);
        let mapped = |memo: &BTreeMap<Id, Id>, x: &Id| memo.get(x).copied().unwrap_or(*x);
        let out = match a.node(id).clone() {
            Node::Num(_) | Node::Sym(_) => id,
            Node::Add(ts) => {
                let (mut own, mut shared) = (Vec::new(), Vec::new());
                for t in ts.iter() {
                    match !own_terms_only || readers[t.index()] == 1 {
                        true => own.push(mapped(&memo, t)),
                        false => shared.push(mapped(&memo, t)),
                    }
                }
                let own = horner(a, &own);
                shared.push(own);
                a.add(&shared)
            }
            Node::Mul(fs) => {
                let fs: Vec<Id> = fs.iter().map(|f| mapped(&memo, f)).collect();
                a.mul(&fs)
            }
            Node::Pow(b, k) => {
                let b = mapped(&memo, &b);
                a.pow(b, k)
            }
            Node::Call(f, x) => {
                let x = mapped(&memo, &x);
                a.call(f, x)
            }
        };
        memo.insert(id, out);
    }
    roots.iter().map(|r| memo[r]).collect()
}

/// What a sum's term is made of: its coefficient and its factors with their (positive) powers.
fn parts(a: &Arena, t: Id) -> (Num, BTreeMap<Id, i32>) {
    let mut coef = Num::ONE;
    let mut powers = BTreeMap::new();
    let put = |f: Id, powers: &mut BTreeMap<Id, i32>| match *a.node(f) {
        Node::Pow(b, k) if k > 0 => *powers.entry(b).or_insert(0) += k,
        _ => *powers.entry(f).or_insert(0) += 1,
    };
    match a.node(t) {
        Node::Num(n) => coef = *n,
        Node::Mul(fs) => {
            for &f in fs.iter() {
                match a.as_num(f) {
                    Some(n) => coef = coef.mul(n),
                    None => put(f, &mut powers),
                }
            }
        }
        _ => put(t, &mut powers),
    }
    (coef, powers)
}

/// What can be taken out of terms: a factor's first power, or a coefficient's magnitude.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Common {
    Factor(Id),
    Coefficient(Num),
}

/// The sum of `terms` (factored nodes), factored greedily.
fn horner(a: &mut Arena, terms: &[Id]) -> Id {
    let decomposed: Vec<(Num, BTreeMap<Id, i32>)> = terms.iter().map(|&t| parts(a, t)).collect();
    let mut counts: BTreeMap<Common, usize> = BTreeMap::new();
    for (coef, powers) in &decomposed {
        for &f in powers.keys() {
            *counts.entry(Common::Factor(f)).or_insert(0) += 1;
        }
        let magnitude = if coef.is_negative() { coef.neg() } else { *coef };
        // Only a rational coefficient: its reciprocal is exact, so the quotient's coefficients
        // are the terms' own, not `c * fl(1 / c)`.
        let rational = matches!(magnitude, Num::Rat(..));
        if rational && !magnitude.is_one() && !magnitude.is_zero() && !powers.is_empty() {
            *counts.entry(Common::Coefficient(magnitude)).or_insert(0) += 1;
        }
    }
    // The most shared; among equals a factor before a coefficient, then the earliest: the
    // choice depends only on the arena, so the output is deterministic.
    let best = counts.iter().filter(|(_, &n)| n >= 2).max_by_key(|(c, &n)| (n, std::cmp::Reverse(**c)));
    let Some((&common, _)) = best else { return a.add(terms) };
    let (mut quotient, mut rest) = (Vec::new(), Vec::new());
    for (k, (coef, powers)) in decomposed.iter().enumerate() {
        let t = terms[k];
        match common {
            Common::Factor(f) if powers.contains_key(&f) => {
                let inv = a.pow(f, -1);
                quotient.push(a.mul(&[t, inv]));
            }
            Common::Coefficient(c) if (*coef == c || *coef == c.neg()) && !powers.is_empty() => {
                let inv = a.num(c.recip().unwrap_or(Num::ONE));
                quotient.push(a.mul(&[t, inv]));
            }
            _ => rest.push(t),
        }
    }
    let inner = horner(a, &quotient);
    let by = match common {
        Common::Factor(f) => f,
        Common::Coefficient(c) => a.num(c),
    };
    let taken = a.mul(&[by, inner]);
    if rest.is_empty() {
        return taken;
    }
    let rest = horner(a, &rest);
    a.add(&[taken, rest])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::{eval, SymKind};
    use crate::schedule::Program;

    /// `c1*c2*c3 - c1*s2*s3` beside `z*(c2*c3 - s2*s3) + 3*c2*s3`: a rotation's entry expanded
    /// as the recursions build it, and its inner sum in another expression.
    fn rotation_like(a: &mut Arena) -> (Vec<Id>, [Id; 2]) {
        let s: Vec<Id> = (0..6).map(|i| a.sym(&format!("q{i}"), SymKind::Coord(i))).collect();
        let (c1, c2, c3, s2, s3, z) = (s[0], s[1], s[2], s[3], s[4], s[5]);
        let (p, q) = (a.mul(&[c1, c2, c3]), a.mul(&[c1, s2, s3]));
        let expanded = a.sub(p, q);
        let (p, q) = (a.mul(&[c2, c3]), a.mul(&[s2, s3]));
        let inner = a.sub(p, q);
        let k = a.int(3);
        let (scaled, with_k) = (a.mul(&[inner, z]), a.mul(&[k, c2, s3]));
        let other = a.add(&[scaled, with_k]);
        (s, [expanded, other])
    }

    fn at(kind: &SymKind) -> Option<f64> {
        match kind {
            SymKind::Coord(i) => Some([0.3, -1.2, 0.7, 2.1, -0.4, 1.9][*i]),
            _ => None,
        }
    }

    #[test]
    fn a_factor_in_several_terms_is_taken_out_and_the_quotient_shared() {
        let mut a = Arena::new();
        let (s, roots) = rotation_like(&mut a);
        let factored = factor_roots(&mut a, &roots, false);
        // c1 * (c2*c3 - s2*s3), reading the sum that the second root also has.
        let (p, q) = (a.mul(&[s[1], s[2]]), a.mul(&[s[3], s[4]]));
        let inner = a.sub(p, q);
        assert_eq!(factored[0], a.mul(&[s[0], inner]));
        let (before, after) = (Program::new(&a, &roots).ops(), Program::new(&a, &factored).ops());
        assert!(after.total() < before.total(), "{before:?} -> {after:?}");
        let (x, y) = (eval(&a, &roots, &at).unwrap(), eval(&a, &factored, &at).unwrap());
        assert!(x.iter().zip(&y).all(|(x, y)| (x - y).abs() < 1e-14), "{x:?} vs {y:?}");
    }

    /// The program kept computes the roots, in the arena as factoring left it. (That a program
    /// stays right when the arena grows after it is made is the schedule's test
    /// `a_shared_part_found_later_in_the_arena_is_computed_first`.)
    #[test]
    fn the_cheapest_program_computes_the_roots() {
        let mut a = Arena::new();
        let (_, roots) = rotation_like(&mut a);
        let want = eval(&a, &roots, &at).unwrap();
        let program = Program::cheapest(&mut a, &roots);
        assert_ne!(program.roots, roots.to_vec(), "factoring is cheaper here");
        let got = program.eval(&a, &at).unwrap();
        assert!(want.iter().zip(&got).all(|(x, y)| (x - y).abs() < 1e-14), "{want:?} vs {got:?}");
    }
}
