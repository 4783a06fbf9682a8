//! The expression arena: hash-consed nodes, simplified as they are built.
//!
//! Every node is created through [`Arena`], which canonicalises it (flattened, sorted operands,
//! constants folded, like terms and powers collected, `sin^2 + cos^2` merged) and looks it up in a
//! memo table, so structurally equal expressions are one [`Id`]. Children always precede parents,
//! so id order is a topological order; that is what makes scheduling in [`crate::emit`] a sort.

use crate::num::Num;
use std::collections::{BTreeMap, HashMap};

/// Index of a node in one [`Arena`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Id(u32);

impl Id {
    pub fn index(self) -> usize {
        self.0 as usize
    }

    pub fn from_index(i: usize) -> Id {
        Id(u32::try_from(i).expect("arena overflow"))
    }
}

/// What a symbol stands for in generated code.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum SymKind {
    /// Generalised coordinate `q[i]`.
    Coord(usize),
    /// Generalised velocity `qd[i]`.
    Vel(usize),
    /// Generalised acceleration `qdd[i]`.
    Acc(usize),
    /// A model parameter, a field of the generated `Params` (its index in declaration order).
    Param(usize),
    /// Time `t`.
    Time,
    /// A stand-in for a point coordinate while constraints are differentiated by the chain rule;
    /// always substituted away before emission.
    Placeholder(usize),
}

/// Unary functions the engine knows how to differentiate and emit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Func {
    Sin,
    Cos,
    Tan,
    Sqrt,
    Exp,
    Ln,
}

impl Func {
    pub const ALL: [(&'static str, Func); 6] = [
        ("sin", Func::Sin),
        ("cos", Func::Cos),
        ("tan", Func::Tan),
        ("sqrt", Func::Sqrt),
        ("exp", Func::Exp),
        ("ln", Func::Ln),
    ];

    pub fn name(self) -> &'static str {
        Func::ALL.iter().find(|(_, f)| *f == self).map(|(n, _)| *n).unwrap_or("?")
    }

    pub fn apply(self, x: f64) -> f64 {
        match self {
            Func::Sin => x.sin(),
            Func::Cos => x.cos(),
            Func::Tan => x.tan(),
            Func::Sqrt => x.sqrt(),
            Func::Exp => x.exp(),
            Func::Ln => x.ln(),
        }
    }
}

/// One node. Operands of `Add` and `Mul` are sorted ids, at least two of them, with at most one
/// constant, which comes first (ids of constants are not special: see [`Arena::add`]).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    Num(Num),
    Sym(u32),
    Add(Box<[Id]>),
    Mul(Box<[Id]>),
    Pow(Id, i32),
    Call(Func, Id),
}

/// The arena. Symbols are interned by kind, nodes by structure.
#[derive(Debug, Default)]
pub struct Arena {
    nodes: Vec<Node>,
    memo: HashMap<Node, Id>,
    syms: Vec<(String, SymKind)>,
    sym_ids: HashMap<SymKind, Id>,
}

impl Arena {
    pub fn new() -> Arena {
        Arena::default()
    }

    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    pub fn node(&self, id: Id) -> &Node {
        &self.nodes[id.index()]
    }

    pub fn sym_info(&self, s: u32) -> &(String, SymKind) {
        &self.syms[s as usize]
    }

    fn intern(&mut self, node: Node) -> Id {
        if let Some(&id) = self.memo.get(&node) {
            return id;
        }
        let id = Id(u32::try_from(self.nodes.len()).expect("arena overflow"));
        self.nodes.push(node.clone());
        self.memo.insert(node, id);
        id
    }

    pub fn num(&mut self, n: Num) -> Id {
        self.intern(Node::Num(n))
    }

    pub fn int(&mut self, n: i64) -> Id {
        self.num(Num::int(n))
    }

    pub fn float(&mut self, x: f64) -> Id {
        self.num(Num::float(x))
    }

    pub fn zero(&mut self) -> Id {
        self.num(Num::ZERO)
    }

    pub fn one(&mut self) -> Id {
        self.num(Num::ONE)
    }

    /// The symbol of `kind`, named `name` in printed equations (the first name given wins).
    pub fn sym(&mut self, name: &str, kind: SymKind) -> Id {
        if let Some(&id) = self.sym_ids.get(&kind) {
            return id;
        }
        let s = self.syms.len() as u32;
        self.syms.push((name.to_string(), kind.clone()));
        let id = self.intern(Node::Sym(s));
        self.sym_ids.insert(kind, id);
        id
    }

    /// The symbol of `kind` if it was ever created.
    pub fn find_sym(&self, kind: &SymKind) -> Option<Id> {
        self.sym_ids.get(kind).copied()
    }

    pub fn as_num(&self, id: Id) -> Option<Num> {
        match self.node(id) {
            Node::Num(n) => Some(*n),
            _ => None,
        }
    }

    pub fn is_zero(&self, id: Id) -> bool {
        self.as_num(id).is_some_and(Num::is_zero)
    }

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

