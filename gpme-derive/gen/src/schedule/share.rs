//! Sharing in products and sums: what several of them have in common is computed once.
//!
//! The arena keeps products flat and sorted (`c0*c2` and `c0*c2*c3` are two unrelated nodes),
//! which makes hash-consing canonical but leaves multiplications on the table: two products
//! that differ only in their coefficient or sign (`-s1*x33`, `s1*x33`) or that contain the same
//! pair of factors each multiply that pair themselves; sums likewise. This pass turns the
//! scheduled products into binary chains by repeatedly taking the pair of factors (a
//! coefficient counts as one) that occurs in the most products, at least two, computing it once
//! and putting it in their place (the greedy pairing of Paar's algorithm for common
//! subexpressions); then the same for the terms of sums, up to a common sign. A pair that is
//! already a scheduled product without a sign, or a scheduled two-term sum, is read from it.
//!
//! It only regroups (`a*b*c` as `(a*b)*c`), so values agree with the flat program up to the
//! rounding of a reordered product or sum; the property tests compare the emitted code with the
//! numeric path on random states.

use super::pairs::{take_pair, PairCounts};
use super::Op;
use crate::expr::Id;
use crate::num::Num;
use std::collections::hash_map::Entry;
use std::collections::HashMap;

/// A product's factors, each repeated by its power, sorted, with its coefficient (its magnitude;
/// the sign stays with the product) as one more factor: the multiset this pass regroups, so that
/// `k*s3*x5` and `k*c3*x5` share `k*x5`.
type Monomial = Vec<Id>;

/// Coefficients stand in monomials as ids from here up, the `k`-th distinct one as `COEF + k`:
/// far past any arena or any pair this pass makes.
const COEF: usize = 1 << 31;

/// Regroups the products in `ops`, returning the new pair products, whose ids start at `next_id`
/// (past the arena), in creation order: each one's operands precede it.
pub(super) fn products(ops: &mut HashMap<Id, Op>, next_id: usize) -> Vec<(Id, Op)> {
    let mut owners: Vec<Id> =
        ops.keys().copied().filter(|id| matches!(&ops[id], Op::Prod { den, .. } if den.is_empty())).collect();
    owners.sort();
    let mut coefs: Vec<Num> = Vec::new();
    let mut monos: Vec<Monomial> = owners.iter().map(|id| monomial(&ops[id], &mut coefs)).collect();
    // Products with no sign, by their current factors: a pair that is one of them is reused
    // rather than computed again.
    let mut plain: HashMap<Monomial, Id> = HashMap::new();
    for (k, id) in owners.iter().enumerate() {
        if matches!(ops[id], Op::Prod { negative: false, .. }) {
            plain.insert(monos[k].clone(), *id);
        }
    }
    let mut pairs: PairCounts<(Id, Id)> = PairCounts::default();
    for (k, m) in monos.iter().enumerate() {
        pairs.add(k, &factor_pairs(m));
    }
    let mut made: Vec<(Id, Op)> = Vec::new();
    while let Some((x, y)) = pairs.most_common() {
        let pair = vec![x, y];
        let p = match plain.get(&pair) {
            Some(&p) => p,
            None => {
                let p = Id::from_index(next_id + made.len());
                made.push((p, prod_of(&pair, &coefs)));
                plain.insert(pair.clone(), p);
                p
            }
        };
        for k in pairs.holders((x, y)) {
            let m = &mut monos[k];
            let old = m.clone();
            if owners[k] == p || !take_pair(m, x, y) {
                continue;
            }
            m.push(p);
            m.sort();
            pairs.remove(&factor_pairs(&old));
            pairs.add(k, &factor_pairs(m));
            if plain.get(&old) == Some(&owners[k]) {
                plain.remove(&old);
                plain.insert(m.clone(), owners[k]);
            }
        }
    }
    for (k, id) in owners.iter().enumerate() {
        let regrouped = prod_of(&monos[k], &coefs);
        if let (Some(Op::Prod { coef, num, .. }), Op::Prod { coef: c, num: n, .. }) = (ops.get_mut(id), regrouped) {
            (*coef, *num) = (c, n);
        }
    }
    made
}

