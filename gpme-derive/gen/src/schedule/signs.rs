//! Signs after sharing: negations folded into the sums that read them, and sums left equal up to
//! sign computed once.

use super::Op;
use crate::expr::Id;
use std::collections::HashMap;

/// Two-term sums that are equal, or one the negation of the other (`-x4 - x3` beside `x3 + x4`,
/// which sharing leaves where `-c2*s3 - s2*c3` met `c2*s3 + s2*c3`), are computed once: the
/// later reads the earlier, with its sign (a negation: it folds into the sums that read it, and a
/// product that reads it computes `-x` as a statement of its own, counted free).
pub(super) fn merge_equal_pairs(ops: &mut HashMap<Id, Op>) {
    let mut pairs: Vec<Id> =
        ops.iter().filter(|(_, op)| matches!(op, Op::Sum(ts) if ts.len() == 2)).map(|(id, _)| *id).collect();
    pairs.sort();
    let mut first: HashMap<(Id, Id, bool), (Id, bool)> = HashMap::new();
    for id in pairs {
        let Some(Op::Sum(ts)) = ops.get(&id) else { continue };
        let [(n0, x0), (n1, x1)] = ts[..] else { continue };
        let ((x, nx), y) = if x0 <= x1 { ((x0, n0), x1) } else { ((x1, n1), x0) };
        match first.get(&(x, y, n0 != n1)) {
            Some(&(earlier, sign)) => {
                let negative = sign != nx;
                ops.insert(id, Op::Prod { negative, coef: None, num: vec![(earlier, 1)], den: vec![] });
            }
            None => {
                first.insert((x, y, n0 != n1), (id, nx));
            }
        }
    }
}

/// A sum's term that is a product of one factor and a sign alone (`-x`, which sharing leaves
/// where `-x*y` and `x*y` met) takes the sign itself and reads the factor.
pub(super) fn fold_negations(ops: &mut HashMap<Id, Op>) {
    let negation = |op: Option<&Op>| match op {
        Some(Op::Prod { negative: true, coef: None, num, den })
            if den.is_empty() && num.len() == 1 && num[0].1 == 1 =>
        {
            Some(num[0].0)
        }
        _ => None,
    };
    let sums: Vec<Id> = ops.iter().filter(|(_, op)| matches!(op, Op::Sum(_))).map(|(id, _)| *id).collect();
    for s in sums {
        let Some(Op::Sum(ts)) = ops.get(&s) else { continue };
        let folded: Vec<(bool, Id)> =
            ts.iter().map(|&(neg, t)| negation(ops.get(&t)).map_or((neg, t), |x| (!neg, x))).collect();
        ops.insert(s, Op::Sum(folded));
    }
}

#[cfg(test)]
mod tests {
    use crate::expr::{Arena, SymKind};
    use crate::schedule::{Ops, Program};

    /// `-c2*s3 - s2*c3` is the negation of `c2*s3 + s2*c3`: one addition, read with a sign.
    #[test]
    fn a_sum_equal_to_another_up_to_sign_is_read_from_it() {
        let mut a = Arena::new();
        let [c2, s3, s2, c3] = [0, 1, 2, 3].map(|i| a.sym(&format!("q{i}"), SymKind::Coord(i)));
        let (x, y) = (a.mul(&[c2, s3]), a.mul(&[s2, c3]));
        let sum = a.add(&[x, y]);
        let (nx, ny) = (a.neg(x), a.neg(y));
        let negated = a.add(&[nx, ny]);
        assert_ne!(sum, negated);
        let z = a.sym("z", SymKind::Coord(4));
        let scaled = a.mul(&[negated, z]);
        let p = Program::new(&a, &[sum, scaled]);
        assert_eq!(p.ops(), Ops { adds: 1, muls: 3, divs: 0, calls: 0 });
        let v = p.eval(&a, &|k: &SymKind| match k {
            SymKind::Coord(i) => Some([2.0, 3.0, 5.0, 7.0, 11.0][*i]),
            _ => None,
        });
        assert_eq!(v, Ok(vec![41.0, -451.0]));
    }
}
