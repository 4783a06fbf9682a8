//! A scheduled program as Rust statements: one `let` per statement, operands as literals,
//! symbols or earlier statement variables.

use super::Function;
use crate::expr::{Arena, Id, Node, SymKind};
use crate::model::Model;
use crate::schedule::{Op, Ops, Program};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

/// The body of a function: `let`s, each output assigned right after the statement that computes
/// it (outputs that are leaves first); and, when `equations`, the program as text and LaTeX.
/// `arena` is the equations' own, to which factoring adds nodes ([`Program::cheapest`]). An
/// output stored where it is computed need not be kept until the end: with the stores after all
/// the `let`s, the compiler kept most of them to the end, in registers or spilled to the stack
/// (BENCHMARKS.md).
pub(super) fn body(
    model: &Model,
    arena: &mut Arena,
    f: &Function,
    equations: bool,
) -> (TokenStream, Ops, String, String) {
    let roots: Vec<Id> = f.outputs.iter().map(|o| o.2).collect();
    let prog = Program::cheapest(arena, &roots);
    let roots = &prog.roots;
    let a = &*arena;
    let sym_tokens = |k: &SymKind| super::sym_tokens(model, k);
    let (mut leaves, mut after) = (TokenStream::new(), vec![TokenStream::new(); prog.len()]);
    for ((place, ..), id) in f.outputs.iter().zip(roots) {
        let v = prog.rust_operand(a, *id, &sym_tokens);
        let store = quote! { #place = #v; };
        match prog.statement(a, *id) {
            Some(k) => after[k].extend(store),
            None => leaves.extend(store),
        }
    }
    let lets = prog.rust_lets(a, &sym_tokens, &after, model.coords.len());
    let named: Vec<(String, Id)> = f.outputs.iter().zip(roots).map(|(o, id)| (o.1.clone(), *id)).collect();
    let (text, latex) = if equations { (prog.text(a, &named), prog.latex(a, &named)) } else { Default::default() };
    (quote! { #leaves #lets }, prog.ops(), text, latex)
}

impl Program {
    /// Rust statements (`let`s) computing every scheduled node, statement `k` followed by
    /// `after[k]` (the stores of the outputs it computes); `sym` renders a symbol. The sines
    /// and cosines of joint angles that share a window of four of the `coords` coordinates are
    /// one call of `sin_cos_4` at the first of their statements, followed by all their stores
    /// ([`Program::angle_windows`]).
    pub fn rust_lets(
        &self,
        a: &Arena,
        sym: &dyn Fn(&SymKind) -> TokenStream,
        after: &[TokenStream],
        coords: usize,
    ) -> TokenStream {
        // Statement k's code with its stores: a window's call at its first statement, nothing
        // at its other members.
        let mut windows: Vec<Option<TokenStream>> = vec![None; self.stmts.len()];
        for (start, lanes) in self.angle_windows(coords) {
            let Some(first) = lanes.into_iter().flatten().min() else { continue };
            let names = lanes.map(|lane| lane.map(|k| self.sin_cos_names(k)));
            let lane_names = |sine: bool| {
                names.iter().map(move |n| match n {
                    Some((s, c)) => format_ident!("{}", if sine { s } else { c }),
                    None => format_ident!("_"),
                })
            };
            let (s, c) = (lane_names(true), lane_names(false));
            let used = lanes.map(|lane| lane.is_some());
            let mut call =
                quote! { let ([#(#s),*], [#(#c),*]) = ::gpme::runtime::math::sin_cos_4(q, #start, [#(#used),*]); };
            for k in lanes.into_iter().flatten() {
                call.extend(after.get(k).cloned());
                windows[k] = Some(TokenStream::new());
            }
            windows[first] = Some(call);
        }
        let mut out = TokenStream::new();
        for (k, (_, op)) in self.stmts.iter().enumerate() {
            if let Some(code) = windows[k].take() {
                out.extend(code);
                continue;
            }
            let stmt = match op {
                Op::SinCos(x) => {
                    let (s, c) = self.sin_cos_names(k);
                    let (s, c) = (format_ident!("{}", s), format_ident!("{}", c));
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
            out.extend(after.get(k).cloned());
        }
        out
    }

    /// The Rust expression of an output or operand: a literal, a symbol or a statement variable.
    pub fn rust_operand(&self, a: &Arena, id: Id, sym: &dyn Fn(&SymKind) -> TokenStream) -> TokenStream {
        match self.leaf(a, id) {
            Some(Node::Num(n)) => {
                let lit = Literal::f64_suffixed(n.to_f64());
                quote! { #lit }
            }
            Some(Node::Sym(s)) => sym(&a.sym_info(*s).1),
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
}