/// A sum's terms as `(term, negative)`, sorted.
type Terms = Vec<(Id, bool)>;

/// Regroups the sums in `ops` as [`products`] does the products: the pair of terms in the most
/// sums, up to a common sign (`a - b` is shared with `b - a` as its negation), is added once.
pub(super) fn sums(ops: &mut HashMap<Id, Op>, next_id: usize) -> Vec<(Id, Op)> {
    let mut owners: Vec<Id> =
        ops.iter().filter(|(_, op)| matches!(op, Op::Sum(ts) if ts.len() >= 3)).map(|(id, _)| *id).collect();
    owners.sort();
    let mut terms: Vec<Terms> = owners
        .iter()
        .map(|id| match &ops[id] {
            Op::Sum(ts) => {
                let mut t: Terms = ts.iter().map(|&(neg, x)| (x, neg)).collect();
                t.sort();
                t
            }
            _ => Vec::new(),
        })
        .collect();
    // Two-term sums already scheduled, by their terms with the first one positive: a pair that
    // is one of them (or its negation) is read from it.
    let mut known: HashMap<(Id, Id, bool), (Id, bool)> = HashMap::new();
    let mut two_term: Vec<(&Id, &Op)> =
        ops.iter().filter(|(_, op)| matches!(op, Op::Sum(ts) if ts.len() == 2)).collect();
    two_term.sort_by_key(|(id, _)| **id);
    for (id, op) in two_term {
        if let Op::Sum(ts) = op {
            if let [(n0, x0), (n1, x1)] = ts[..] {
                let ((x, nx), (y, ny)) = if x0 <= x1 { ((x0, n0), (x1, n1)) } else { ((x1, n1), (x0, n0)) };
                known.entry((x, y, nx != ny)).or_insert((*id, nx));
            }
        }
    }
    let mut pairs: PairCounts<(Id, Id, bool)> = PairCounts::default();
    for (k, t) in terms.iter().enumerate() {
        pairs.add(k, &term_pairs(t));
    }
    let mut made: Vec<(Id, Op)> = Vec::new();
    while let Some((x, y, differ)) = pairs.most_common() {
        // The pair as `x + y` or `x - y`; `negated` when the node read holds `-x - y` or `-x + y`.
        let (p, negated) = match known.get(&(x, y, differ)) {
            Some(&found) => found,
            None => {
                let p = Id::from_index(next_id + made.len());
                made.push((p, Op::Sum(vec![(false, x), (differ, y)])));
                known.insert((x, y, differ), (p, false));
                (p, false)
            }
        };
        for k in pairs.holders((x, y, differ)) {
            let old = terms[k].clone();
            if !read_pair(&mut terms[k], (x, y, differ), (p, negated)) {
                continue;
            }
            pairs.remove(&term_pairs(&old));
            pairs.add(k, &term_pairs(&terms[k]));
            // A sum down to two terms is itself a pair that later sums can read.
            if let [(x0, n0), (x1, n1)] = terms[k][..] {
                known.entry((x0, x1, n0 != n1)).or_insert((owners[k], n0));
            }
        }
    }
    // A pair that only one sum holds is not worth a new addition, but one already scheduled as
    // a two-term sum costs nothing to read (in the paper arm's `terms`, `a + b + c` stood beside
    // `d = a + b`). A sum brought down to two terms here is such a pair for the others, so the
    // sums are read again while that happens. (`known` never offers a sum itself: a sum enters
    // it at two terms, when it has no pairs left.)
    let mut grew = true;
    while grew {
        grew = false;
        for k in 0..terms.len() {
            let mut read = true;
            while read {
                read = false;
                for pair in term_pairs(&terms[k]) {
                    let Some(&found) = known.get(&pair) else { continue };
                    if read_pair(&mut terms[k], pair, found) {
                        if let [(x0, n0), (x1, n1)] = terms[k][..] {
                            if let Entry::Vacant(e) = known.entry((x0, x1, n0 != n1)) {
                                e.insert((owners[k], n0));
                                grew = true;
                            }
                        }
                        read = true;
                        break;
                    }
                }
            }
        }
    }
    for (k, id) in owners.iter().enumerate() {
        // Positive terms first, so that the emitted sum starts without a negation.
        let mut ts: Vec<(bool, Id)> = terms[k].iter().map(|&(x, neg)| (neg, x)).collect();
        ts.sort_by_key(|&(neg, x)| (neg, x));
        ops.insert(*id, Op::Sum(ts));
    }
    made
}

