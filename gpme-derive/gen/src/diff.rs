//! Symbolic differentiation over the arena, memoised per (node, variable).
//!
//! Because the arena shares structure, the derivative of a shared subexpression is computed once
//! and shared too: the Jacobian of a point and the Jacobian of a constraint on that point use the
//! same nodes.

use crate::expr::{Arena, Func, Id, Node};
use std::collections::HashMap;

/// Memo of derivatives; keep one per arena for as long as derivatives are taken.
#[derive(Debug, Default)]
pub struct Differ {
    memo: HashMap<(Id, Id), Id>,
    depends: HashMap<(Id, Id), bool>,
}

impl Differ {
    pub fn new() -> Differ {
        Differ::default()
    }

    /// d e / d var, where `var` is a symbol node.
    pub fn diff(&mut self, a: &mut Arena, e: Id, var: Id) -> Id {
        if e == var {
            return a.one();
        }
        if !a.depends_on(e, var, &mut self.depends) {
            return a.zero();
        }
        if let Some(&d) = self.memo.get(&(e, var)) {
            return d;
        }
        let d = match a.node(e).clone() {
            Node::Num(_) | Node::Sym(_) => a.zero(),
            Node::Add(xs) => {
                let ds: Vec<Id> = xs.iter().map(|&x| self.diff(a, x, var)).collect();
                a.add(&ds)
            }
            Node::Mul(xs) => {
                let mut terms = Vec::new();
                for i in 0..xs.len() {
                    let di = self.diff(a, xs[i], var);
                    if a.is_zero(di) {
                        continue;
                    }
                    let mut fs: Vec<Id> = xs.iter().enumerate().filter(|&(j, _)| j != i).map(|(_, &x)| x).collect();
                    fs.push(di);
                    terms.push(a.mul(&fs));
                }
                a.add(&terms)
            }
            Node::Pow(b, k) => {
                let db = self.diff(a, b, var);
                let kk = a.int(k as i64);
                let p = a.pow(b, k - 1);
                a.mul(&[kk, p, db])
            }
            Node::Call(f, x) => {
                let dx = self.diff(a, x, var);
                let outer = match f {
                    Func::Sin => a.cos(x),
                    Func::Cos => {
                        let s = a.sin(x);
                        a.neg(s)
                    }
                    Func::Tan => {
                        let t = a.call(Func::Tan, x);
                        let t2 = a.pow(t, 2);
                        let one = a.one();
                        a.add(&[one, t2])
                    }
                    Func::Sqrt => {
                        let half = a.num(crate::num::Num::Rat(1, 2));
                        let r = a.pow(e, -1);
                        a.mul(&[half, r])
                    }
                    Func::Exp => e,
                    Func::Ln => a.pow(x, -1),
                };
                a.mul(&[outer, dx])
            }
        };
        self.memo.insert((e, var), d);
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::{eval, SymKind};

    #[test]
    fn rules() {
        let mut a = Arena::new();
        let x = a.sym("x", SymKind::Coord(0));
        let mut d = Differ::new();
        let s = a.sin(x);
        let c = a.cos(x);
        assert_eq!(d.diff(&mut a, s, x), c);
        let x3 = a.pow(x, 3);
        let dx3 = d.diff(&mut a, x3, x);
        let three = a.int(3);
        let x2 = a.pow(x, 2);
        assert_eq!(dx3, a.mul(&[three, x2]));
        let sq = a.call(Func::Sqrt, x);
        let dsq = d.diff(&mut a, sq, x);
        let v = eval(&a, &[dsq], &|k: &SymKind| (*k == SymKind::Coord(0)).then_some(4.0)).unwrap();
        assert!((v[0] - 0.25).abs() < 1e-15);
    }
}
