//! The expression arena: hash-consed nodes, simplified as they are built.
//!
//! Every node is created through [`Arena`], which canonicalises it (flattened, sorted operands,
//! constants folded, like terms and powers collected, `sin^2 + cos^2` merged) and looks it up in a
//! memo table, so structurally equal expressions are one [`Id`]. Children always precede parents,
//! so id order is a topological order; that is what makes scheduling in [`crate::emit`] a sort.

use crate::num::Num;
use std::collections::HashMap;

mod canon;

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
    /// The path parameter of timed patterns and its rates: `s` (0), `s'` (1), `s''` (2), the
    /// fields of the runtime's `PathParameter`.
    Path(u8),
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
#[derive(Clone, Debug, Default)]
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
