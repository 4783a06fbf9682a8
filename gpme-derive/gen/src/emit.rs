//! Scheduling and emission: reachable nodes in id order become one `let` each.
//!
//! Hash-consing already shared every repeated subexpression, so common-subexpression elimination
//! is the schedule itself: a node reachable from several outputs is computed once. The same
//! straight-line program is rendered three ways, as Rust tokens, as text and as LaTeX, and its
//! operations are counted from the same statements.

use crate::expr::{reachable, Arena, Func, Id, Node, SymKind};
use crate::num::Num;
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};
use std::collections::HashMap;
use std::fmt::Write;

/// Operation counts of a straight-line program. Negation is free (it folds into the add that
/// uses it), `sin_cos` of one argument counts as two calls.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Ops {
    pub adds: usize,
    pub muls: usize,
    pub divs: usize,
    pub calls: usize,
}

impl Ops {
    pub fn total(&self) -> usize {
        self.adds + self.muls + self.divs + self.calls
    }
}

impl std::ops::Add for Ops {
    type Output = Ops;
    fn add(self, o: Ops) -> Ops {
        Ops {
            adds: self.adds + o.adds,
            muls: self.muls + o.muls,
            divs: self.divs + o.divs,
            calls: self.calls + o.calls,
        }
    }
}

/// How a scheduled node is computed, with operands that are leaves or earlier statements.
#[derive(Clone, Debug)]
enum Op {
    /// Terms with a sign each (`-x` for a term `-1 * x`).
    Sum(Vec<(bool, Id)>),
    /// `sign * coef * num / den`, each factor with its positive exponent.
    Prod {
        negative: bool,
        coef: Option<Num>,
        num: Vec<(Id, i32)>,
        den: Vec<(Id, i32)>,
    },
    Call(Func, Id),
    /// `sin` and `cos` of one argument: the statement computes both.
    SinCos(Id),
}

/// The straight-line program for a set of outputs.
#[derive(Debug)]
pub struct Program {
    stmts: Vec<(Id, Op)>,
    /// Statement number of a scheduled node (a `Cos` paired into a `SinCos` maps to the pair).
    slot: HashMap<Id, usize>,
    /// Nodes that are the cosine half of a `SinCos` statement.
    cos_half: HashMap<Id, usize>,
    pub roots: Vec<Id>,
}

fn sum_term(a: &Arena, t: Id) -> (bool, Id) {
    if let Node::Mul(fs) = a.node(t) {
        if fs.len() == 2 && a.as_num(fs[0]) == Some(Num::MINUS_ONE) {
            return (true, fs[1]);
        }
    }
    (false, t)
}

fn prod_parts(a: &Arena, fs: &[Id]) -> Op {
    let mut coef = None;
    let mut negative = false;
    let mut num = Vec::new();
    for &f in fs {
        match a.node(f) {
            Node::Num(n) => {
                negative = n.is_negative();
                let m = if negative { n.neg() } else { *n };
                coef = (!m.is_one()).then_some(m);
            }
            // A reciprocal is its own statement, so each distinct one costs one division.
            Node::Pow(b, k) if (1..=4).contains(k) => num.push((*b, *k)),
            _ => num.push((f, 1)),
        }
    }
    Op::Prod { negative, coef, num, den: vec![] }
}

/// The computation of node `id`, or `None` for a leaf (emitted inline).
fn op_of(a: &Arena, id: Id) -> Option<Op> {
    Some(match a.node(id) {
        Node::Num(_) | Node::Sym(_) => return None,
        Node::Add(ts) => Op::Sum(ts.iter().map(|&t| sum_term(a, t)).collect()),
        Node::Mul(fs) => prod_parts(a, fs),
        Node::Pow(b, k) if *k < 0 => Op::Prod { negative: false, coef: None, num: vec![], den: vec![(*b, -k)] },
        Node::Pow(b, k) => Op::Prod { negative: false, coef: None, num: vec![(*b, *k)], den: vec![] },
        Node::Call(f, x) => Op::Call(*f, *x),
    })
}