/// Puts `p` in place of the terms `x` and `y` of the sum `t` (`p` is `x + y`, or `x - y` where
/// `differ`; its negation where `negated`); false, leaving `t` alone, unless `t` has three terms
/// or more and holds `x` and `y` with signs that differ where `differ` does. A sum that already
/// reads `p` with the same sign is left as it is (a term twice); with the other sign the two
/// cancel, unless nothing would be left (an empty sum).
fn read_pair(t: &mut Terms, (x, y, differ): (Id, Id, bool), (p, negated): (Id, bool)) -> bool {
    if t.len() < 3 {
        return false;
    }
    let Some(i) = t.iter().position(|&(f, _)| f == x) else { return false };
    let Some(j) = t.iter().position(|&(f, _)| f == y) else { return false };
    if (t[i].1 != t[j].1) != differ {
        return false;
    }
    let sign = t[i].1 != negated;
    if t.contains(&(p, sign)) || (t.len() == 3 && t.contains(&(p, !sign))) {
        return false;
    }
    let (lo, hi) = if i < j { (i, j) } else { (j, i) };
    t.remove(hi);
    t.remove(lo);
    match t.iter().position(|&term| term == (p, !sign)) {
        Some(c) => {
            t.remove(c);
        }
        None => t.push((p, sign)),
    }
    t.sort();
    true
}

fn monomial(op: &Op, coefs: &mut Vec<Num>) -> Monomial {
    let Op::Prod { coef, num, .. } = op else { return Vec::new() };
    let mut m: Monomial = num.iter().flat_map(|&(f, k)| std::iter::repeat_n(f, k.max(0) as usize)).collect();
    if let Some(c) = coef {
        let k = coefs.iter().position(|d| d == c).unwrap_or_else(|| {
            coefs.push(*c);
            coefs.len() - 1
        });
        m.push(Id::from_index(COEF + k));
    }
    m.sort();
    m
}

/// The positive product of the factors of `m`, its coefficient (if any) put back.
fn prod_of(m: &[Id], coefs: &[Num]) -> Op {
    let coef = m.iter().find(|f| f.index() >= COEF).map(|f| coefs[f.index() - COEF]);
    let factors: Vec<Id> = m.iter().copied().filter(|f| f.index() < COEF).collect();
    Op::Prod { negative: false, coef, num: runs(&factors), den: vec![] }
}

/// Sorted factors as `(factor, power)` runs.
fn runs(m: &[Id]) -> Vec<(Id, i32)> {
    let mut out: Vec<(Id, i32)> = Vec::new();
    for &f in m {
        match out.last_mut() {
            Some((g, k)) if *g == f => *k += 1,
            _ => out.push((f, 1)),
        }
    }
    out
}

/// The distinct pairs of factors of a monomial.
fn factor_pairs(m: &[Id]) -> Vec<(Id, Id)> {
    let mut out: Vec<(Id, Id)> = (0..m.len()).flat_map(|i| (i + 1..m.len()).map(move |j| (m[i], m[j]))).collect();
    out.sort();
    out.dedup();
    out
}

