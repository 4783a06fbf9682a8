//! Canonical construction: every arithmetic node is flattened, sorted, folded and merged here
//! before it is interned.

use super::{Arena, Func, Id, Node};
use crate::num::Num;
use std::collections::{BTreeMap, HashMap};

impl Arena {
    /// Splits a term into its numeric coefficient and the rest (`None` rest = pure constant).
    fn split_coeff(&mut self, id: Id) -> (Num, Option<Id>) {
        match self.node(id).clone() {
            Node::Num(n) => (n, None),
            Node::Mul(fs) => match self.as_num(fs[0]) {
                Some(c) => {
                    let rest = if fs.len() == 2 { fs[1] } else { self.intern(Node::Mul(fs[1..].into())) };
                    (c, Some(rest))
                }
                None => (Num::ONE, Some(id)),
            },
            _ => (Num::ONE, Some(id)),
        }
    }

    /// `c * rest`, with `rest` already canonical.
    fn scale(&mut self, c: Num, rest: Id) -> Id {
        if c.is_zero() {
            return self.zero();
        }
        if c.is_one() {
            return rest;
        }
        let cid = self.num(c);
        let mut fs: Vec<Id> = vec![cid];
        match self.node(rest) {
            Node::Mul(inner) => fs.extend(inner.iter().copied()),
            _ => fs.push(rest),
        }
        self.intern(Node::Mul(fs.into()))
    }

    /// The sum of `terms`: flattened, constants folded, like terms collected, sin^2 + cos^2 merged.
    pub fn add(&mut self, terms: &[Id]) -> Id {
        let mut flat = Vec::with_capacity(terms.len());
        for &t in terms {
            match self.node(t) {
                Node::Add(inner) => flat.extend(inner.iter().copied()),
                _ => flat.push(t),
            }
        }
        let mut constant = Num::ZERO;
        let mut coeffs: BTreeMap<Id, Num> = BTreeMap::new();
        for t in flat {
            match self.split_coeff(t) {
                (c, None) => constant = constant.add(c),
                (c, Some(rest)) => {
                    let e = coeffs.entry(rest).or_insert(Num::ZERO);
                    *e = e.add(c);
                }
            }
        }
        coeffs.retain(|_, c| !c.is_zero());
        self.merge_pythagorean(&mut coeffs, &mut constant);
        let mut out: Vec<Id> = Vec::with_capacity(coeffs.len() + 1);
        for (rest, c) in coeffs {
            out.push(self.scale(c, rest));
        }
        out.sort();
        if !constant.is_zero() {
            out.insert(0, self.num(constant));
        }
        match out.len() {
            0 => self.zero(),
            1 => out[0],
            _ => self.intern(Node::Add(out.into())),
        }
    }

    /// `c sin(x)^2 R + c cos(x)^2 R = c R`, where `R` is any (possibly empty) product.
    fn merge_pythagorean(&mut self, coeffs: &mut BTreeMap<Id, Num>, constant: &mut Num) {
        let keys: Vec<Id> = coeffs.keys().copied().collect();
        for rest in keys {
            let Some(&c) = coeffs.get(&rest) else { continue };
            let factors: Vec<Id> = match self.node(rest) {
                Node::Mul(fs) => fs.to_vec(),
                _ => vec![rest],
            };
            for (k, &f) in factors.iter().enumerate() {
                let Node::Pow(base, 2) = *self.node(f) else { continue };
                let Node::Call(Func::Sin, x) = *self.node(base) else { continue };
                let cos = self.call(Func::Cos, x);
                let cos2 = self.pow(cos, 2);
                let mut others: Vec<Id> = factors.clone();
                others.remove(k);
                let mut partner_factors = others.clone();
                partner_factors.push(cos2);
                let partner = self.mul(&partner_factors);
                if coeffs.get(&partner) == Some(&c) {
                    coeffs.remove(&rest);
                    coeffs.remove(&partner);
                    if others.is_empty() {
                        *constant = constant.add(c);
                    } else {
                        let r = self.mul(&others);
                        let (rc, rr) = self.split_coeff(r);
                        match rr {
                            None => *constant = constant.add(c.mul(rc)),
                            Some(rr) => {
                                let e = coeffs.entry(rr).or_insert(Num::ZERO);
                                *e = e.add(c.mul(rc));
                                if e.is_zero() {
                                    coeffs.remove(&rr);
                                }
                            }
                        }
                    }
                    break;
                }
            }
        }
    }