fn operands(op: &Op) -> Vec<Id> {
    match op {
        Op::Sum(ts) => ts.iter().map(|t| t.1).collect(),
        Op::Prod { num, den, .. } => num.iter().chain(den).map(|f| f.0).collect(),
        Op::Call(_, x) | Op::SinCos(x) => vec![*x],
    }
}

impl Program {
    /// Schedules every node the `roots` need, children before parents.
    pub fn new(a: &Arena, roots: &[Id]) -> Program {
        // Reachability through the emitted operands (a product reads the base of `x^-1`
        // directly), so nodes that emission folds away are not computed.
        let mut live = vec![false; reachable(a, roots).len()];
        for r in roots {
            live[r.index()] = true;
        }
        let mut ops: HashMap<Id, Op> = HashMap::new();
        for i in (0..live.len()).rev() {
            if !live[i] {
                continue;
            }
            let id = Id::from_index(i);
            if let Some(op) = op_of(a, id) {
                for c in operands(&op) {
                    live[c.index()] = true;
                }
                ops.insert(id, op);
            }
        }
        let mut stmts = Vec::new();
        let mut slot = HashMap::new();
        let mut cos_half = HashMap::new();
        for i in 0..live.len() {
            let id = Id::from_index(i);
            let Some(op) = ops.remove(&id) else { continue };
            if slot.contains_key(&id) {
                continue;
            }
            let op = match op {
                Op::Call(f @ (Func::Sin | Func::Cos), x) => {
                    let other = if f == Func::Sin { Func::Cos } else { Func::Sin };
                    let partner = (0..live.len())
                        .map(Id::from_index)
                        .find(|&j| live[j.index()] && matches!(a.node(j), Node::Call(g, y) if *g == other && *y == x));
                    match partner {
                        Some(p) => {
                            let cos = if f == Func::Cos { id } else { p };
                            cos_half.insert(cos, stmts.len());
                            slot.insert(p, stmts.len());
                            ops.remove(&p);
                            Op::SinCos(x)
                        }
                        None => Op::Call(f, x),
                    }
                }
                op => op,
            };
            slot.insert(id, stmts.len());
            stmts.push((id, op));
        }
        Program { stmts, slot, cos_half, roots: roots.to_vec() }
    }

    /// Counts the operations of the program.
    pub fn ops(&self) -> Ops {
        let mut o = Ops::default();
        for (_, op) in &self.stmts {
            match op {
                Op::Sum(ts) => o.adds += ts.len() - 1,
                Op::Prod { coef, num, den, .. } => {
                    let pw = |fs: &Vec<(Id, i32)>| fs.iter().map(|f| f.1 as usize).sum::<usize>();
                    let factors = pw(num) + usize::from(coef.is_some());
                    o.muls += factors.saturating_sub(1) + pw(den).saturating_sub(1);
                    o.divs += usize::from(!den.is_empty());
                }
                Op::Call(..) => o.calls += 1,
                Op::SinCos(_) => o.calls += 2,
            }
        }
        o
    }

    /// Runs the program by interpretation: the values the emitted code computes for the roots,
    /// statement by statement (used to check that scheduling preserves values).
    pub fn eval(&self, a: &Arena, binding: &dyn crate::expr::Binding) -> Result<Vec<f64>, String> {
        let mut vals: Vec<(f64, f64)> = Vec::with_capacity(self.stmts.len());
        let operand = |vals: &Vec<(f64, f64)>, id: Id| -> Result<f64, String> {
            match a.node(id) {
                Node::Num(n) => Ok(n.to_f64()),
                Node::Sym(s) => {
                    let (name, kind) = a.sym_info(*s);
                    binding.value(name, kind).ok_or_else(|| format!("no value for `{name}`"))
                }
                _ => {
                    let k = self.slot[&id];
                    Ok(if self.cos_half.get(&id) == Some(&k) { vals[k].1 } else { vals[k].0 })
                }
            }
        };
        for (_, op) in &self.stmts {
            let v = match op {
                Op::Sum(ts) => {
                    let mut acc = 0.0;
                    for (neg, t) in ts {
                        let x = operand(&vals, *t)?;
                        acc += if *neg { -x } else { x };
                    }
                    (acc, 0.0)
                }
                Op::Prod { negative, coef, num, den } => {
                    let mut p = coef.map_or(1.0, Num::to_f64);
                    for (f, k) in num {
                        p *= operand(&vals, *f)?.powi(*k);
                    }
                    let mut d = 1.0;
                    for (f, k) in den {
                        d *= operand(&vals, *f)?.powi(*k);
                    }
                    (if *negative { -p / d } else { p / d }, 0.0)
                }
                Op::Call(f, x) => (f.apply(operand(&vals, *x)?), 0.0),
                Op::SinCos(x) => {
                    let x = operand(&vals, *x)?;
                    (x.sin(), x.cos())
                }
            };
            vals.push(v);
        }
        self.roots.iter().map(|&r| operand(&vals, r)).collect()
    }

