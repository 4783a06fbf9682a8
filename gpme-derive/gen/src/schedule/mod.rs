//! Schedule: the reachable nodes of a set of outputs, one statement each, in id order with every
//! operand before its reader, and their operation counts.
//!
//! Hash-consing already shared every repeated subexpression, so common-subexpression elimination
//! is the schedule itself: a node reachable from several outputs is computed once. Before it,
//! `factor.rs` may take factors out of sums ([`Program::cheapest`]); then `share.rs` computes
//! once what several flat products or sums have in common, and `signs.rs` folds negations and
//! merges the sums left equal up to sign. The same straight-line program is rendered as Rust
//! tokens ([`crate::emit`]) and as text and LaTeX ([`crate::render`]), and its operations are
//! counted from the same statements.

use crate::expr::{reachable, Arena, Func, Id, Node, SymKind};
use crate::num::Num;
use std::collections::{HashMap, HashSet};

mod factor;
mod pairs;
mod share;
mod signs;

pub use factor::factor_roots;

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

/// The least saving, in percent of a program's operations, for which [`Program::cheapest`] keeps
/// the factored program. Factoring lengthens live ranges (a factor is held until its sum is
/// done), so a few operations saved can cost more in register spills: the Puma's `terms`,
/// 549 -> 544 operations factored, grew from 4 993 to 5 261 bytes of AVX2 code and its stage
/// measured 7 % slower (BENCHMARKS.md).
pub const FACTORED_SAVING_PERCENT: usize = 3;

/// How a scheduled node is computed, with operands that are leaves or earlier statements.
#[derive(Clone, Debug)]
pub(crate) enum Op {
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
    pub(crate) stmts: Vec<(Id, Op)>,
    /// Statement number of a scheduled node (a `Cos` paired into a `SinCos` maps to the pair).
    slot: HashMap<Id, usize>,
    /// Nodes that are the cosine half of a `SinCos` statement.
    cos_half: HashMap<Id, usize>,
    /// `SinCos` statements whose angle is a joint coordinate, with its number from 1.
    joint_angle: HashMap<usize, usize>,
    pub roots: Vec<Id>,
    /// The arena's length when the program was made: the pairs sharing makes are numbered from
    /// here, whatever nodes the arena gains later (factoring another program adds some).
    arena_len: usize,
}