/// The distinct pairs of terms of a sum of three or more (as `(x, y, signs differ)`); a sum of
/// two is left whole, since a pair would be all of it.
fn term_pairs(t: &Terms) -> Vec<(Id, Id, bool)> {
    if t.len() < 3 {
        return Vec::new();
    }
    let mut out: Vec<(Id, Id, bool)> =
        (0..t.len()).flat_map(|i| (i + 1..t.len()).map(move |j| (t[i].0, t[j].0, t[i].1 != t[j].1))).collect();
    out.sort();
    out.dedup();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn id(i: usize) -> Id {
        Id::from_index(i)
    }

    fn prod(negative: bool, coef: Option<i64>, fs: &[usize]) -> Op {
        Op::Prod {
            negative,
            coef: coef.map(crate::num::Num::int),
            num: runs(&fs.iter().map(|&f| id(f)).collect::<Vec<_>>()),
            den: vec![],
        }
    }

    fn factors(op: &Op) -> Vec<(Id, i32)> {
        match op {
            Op::Prod { num, .. } => num.clone(),
            _ => panic!("not a product"),
        }
    }

    fn terms(op: &Op) -> Vec<(bool, Id)> {
        match op {
            Op::Sum(ts) => ts.clone(),
            _ => panic!("not a sum"),
        }
    }

    #[test]
    fn a_sub_product_is_computed_once() {
        // 10 = c0*c2, 11 = c0*c2*c3, 12 = 3*c0*c2*c3: 1 + 2 + 3 muls flat, 1 + 1 + 1 shared.
        let mut ops = HashMap::from([
            (id(10), prod(false, None, &[0, 2])),
            (id(11), prod(false, None, &[0, 2, 3])),
            (id(12), prod(false, Some(3), &[0, 2, 3])),
        ]);
        let made = products(&mut ops, 100);
        assert!(made.is_empty(), "every pair is an existing product: {made:?}");
        assert_eq!(factors(&ops[&id(11)]), vec![(id(3), 1), (id(10), 1)]);
        assert_eq!(factors(&ops[&id(12)]), vec![(id(11), 1)]);
    }

    #[test]
    fn products_that_differ_by_sign_share_the_rest() {
        // -s1*x33 and 2*s1*x33: one new product s1*x33, then a sign and a coefficient.
        let mut ops = HashMap::from([(id(40), prod(true, None, &[1, 33])), (id(41), prod(false, Some(2), &[1, 33]))]);
        let made = products(&mut ops, 100);
        assert_eq!(made.len(), 1);
        assert_eq!(factors(&made[0].1), vec![(id(1), 1), (id(33), 1)]);
        assert_eq!(factors(&ops[&id(40)]), vec![(id(100), 1)]);
        assert_eq!(factors(&ops[&id(41)]), vec![(id(100), 1)]);
    }

    #[test]
    fn a_coefficient_is_a_factor_like_the_others() {
        // 50 = 7*s3*x5 and 51 = -7*c3*x5 share 7*x5: 2 + 2 muls become 1 + 1 + 1.
        let mut ops = HashMap::from([(id(50), prod(false, Some(7), &[3, 5])), (id(51), prod(true, Some(7), &[4, 5]))]);
        let made = products(&mut ops, 100);
        assert_eq!(made.len(), 1);
        assert!(
            matches!(&made[0].1, Op::Prod { negative: false, coef: Some(c), num, .. } if *c == crate::num::Num::int(7) && num == &vec![(id(5), 1)])
        );
        assert!(
            matches!(&ops[&id(50)], Op::Prod { negative: false, coef: None, num, .. } if num == &vec![(id(3), 1), (id(100), 1)])
        );
        assert!(
            matches!(&ops[&id(51)], Op::Prod { negative: true, coef: None, num, .. } if num == &vec![(id(4), 1), (id(100), 1)])
        );
    }

    #[test]
    fn powers_count_as_repeated_factors() {
        let mut ops = HashMap::from([(id(20), prod(false, None, &[5, 5, 6])), (id(21), prod(false, None, &[5, 5, 7]))]);
        let made = products(&mut ops, 100);
        assert_eq!(made.len(), 1);
        assert_eq!(factors(&made[0].1), vec![(id(5), 2)]);
        assert_eq!(factors(&ops[&id(20)]), vec![(id(6), 1), (id(100), 1)]);
    }

    #[test]
    fn sums_share_a_pair_of_terms_up_to_its_sign() {
        // 30 = a + b + c, 31 = -a - b + d, 32 = a + b - e: one new a + b, read three times.
        let t = |neg: bool, i: usize| (neg, id(i));
        let mut ops = HashMap::from([
            (id(30), Op::Sum(vec![t(false, 1), t(false, 2), t(false, 3)])),
            (id(31), Op::Sum(vec![t(true, 1), t(true, 2), t(false, 4)])),
            (id(32), Op::Sum(vec![t(false, 1), t(false, 2), t(true, 5)])),
        ]);
        let made = sums(&mut ops, 100);
        assert_eq!(made.len(), 1);
        assert!(matches!(&made[0].1, Op::Sum(ts) if ts == &vec![t(false, 1), t(false, 2)]));
        let terms = |i: usize| terms(&ops[&id(i)]);
        assert_eq!(terms(30), vec![t(false, 3), t(false, 100)]);
        assert_eq!(terms(31), vec![t(false, 4), t(true, 100)]);
        assert_eq!(terms(32), vec![t(false, 100), t(true, 5)]);
    }

    #[test]
    fn a_scheduled_two_term_sum_is_read_with_its_sign_and_cancels_its_negation() {
        // 60 = -a + b is scheduled; 61 = a - b + c reads it negated; 62 = -a + b + d + (-60)
        // would hold 60 and its negation: the two cancel, leaving d.
        let t = |neg: bool, i: usize| (neg, id(i));
        let mut ops = HashMap::from([
            (id(60), Op::Sum(vec![t(true, 1), t(false, 2)])),
            (id(61), Op::Sum(vec![t(false, 1), t(true, 2), t(false, 3)])),
            (id(62), Op::Sum(vec![t(true, 1), t(false, 2), t(false, 4), t(true, 60)])),
        ]);
        let made = sums(&mut ops, 100);
        assert!(made.is_empty(), "{made:?}");
        let terms = |i: usize| terms(&ops[&id(i)]);
        assert_eq!(terms(61), vec![t(false, 3), t(true, 60)]);
        assert_eq!(terms(62), vec![t(false, 4)]);
    }

    #[test]
    fn a_pair_in_one_sum_is_read_from_a_scheduled_two_term_sum() {
        // 70 = a + b and 71 = a - b are scheduled; 72 = a + b + c and 73 = -a + b + d hold their
        // pairs alone, which is no reason for a new sum, but reason to read the ones there.
        let t = |neg: bool, i: usize| (neg, id(i));
        let mut ops = HashMap::from([
            (id(70), Op::Sum(vec![t(false, 1), t(false, 2)])),
            (id(71), Op::Sum(vec![t(false, 1), t(true, 2)])),
            (id(72), Op::Sum(vec![t(false, 1), t(false, 2), t(false, 3)])),
            (id(73), Op::Sum(vec![t(true, 1), t(false, 2), t(false, 4)])),
        ]);
        assert!(sums(&mut ops, 100).is_empty());
        let terms = |i: usize| terms(&ops[&id(i)]);
        assert_eq!(terms(72), vec![t(false, 3), t(false, 70)]);
        assert_eq!(terms(73), vec![t(false, 4), t(true, 71)]);
    }

    /// A scheduled sum read with its sign (`80 = -a + b` in `a - b + c` is `c - 80`), and a sum
    /// that the pass brings down to two terms read in turn by a sum before it (`79 = c - 80 + d`
    /// once 81 is `c - 80`): `d + 81`.
    #[test]
    fn a_read_pair_keeps_its_sign_and_a_sum_brought_to_two_terms_is_read_in_turn() {
        let t = |neg: bool, i: usize| (neg, id(i));
        let mut ops = HashMap::from([
            (id(80), Op::Sum(vec![t(true, 1), t(false, 2)])),
            (id(81), Op::Sum(vec![t(false, 1), t(true, 2), t(false, 3)])),
            (id(79), Op::Sum(vec![t(false, 3), t(true, 80), t(false, 4)])),
        ]);
        assert!(sums(&mut ops, 100).is_empty());
        let terms = |i: usize| terms(&ops[&id(i)]);
        assert_eq!(terms(81), vec![t(false, 3), t(true, 80)]);
        assert_eq!(terms(79), vec![t(false, 4), t(false, 81)]);
    }

    #[test]
    fn unshared_products_are_left_alone() {
        let mut ops = HashMap::from([(id(20), prod(false, None, &[1, 2, 3])), (id(21), prod(false, None, &[4, 5]))]);
        assert!(products(&mut ops, 100).is_empty());
        assert_eq!(factors(&ops[&id(20)]), vec![(id(1), 1), (id(2), 1), (id(3), 1)]);
    }
}