    /// The children of a node, in order.
    pub fn children(&self, id: Id) -> Vec<Id> {
        match self.node(id) {
            Node::Num(_) | Node::Sym(_) => vec![],
            Node::Add(xs) | Node::Mul(xs) => xs.to_vec(),
            Node::Pow(b, _) | Node::Call(_, b) => vec![*b],
        }
    }

    /// Whether `id` depends on the symbol node `sym`. Memoised by the caller through `cache`.
    pub fn depends_on(&self, id: Id, sym: Id, cache: &mut HashMap<(Id, Id), bool>) -> bool {
        if id == sym {
            return true;
        }
        if let Some(&d) = cache.get(&(id, sym)) {
            return d;
        }
        let d = self.children(id).into_iter().any(|c| self.depends_on(c, sym, cache));
        cache.insert((id, sym), d);
        d
    }
}

/// Marks the nodes `roots` depend on; the vector is as long as the largest root id plus one.
pub fn reachable(arena: &Arena, roots: &[Id]) -> Vec<bool> {
    let max = roots.iter().map(|r| r.index() + 1).max().unwrap_or(0);
    let mut live = vec![false; max];
    for r in roots {
        live[r.index()] = true;
    }
    for i in (0..max).rev() {
        if live[i] {
            for c in arena.children(Id(i as u32)) {
                live[c.index()] = true;
            }
        }
    }
    live
}

/// Values of symbols for [`eval`]; symbols not given are an error.
pub trait Binding {
    fn value(&self, name: &str, kind: &SymKind) -> Option<f64>;
}

impl<F: Fn(&SymKind) -> Option<f64>> Binding for F {
    fn value(&self, _name: &str, kind: &SymKind) -> Option<f64> {
        self(kind)
    }
}

/// Evaluates `roots` in floating point: the reference semantics for emitted code and tests.
pub fn eval(arena: &Arena, roots: &[Id], binding: &dyn Binding) -> Result<Vec<f64>, String> {
    let live = reachable(arena, roots);
    let mut vals: Vec<f64> = vec![f64::NAN; live.len()];
    for i in (0..live.len()).filter(|&i| live[i]) {
        vals[i] = match arena.node(Id(i as u32)) {
            Node::Num(n) => n.to_f64(),
            Node::Sym(s) => {
                let (name, kind) = arena.sym_info(*s);
                binding.value(name, kind).ok_or_else(|| format!("no value for symbol `{name}`"))?
            }
            Node::Add(xs) => xs.iter().map(|x| vals[x.index()]).sum(),
            Node::Mul(xs) => xs.iter().map(|x| vals[x.index()]).product(),
            Node::Pow(b, k) => vals[b.index()].powi(*k),
            Node::Call(f, x) => f.apply(vals[x.index()]),
        };
    }
    Ok(roots.iter().map(|r| vals[r.index()]).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hash_consing_shares_equal_nodes() {
        let mut a = Arena::new();
        let x = a.sym("x", SymKind::Coord(0));
        let y = a.sym("y", SymKind::Coord(1));
        let s1 = a.add(&[x, y]);
        let s2 = a.add(&[y, x]);
        assert_eq!(s1, s2);
        let p1 = a.mul(&[s1, x]);
        let p2 = a.mul(&[x, s2]);
        assert_eq!(p1, p2);
    }

    #[test]
    fn zero_and_unit_rules() {
        let mut a = Arena::new();
        let x = a.sym("x", SymKind::Coord(0));
        let z = a.zero();
        let o = a.one();
        assert_eq!(a.mul(&[x, z]), z);
        assert_eq!(a.add(&[x, z]), x);
        assert_eq!(a.mul(&[x, o]), x);
        assert_eq!(a.sub(x, x), z);
        let two = a.int(2);
        let xx = a.add(&[x, x]);
        assert_eq!(xx, a.mul(&[two, x]));
        let x2 = a.mul(&[x, x]);
        assert_eq!(x2, a.pow(x, 2));
        let inv = a.div(x, x);
        assert_eq!(inv, o);
    }

    #[test]
    fn pythagorean_identity() {
        let mut a = Arena::new();
        let q = a.sym("q", SymKind::Coord(0));
        let r = a.sym("r", SymKind::Coord(1));
        let s = a.sin(q);
        let c = a.cos(q);
        let s2 = a.pow(s, 2);
        let c2 = a.pow(c, 2);
        let one = a.one();
        assert_eq!(a.add(&[s2, c2]), one);
        let three = a.int(3);
        let t1 = a.mul(&[three, r, s2]);
        let t2 = a.mul(&[three, r, c2]);
        let expect = a.mul(&[three, r]);
        assert_eq!(a.add(&[t1, t2]), expect);
    }

    #[test]
    fn constants_fold_exactly() {
        let mut a = Arena::new();
        let ninety = a.num(Num::Rat(1, 2));
        let p = a.pow(ninety, -2);
        assert_eq!(a.as_num(p), Some(Num::int(4)));
        let z = a.zero();
        let s = a.sin(z);
        assert!(a.is_zero(s));
    }
}