    /// The number of statements.
    pub fn len(&self) -> usize {
        self.stmts.len()
    }

    pub fn is_empty(&self) -> bool {
        self.stmts.is_empty()
    }

    fn var_name(&self, id: Id) -> String {
        let k = self.slot[&id];
        if self.cos_half.get(&id) == Some(&k) {
            format!("c{k}")
        } else if matches!(self.stmts[k].1, Op::SinCos(_)) {
            format!("s{k}")
        } else {
            format!("x{k}")
        }
    }

    /// Rust statements (`let`s) computing every scheduled node; `sym` renders a symbol.
    pub fn rust_lets(&self, a: &Arena, sym: &dyn Fn(&SymKind) -> TokenStream) -> TokenStream {
        let mut out = TokenStream::new();
        for (k, (_, op)) in self.stmts.iter().enumerate() {
            let stmt = match op {
                Op::SinCos(x) => {
                    let (s, c) = (format_ident!("s{}", k), format_ident!("c{}", k));
                    let x = self.rust_operand(a, *x, sym);
                    quote! { let (#s, #c) = ::gpme::runtime::math::sin_cos(#x); }
                }
                op => {
                    let v = format_ident!("x{}", k);
                    let e = self.rust_op(a, op, sym);
                    quote! { let #v: f64 = #e; }
                }
            };
            out.extend(stmt);
        }
        out
    }

    /// The Rust expression of an output or operand: a literal, a symbol or a statement variable.
    pub fn rust_operand(&self, a: &Arena, id: Id, sym: &dyn Fn(&SymKind) -> TokenStream) -> TokenStream {
        match a.node(id) {
            Node::Num(n) => {
                let lit = Literal::f64_suffixed(n.to_f64());
                quote! { #lit }
            }
            Node::Sym(s) => sym(&a.sym_info(*s).1),
            _ => {
                let v = format_ident!("{}", self.var_name(id));
                quote! { #v }
            }
        }
    }

    fn rust_op(&self, a: &Arena, op: &Op, sym: &dyn Fn(&SymKind) -> TokenStream) -> TokenStream {
        let opd = |id: Id| self.rust_operand(a, id, sym);
        let product = |fs: &[(Id, i32)]| -> Vec<TokenStream> {
            fs.iter().flat_map(|&(id, k)| std::iter::repeat_n(opd(id), k as usize)).collect()
        };
        let chain = |fs: &[TokenStream]| match fs.split_first() {
            None => quote! { 1.0f64 },
            Some((first, rest)) => quote! { #first #(* #rest)* },
        };
        match op {
            Op::Sum(ts) => {
                let mut e = TokenStream::new();
                for (i, (neg, t)) in ts.iter().enumerate() {
                    let x = opd(*t);
                    e.extend(match (i, neg) {
                        (0, false) => quote! { #x },
                        (0, true) => quote! { -#x },
                        (_, false) => quote! { + #x },
                        (_, true) => quote! { - #x },
                    });
                }
                e
            }
            Op::Prod { negative, coef, num, den } => {
                let mut fs = product(num);
                if let Some(c) = coef {
                    let lit = Literal::f64_suffixed(c.to_f64());
                    fs.insert(0, quote! { #lit });
                }
                let numer = chain(&fs);
                let e = if den.is_empty() {
                    numer
                } else {
                    let d = chain(&product(den));
                    quote! { #numer / (#d) }
                };
                if *negative {
                    quote! { -(#e) }
                } else {
                    e
                }
            }
            Op::Call(f, x) => {
                let x = opd(*x);
                let name = format_ident!("{}", f.name());
                quote! { ::gpme::runtime::math::#name(#x) }
            }
            Op::SinCos(_) => unreachable!("handled by rust_lets"),
        }
    }

    /// The program as plain text: one assignment per line, then the outputs by name.
    pub fn text(&self, a: &Arena, outputs: &[(String, Id)]) -> String {
        let mut s = String::new();
        for (k, (_, op)) in self.stmts.iter().enumerate() {
            match op {
                Op::SinCos(x) => {
                    let x = self.text_operand(a, *x, false);
                    let _ = writeln!(s, "s{k} = sin({x}); c{k} = cos({x})");
                }
                op => {
                    let _ = writeln!(s, "x{k} = {}", self.text_op(a, op, false));
                }
            }
        }
        for (name, id) in outputs {
            let _ = writeln!(s, "{name} = {}", self.text_operand(a, *id, false));
        }
        s
    }

    /// The program as a LaTeX `aligned` body.
    pub fn latex(&self, a: &Arena, outputs: &[(String, Id)]) -> String {
        let mut s = String::new();
        for (k, (_, op)) in self.stmts.iter().enumerate() {
            match op {
                Op::SinCos(x) => {
                    let x = self.text_operand(a, *x, true);
                    let _ = writeln!(s, "s_{{{k}}} &= \\sin {x}, \\quad c_{{{k}}} = \\cos {x} \\\\");
                }
                op => {
                    let _ = writeln!(s, "x_{{{k}}} &= {} \\\\", self.text_op(a, op, true));
                }
            }
        }
        for (name, id) in outputs {
            let _ = writeln!(s, "{} &= {} \\\\", latex_name(name), self.text_operand(a, *id, true));
        }
        s
    }

    fn text_operand(&self, a: &Arena, id: Id, tex: bool) -> String {
        match a.node(id) {
            Node::Num(n) => {
                if tex {
                    match n {
                        Num::Rat(p, 1) => p.to_string(),
                        Num::Rat(p, q) if *p < 0 => format!("-\\tfrac{{{}}}{{{q}}}", -p),
                        Num::Rat(p, q) => format!("\\tfrac{{{p}}}{{{q}}}"),
                        Num::Float(x) => format!("{x:?}"),
                    }
                } else {
                    n.to_string()
                }
            }
            Node::Sym(s) => {
                let name = &a.sym_info(*s).0;
                if tex {
                    latex_name(name)
                } else {
                    name.clone()
                }
            }
            _ => {
                let v = self.var_name(id);
                if tex {
                    format!("{}_{{{}}}", &v[..1], &v[1..])
                } else {
                    v
                }
            }
        }
    }

    fn text_op(&self, a: &Arena, op: &Op, tex: bool) -> String {
        let opd = |id: Id| self.text_operand(a, id, tex);
        let factor = |&(id, k): &(Id, i32)| {
            let x = opd(id);
            let x = if x.starts_with('-') || x.contains('/') { format!("({x})") } else { x };
            match (k, tex) {
                (1, _) => x,
                (k, true) => format!("{x}^{{{k}}}"),
                (k, false) => format!("{x}^{k}"),
            }
        };
        let mul = if tex { " " } else { "*" };
        match op {
            Op::Sum(ts) => {
                let mut e = String::new();
                for (i, (neg, t)) in ts.iter().enumerate() {
                    let x = opd(*t);
                    match (i, neg) {
                        (0, false) => e.push_str(&x),
                        (0, true) => e.push_str(&format!("-{x}")),
                        (_, false) if x.starts_with('-') => e.push_str(&format!(" - {}", &x[1..])),
                        (_, false) => e.push_str(&format!(" + {x}")),
                        (_, true) => e.push_str(&format!(" - {x}")),
                    }
                }
                e
            }
            Op::Prod { negative, coef, num, den } => {
                let mut fs: Vec<String> = num.iter().map(factor).collect();
                if let Some(c) = coef {
                    fs.insert(0, self.text_operand_num(*c, tex));
                }
                let numer = if fs.is_empty() { "1".to_string() } else { fs.join(mul) };
                let sign = if *negative { "-" } else { "" };
                if den.is_empty() {
                    format!("{sign}{numer}")
                } else {
                    let d: Vec<String> = den.iter().map(factor).collect();
                    if tex {
                        format!("{sign}\\frac{{{numer}}}{{{}}}", d.join(" "))
                    } else if d.len() == 1 {
                        format!("{sign}{numer}/{}", d[0])
                    } else {
                        format!("{sign}{numer}/({})", d.join("*"))
                    }
                }
            }
            Op::Call(f, x) => {
                if tex {
                    match f {
                        Func::Sqrt => format!("\\sqrt{{{}}}", opd(*x)),
                        Func::Ln => format!("\\ln({})", opd(*x)),
                        f => format!("\\{}({})", f.name(), opd(*x)),
                    }
                } else {
                    format!("{}({})", f.name(), opd(*x))
                }
            }
            Op::SinCos(_) => unreachable!("printed by the caller"),
        }
    }

    fn text_operand_num(&self, n: Num, tex: bool) -> String {
        match (n, tex) {
            (Num::Rat(p, q), true) if q != 1 => format!("\\tfrac{{{p}}}{{{q}}}"),
            (n, true) => format!("{}", n),
            (Num::Rat(p, q), false) if q != 1 => format!("({p}/{q})"),
            (n, false) => n.to_string(),
        }
    }
}

const GREEK: [&str; 18] = [
    "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "lambda", "mu", "nu", "xi", "pi", "rho",
    "sigma", "tau", "phi", "psi",
];

/// `psi1_dot` -> `\dot{\psi}_{1}`, `M[0][1]` -> `M_{0,1}`, `z_a` -> `z_{a}`.
pub fn latex_name(name: &str) -> String {
    if let Some(open) = name.find('[') {
        let idx: Vec<&str> = name[open..].split(['[', ']']).filter(|s| !s.is_empty()).collect();
        return format!("\\mathrm{{{}}}_{{{}}}", name[..open].replace('_', "\\_"), idx.join(","));
    }
    let (base, dots) = if let Some(b) = name.strip_suffix("_ddot") {
        (b, 2)
    } else if let Some(b) = name.strip_suffix("_dot") {
        (b, 1)
    } else {
        (name, 0)
    };
    let split = base.find(|c: char| c.is_ascii_digit() || c == '_').unwrap_or(base.len());
    let (stem, sub) = base.split_at(split);
    let stem = if GREEK.contains(&stem) {
        format!("\\{stem}")
    } else if stem.len() > 1 {
        format!("\\mathrm{{{stem}}}")
    } else {
        stem.to_string()
    };
    let stem = match dots {
        1 => format!("\\dot{{{stem}}}"),
        2 => format!("\\ddot{{{stem}}}"),
        _ => stem,
    };
    let sub = sub.trim_start_matches('_');
    if sub.is_empty() {
        stem
    } else {
        format!("{stem}_{{{}}}", sub.replace('_', "\\_"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_nodes_are_computed_once() {
        let mut a = Arena::new();
        let q = a.sym("q0", SymKind::Coord(0));
        let s = a.sin(q);
        let c = a.cos(q);
        let sc = a.mul(&[s, c]);
        let two = a.int(2);
        let r1 = a.add(&[sc, two]);
        let r2 = a.mul(&[sc, s]);
        let p = Program::new(&a, &[r1, r2]);
        // sin_cos, s*c, s*c + 2, s^2*c
        assert_eq!(p.len(), 4);
        let o = p.ops();
        assert_eq!(o.calls, 2);
        assert_eq!(o.adds, 1);
        assert_eq!(o.muls, 1 + 2);
    }

    #[test]
    fn names() {
        assert_eq!(latex_name("psi1_dot"), "\\dot{\\psi}_{1}");
        assert_eq!(latex_name("z_a"), "z_{a}");
        assert_eq!(latex_name("q3"), "q_{3}");
    }
}