    /// The product of `factors`: flattened, constants folded, powers of equal bases collected.
    pub fn mul(&mut self, factors: &[Id]) -> Id {
        let mut flat = Vec::with_capacity(factors.len());
        for &f in factors {
            match self.node(f) {
                Node::Mul(inner) => flat.extend(inner.iter().copied()),
                _ => flat.push(f),
            }
        }
        let mut c = Num::ONE;
        let mut powers: BTreeMap<Id, i32> = BTreeMap::new();
        for f in flat {
            match *self.node(f) {
                Node::Num(n) => c = c.mul(n),
                Node::Pow(b, k) => *powers.entry(b).or_insert(0) += k,
                _ => *powers.entry(f).or_insert(0) += 1,
            }
        }
        if c.is_zero() {
            return self.zero();
        }
        let mut out: Vec<Id> = Vec::with_capacity(powers.len() + 1);
        for (b, k) in powers {
            if k != 0 {
                let p = self.pow(b, k);
                match self.node(p).clone() {
                    Node::Num(n) => c = c.mul(n),
                    Node::Mul(inner) => {
                        for g in inner.iter() {
                            match self.as_num(*g) {
                                Some(n) => c = c.mul(n),
                                None => out.push(*g),
                            }
                        }
                    }
                    _ => out.push(p),
                }
            }
        }
        out.sort();
        if out.is_empty() {
            return self.num(c);
        }
        if out.len() == 1 && c.is_one() {
            return out[0];
        }
        if !c.is_one() {
            out.insert(0, self.num(c));
        }
        self.intern(Node::Mul(out.into()))
    }

    /// `base^k` for an integer `k`.
    pub fn pow(&mut self, base: Id, k: i32) -> Id {
        if k == 0 {
            return self.one();
        }
        if k == 1 {
            return base;
        }
        match self.node(base).clone() {
            Node::Num(n) => match n.powi(k) {
                Some(r) => self.num(r),
                // The model stage rules this out (a spanned "division by zero"). Debug builds
                // check it (the property test `no_panic` relies on that); release builds keep
                // the node unfolded, so that the arena stays total.
                None => {
                    debug_assert!(false, "0 raised to a negative power reached the arena");
                    self.intern(Node::Pow(base, k))
                }
            },
            Node::Pow(b, j) => self.pow(b, j * k),
            Node::Mul(fs) => {
                let parts: Vec<Id> = fs.iter().map(|&f| self.pow(f, k)).collect();
                self.mul(&parts)
            }
            _ => self.intern(Node::Pow(base, k)),
        }
    }

    pub fn call(&mut self, f: Func, x: Id) -> Id {
        if let Some(n) = self.as_num(x) {
            let exact = match f {
                Func::Sqrt => n.sqrt(),
                Func::Sin | Func::Tan if n.is_zero() => Some(Num::ZERO),
                Func::Cos | Func::Exp if n.is_zero() => Some(Num::ONE),
                Func::Ln if n.is_one() => Some(Num::ZERO),
                _ => None,
            };
            if let Some(r) = exact {
                return self.num(r);
            }
            let v = f.apply(n.to_f64());
            if v.is_finite() {
                return self.float(v);
            }
        }
        self.intern(Node::Call(f, x))
    }

    pub fn neg(&mut self, x: Id) -> Id {
        let m = self.int(-1);
        self.mul(&[m, x])
    }

    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        let nb = self.neg(b);
        self.add(&[a, nb])
    }

    pub fn add2(&mut self, a: Id, b: Id) -> Id {
        self.add(&[a, b])
    }

    pub fn mul2(&mut self, a: Id, b: Id) -> Id {
        self.mul(&[a, b])
    }

    pub fn div(&mut self, a: Id, b: Id) -> Id {
        let r = self.pow(b, -1);
        self.mul(&[a, r])
    }

    pub fn sin(&mut self, x: Id) -> Id {
        self.call(Func::Sin, x)
    }

    pub fn cos(&mut self, x: Id) -> Id {
        self.call(Func::Cos, x)
    }

    /// `e` with the symbol nodes in `map` replaced, rebuilt (and so re-simplified) bottom-up.
    pub fn substitute(&mut self, e: Id, map: &HashMap<Id, Id>, memo: &mut HashMap<Id, Id>) -> Id {
        if let Some(&r) = map.get(&e).or_else(|| memo.get(&e)) {
            return r;
        }
        let r = match self.node(e).clone() {
            Node::Num(_) | Node::Sym(_) => e,
            Node::Add(xs) => {
                let ys: Vec<Id> = xs.iter().map(|&x| self.substitute(x, map, memo)).collect();
                self.add(&ys)
            }
            Node::Mul(xs) => {
                let ys: Vec<Id> = xs.iter().map(|&x| self.substitute(x, map, memo)).collect();
                self.mul(&ys)
            }
            Node::Pow(b, k) => {
                let b = self.substitute(b, map, memo);
                self.pow(b, k)
            }
            Node::Call(f, x) => {
                let x = self.substitute(x, map, memo);
                self.call(f, x)
            }
        };
        memo.insert(e, r);
        r
    }
}