/// The node of a leaf (a number or a symbol, emitted inline); `None` for a computed node,
/// including the products sharing adds past the first `arena_len` nodes.
fn leaf_below(a: &Arena, arena_len: usize, id: Id) -> Option<&Node> {
    (id.index() < arena_len).then(|| a.node(id)).filter(|n| matches!(n, Node::Num(_) | Node::Sym(_)))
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

/// `ids` reordered so that every node comes after the nodes it reads (depth first, operands in
/// the order of `ids`), otherwise as given.
fn operands_first(ops: &HashMap<Id, Op>, ids: &[Id]) -> Vec<Id> {
    let rank: HashMap<Id, usize> = ids.iter().enumerate().map(|(k, id)| (*id, k)).collect();
    let mut done: HashSet<Id> = HashSet::new();
    let mut out = Vec::with_capacity(ids.len());
    for &root in ids {
        // An explicit stack: (node, whether its operands are already pushed).
        let mut stack = vec![(root, false)];
        while let Some((id, expanded)) = stack.pop() {
            if done.contains(&id) {
                continue;
            }
            if expanded {
                done.insert(id);
                out.push(id);
                continue;
            }
            stack.push((id, true));
            let mut kids: Vec<Id> = ops.get(&id).map(operands).unwrap_or_default();
            kids.retain(|c| rank.contains_key(c) && !done.contains(c));
            kids.sort_by_key(|c| std::cmp::Reverse(rank[c]));
            stack.extend(kids.into_iter().map(|c| (c, false)));
        }
    }
    out
}

/// The scheduled nodes the roots read, through the operands of `ops`.
fn reachable_ops(ops: &HashMap<Id, Op>, roots: &[Id]) -> Vec<Id> {
    let mut seen: HashSet<Id> = HashSet::new();
    let mut stack: Vec<Id> = roots.to_vec();
    while let Some(id) = stack.pop() {
        if let Some(op) = ops.get(&id) {
            if seen.insert(id) {
                stack.extend(operands(op));
            }
        }
    }
    seen.into_iter().collect()
}

fn operands(op: &Op) -> Vec<Id> {
    match op {
        Op::Sum(ts) => ts.iter().map(|t| t.1).collect(),
        Op::Prod { num, den, .. } => num.iter().chain(den).map(|f| f.0).collect(),
        Op::Call(_, x) | Op::SinCos(x) => vec![*x],
    }
}

impl Program {
    /// The program for `roots` as built, or with their sums factored ([`factor_roots`], which
    /// adds nodes to `a`; all terms, or only those that no other node reads) where that saves
    /// at least [`FACTORED_SAVING_PERCENT`] of the operations; its `roots` are the ones it computes.
    pub fn cheapest(a: &mut Arena, roots: &[Id]) -> Program {
        let factored = [factor_roots(a, roots, false), factor_roots(a, roots, true)];
        let plain = Program::new(a, roots);
        let worth = (100 - FACTORED_SAVING_PERCENT) * plain.ops().total();
        let mut best = plain;
        for f in factored {
            let p = Program::new(a, &f);
            let ops = p.ops().total();
            if 100 * ops <= worth && ops < best.ops().total() {
                best = p;
            }
        }
        best
    }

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
        // Products and sums regrouped so that common factors and terms are computed once; the
        // pairs this adds get ids past the arena.
        let made = share::products(&mut ops, a.len());
        let sums = share::sums(&mut ops, a.len() + made.len());
        ops.extend(made);
        ops.extend(sums);
        signs::fold_negations(&mut ops);
        // Negations folded, sums that sharing left equal up to sign show as such.
        signs::merge_equal_pairs(&mut ops);
        signs::fold_negations(&mut ops);
        let mut by_id: Vec<Id> = reachable_ops(&ops, roots);
        by_id.sort();
        // The new pairs, and nodes that sharing found later in the arena (`3*x*y*z` reads
        // `x*y*z`), are read before their id comes up: arena order, with every operand moved
        // before its first reader.
        let order = operands_first(&ops, &by_id);

        let mut stmts = Vec::new();
        let mut slot = HashMap::new();
        let mut cos_half = HashMap::new();
        for id in order {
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
        let joint_angle = stmts
            .iter()
            .enumerate()
            .filter_map(|(k, (_, op))| match op {
                Op::SinCos(x) => match leaf_below(a, a.len(), *x) {
                    Some(Node::Sym(s)) => match a.sym_info(*s).1 {
                        SymKind::Coord(i) => Some((k, i + 1)),
                        _ => None,
                    },
                    _ => None,
                },
                _ => None,
            })
            .collect();
        Program { stmts, slot, cos_half, joint_angle, roots: roots.to_vec(), arena_len: a.len() }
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
            match self.leaf(a, id) {
                Some(Node::Num(n)) => Ok(n.to_f64()),
                Some(Node::Sym(s)) => {
                    let (name, kind) = a.sym_info(*s);
                    binding.value(name, kind).ok_or_else(|| format!("no value for `{name}`"))
                }
                _ => {
                    let k = self.slot[&id];
                    let v =
                        vals.get(k).ok_or_else(|| format!("statement {} reads statement {k} before it", vals.len()))?;
                    Ok(if self.cos_half.get(&id) == Some(&k) { v.1 } else { v.0 })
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

    /// The node of a leaf of this program (a number or a symbol, emitted inline); `None` for a
    /// computed node.
    pub(crate) fn leaf<'a>(&self, a: &'a Arena, id: Id) -> Option<&'a Node> {
        leaf_below(a, self.arena_len, id)
    }

    /// The statement that computes `id`, or `None` for a leaf.
    pub(crate) fn statement(&self, a: &Arena, id: Id) -> Option<usize> {
        self.leaf(a, id).is_none().then(|| self.slot[&id])
    }

    /// The number of statements.
    pub fn len(&self) -> usize {
        self.stmts.len()
    }

    pub fn is_empty(&self) -> bool {
        self.stmts.is_empty()
    }

    pub(crate) fn var_name(&self, id: Id) -> String {
        let k = self.slot[&id];
        if matches!(self.stmts[k].1, Op::SinCos(_)) {
            let (s, c) = self.sin_cos_names(k);
            if self.cos_half.get(&id) == Some(&k) {
                c
            } else {
                s
            }
        } else {
            format!("x{k}")
        }
    }

    /// The joint angles' `SinCos` statements grouped by windows of four consecutive coordinates
    /// of `coords` (the runtime's `sin_cos_4`, which computes four lanes for about the cost of
    /// one call): each window's first coordinate and the statement at each of its lanes. Taken from the lowest coordinate up, a window starting there (or ending at
    /// the last coordinate); a window that would hold one angle is left to `sin_cos`, as are
    /// all angles where there are fewer than four coordinates.
    pub(crate) fn angle_windows(&self, coords: usize) -> Vec<(usize, [Option<usize>; 4])> {
        let mut angles: Vec<(usize, usize)> = self.joint_angle.iter().map(|(&k, &j)| (j - 1, k)).collect();
        angles.sort_unstable();
        let mut windows = Vec::new();
        while let (Some(&(low, _)), Some(last)) = (angles.first(), coords.checked_sub(4)) {
            let start = low.min(last);
            let (inside, rest): (Vec<_>, Vec<_>) = angles.iter().partition(|(i, _)| *i < start + 4);
            angles = rest;
            match inside.len() {
                // Past the last coordinate (never, for a model's own angles): no window.
                0 => break,
                1 => continue,
                _ => {}
            }
            let mut lanes = [None; 4];
            for (i, k) in &inside {
                lanes[i - start] = Some(*k);
            }
            windows.push((start, lanes));
        }
        windows
    }

    /// The names of statement `k`'s sine and cosine: `s2`, `c2` for joint coordinate 2 (as the
    /// robotics texts write them), `sx{k}`, `cx{k}` for any other angle.
    pub(crate) fn sin_cos_names(&self, k: usize) -> (String, String) {
        match self.joint_angle.get(&k) {
            Some(j) => (format!("s{j}"), format!("c{j}")),
            None => (format!("sx{k}"), format!("cx{k}")),
        }
    }
}

#[cfg(test)]
mod tests;
