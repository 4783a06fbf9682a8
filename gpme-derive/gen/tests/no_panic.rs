//! `gpme_gen::expand` never panics: thousands of random and mutated declarations each either
//! expand or come back as spanned compile errors.
//!
//! Seeds are the four real declarations in `models/src/robots/`, mutated at token level (tokens
//! deleted, duplicated, swapped; literals replaced by 0, -1, 1e300, 1e-320, 1e400 or NaN-like
//! names; names replaced by other names; `/ 0` inserted; deep nesting of parentheses and unary
//! minus), plus random expressions in mass, centre-of-mass, inertia and constraint positions.
//! A failure prints the case's seed and its input.

mod common;

use proc_macro2::{Delimiter, Group, Ident, Literal, Punct, Spacing, Span, TokenStream, TokenTree};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::str::FromStr;

/// SplitMix64 (the same generator as `tests/lib.rs`; this crate cannot depend on that one).
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }

    fn pick<'a, T>(&mut self, xs: &'a [T]) -> &'a T {
        &xs[self.below(xs.len())]
    }
}

/// The model library's declarations, the mutations' seeds.
fn seeds() -> Vec<(String, TokenStream)> {
    common::declarations()
}

/// A token stream flattened so that mutations keep delimiters balanced.
#[derive(Clone)]
enum Tok {
    Open(Delimiter),
    Close,
    Leaf(TokenTree),
}

fn flatten(ts: TokenStream, out: &mut Vec<Tok>) {
    for t in ts {
        match t {
            TokenTree::Group(g) => {
                out.push(Tok::Open(g.delimiter()));
                flatten(g.stream(), out);
                out.push(Tok::Close);
            }
            t => out.push(Tok::Leaf(t)),
        }
    }
}

fn rebuild(toks: &[Tok]) -> TokenStream {
    let mut stack: Vec<(Delimiter, Vec<TokenTree>)> = vec![(Delimiter::None, Vec::new())];
    for t in toks {
        match t {
            Tok::Open(d) => stack.push((*d, Vec::new())),
            Tok::Close => {
                let (d, inner) = stack.pop().expect("balanced");
                let g = Group::new(d, inner.into_iter().collect());
                stack.last_mut().expect("balanced").1.push(TokenTree::Group(g));
            }
            Tok::Leaf(t) => stack.last_mut().expect("balanced").1.push(t.clone()),
        }
    }
    stack.pop().expect("root").1.into_iter().collect()
}

fn punct(c: char) -> Tok {
    Tok::Leaf(TokenTree::Punct(Punct::new(c, Spacing::Alone)))
}

fn ident(s: &str) -> Tok {
    Tok::Leaf(TokenTree::Ident(Ident::new(s, Span::call_site())))
}

fn lit(s: &str) -> Tok {
    Tok::Leaf(TokenTree::Literal(Literal::from_str(s).expect("literal")))
}

/// Replacements for a literal: zeros, negatives, huge, tiny, infinite and NaN-like values.
fn odd_value(rng: &mut Rng) -> Vec<Tok> {
    match rng.below(9) {
        0 => vec![lit("0")],
        1 => vec![punct('-'), lit("1")],
        2 => vec![lit("1e300")],
        3 => vec![lit("1e-320")],
        4 => vec![lit("1e400")],
        5 => vec![ident(rng.pick::<&str>(&["NaN", "nan", "inf", "INFINITY"]))],
        6 => vec![lit("0.0")],
        7 => vec![lit("99999999999999999999999")],
        _ => vec![lit("1e15")],
    }
}

/// `x` wrapped in `depth` parentheses or unary minuses.
fn nest(rng: &mut Rng, x: Vec<Tok>) -> Vec<Tok> {
    let deep = rng.below(4) == 0;
    let depth = 1 + rng.below(if deep { 150 } else { 12 });
    let parens = rng.below(2) == 0;
    let mut out = Vec::new();
    for _ in 0..depth {
        if parens {
            out.push(Tok::Open(Delimiter::Parenthesis));
        } else {
            out.push(punct('-'));
        }
    }
    out.extend(x);
    if parens {
        out.extend(std::iter::repeat_n(Tok::Close, depth));
    }
    out
}

fn mutate(rng: &mut Rng, toks: &mut Vec<Tok>) {
    let leaves: Vec<usize> = (0..toks.len()).filter(|&i| matches!(toks[i], Tok::Leaf(_))).collect();
    if leaves.is_empty() {
        return;
    }
    let idents: Vec<String> = toks
        .iter()
        .filter_map(|t| match t {
            Tok::Leaf(TokenTree::Ident(i)) => Some(i.to_string()),
            _ => None,
        })
        .collect();
    let literals: Vec<usize> =
        leaves.iter().copied().filter(|&i| matches!(toks[i], Tok::Leaf(TokenTree::Literal(_)))).collect();
    let i = *rng.pick(&leaves);
    match rng.below(9) {
        0 => {
            toks.remove(i);
        }
        1 => {
            let t = toks[i].clone();
            toks.insert(i, t);
        }
        2 => {
            let j = *rng.pick(&leaves);
            toks.swap(i, j);
        }
        3 | 4 => {
            let at = if literals.is_empty() { i } else { *rng.pick(&literals) };
            let v = odd_value(rng);
            toks.splice(at..=at, v);
        }
        5 => {
            if let Tok::Leaf(TokenTree::Ident(_)) = toks[i] {
                toks[i] = ident(rng.pick(&idents).as_str());
            }
        }
        6 => {
            let denominator = match rng.below(3) {
                0 => vec![lit("0")],
                1 => vec![Tok::Open(Delimiter::Parenthesis), lit("2"), punct('-'), lit("2"), Tok::Close],
                _ => {
                    let x = rng.pick(&idents).clone();
                    vec![Tok::Open(Delimiter::Parenthesis), ident(&x), punct('-'), ident(&x), Tok::Close]
                }
            };
            let at = if literals.is_empty() { i } else { *rng.pick(&literals) };
            let mut ins = vec![punct('/')];
            ins.extend(denominator);
            toks.splice(at + 1..at + 1, ins);
        }
        7 => {
            let at = if literals.is_empty() { i } else { *rng.pick(&literals) };
            let x = vec![toks[at].clone()];
            let nested = nest(rng, x);
            toks.splice(at..=at, nested);
        }
        _ => {
            let at = if literals.is_empty() { i } else { *rng.pick(&literals) };
            let k = *rng.pick(&["2", "0", "64", "1024", "5000", "4294967296"]);
            let mut ins = vec![punct('^')];
            if rng.below(2) == 0 {
                ins.push(punct('-'));
            }
            ins.push(lit(k));
            toks.splice(at + 1..at + 1, ins);
        }
    }
}

/// A random expression over the 4-link model's names.
fn random_expr(rng: &mut Rng, depth: u32, constraint: bool) -> String {
    let leaf = |rng: &mut Rng| -> String {
        let mut names = vec!["a", "b", "z_a", "pi", "0", "1", "0.5", "2", "1e300", "1e-320", "1e15", "-1"];
        if constraint {
            names.extend(["psi1", "psi2", "z4", "t", "E.x", "E.y", "E.z"]);
        }
        rng.pick(&names).to_string()
    };
    if depth == 0 || rng.below(4) == 0 {
        return leaf(rng);
    }
    let x = random_expr(rng, depth - 1, constraint);
    let y = random_expr(rng, depth - 1, constraint);
    match rng.below(11) {
        0 => format!("({x} + {y})"),
        1 => format!("({x} - {y})"),
        2 | 3 => format!("{x} * {y}"),
        4 | 5 => format!("{x} / ({y})"),
        6 => format!("({x})^{}", rng.pick(&["2", "3", "-1", "-2", "0", "40"])),
        7 => format!("{}({x})", rng.pick(&["sin", "cos", "tan", "sqrt", "exp", "ln"])),
        8 => format!("-({x})"),
        9 => format!("({x}) deg"),
        _ => format!("({x} - {x})"),
    }
}

const TEMPLATE: &str = "
    pub mod fuzz {
        params { a: 0.3, b: 0.2, z_a: 0.1 }
        coordinates { psi1, psi2, z4 }
        link revolute { theta: psi1, d: 0.5, a: 0, alpha: 90 deg, mass: MASS, com: [COM, 0, 0],
            inertia: { xx: IXX, yy: 1.2, zz: 0.9 }, unphysical_inertia: allowed }
        link revolute { theta: psi2, a: 0.4, alpha: 0 deg, mass: 3.0, com: [-0.2, 0, 0] }
        link prismatic { theta: 0 deg, d: z4, a: 0, alpha: 0 deg, mass: 1.0 }
        point E: link 3, [0, 0, 0];
        constraint c: CONS = 0;
        independent { psi1, psi2 }
    }";

/// Runs one case; `Err` describes a failure.
fn run(ts: &TokenStream) -> Result<bool, String> {
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        let parsed = gpme_gen::parse(ts.clone()).map(|_| ());
        (parsed, gpme_gen::expand(ts.clone()).to_string())
    }));
    match outcome {
        Err(p) => {
            let msg = p.downcast_ref::<&str>().map(|s| s.to_string()).or_else(|| p.downcast_ref::<String>().cloned());
            Err(format!("panicked: {}", msg.unwrap_or_default()))
        }
        Ok((Err(_), out)) if !out.contains("compile_error") => Err("an error without `compile_error!`".into()),
        Ok((Ok(()), out)) if out.contains("compile_error") => Err("a valid model expanded to an error".into()),
        Ok((parsed, _)) => Ok(parsed.is_ok()),
    }
}

#[test]
fn expand_never_panics() {
    let start = std::time::Instant::now();
    let seeds = seeds();
    let flat: Vec<Vec<Tok>> = seeds
        .iter()
        .map(|(_, ts)| {
            let mut v = Vec::new();
            flatten(ts.clone(), &mut v);
            v
        })
        .collect();
    // `GPME_NO_PANIC_SCALE=10` runs ten times as many cases (with new seeds).
    let scale: u64 = std::env::var("GPME_NO_PANIC_SCALE").ok().and_then(|s| s.parse().ok()).unwrap_or(1);
    let (mut cases, mut expanded) = (0usize, 0usize);
    let mut failures = Vec::new();
    // Mutated seeds: the 7-joint Panda less often, since a valid mutant expands in full.
    let panda = seeds.iter().position(|(n, _)| n == "panda");
    let others: Vec<usize> = (0..seeds.len()).filter(|&k| Some(k) != panda).collect();
    for seed in 0..4000 * scale {
        let mut rng = Rng(seed);
        let k = match panda {
            Some(p) if rng.below(10) == 0 => p,
            _ => *rng.pick(&others),
        };
        let mut toks = flat[k].clone();
        for _ in 0..1 + rng.below(3) {
            mutate(&mut rng, &mut toks);
        }
        let ts = rebuild(&toks);
        cases += 1;
        match run(&ts) {
            Ok(ok) => expanded += usize::from(ok),
            Err(why) => failures.push(format!("mutant seed {seed} of {}: {why}\n{ts}", seeds[k].0)),
        }
    }
    // Random expressions in mass, com, inertia and constraint positions.
    for seed in 0..2500 * scale {
        let mut rng = Rng(1 << 32 | seed);
        let src = TEMPLATE
            .replace("MASS", &random_expr(&mut rng, 3, false))
            .replace("COM", &random_expr(&mut rng, 2, false))
            .replace("IXX", &random_expr(&mut rng, 2, false))
            .replace("CONS", &random_expr(&mut rng, 4, true));
        let ts = TokenStream::from_str(&src).expect("template tokens");
        cases += 1;
        match run(&ts) {
            Ok(ok) => expanded += usize::from(ok),
            Err(why) => failures.push(format!("expression seed {seed}: {why}\n{src}")),
        }
    }
    let secs = start.elapsed().as_secs_f64();
    println!("{cases} cases, {expanded} expanded in full, {} failures, {secs:.1} s", failures.len());
    assert!(failures.is_empty(), "{} of {cases} cases failed; first:\n{}", failures.len(), failures[0]);
    assert!(expanded > cases / 20, "too few valid cases ({expanded}) to exercise the later stages");
}

/// No `HashMap` iteration order reaches emitted code: two expansions in one process (whose maps
/// get different hash keys) give the same tokens.
#[test]
fn expansion_is_deterministic() {
    for (name, ts) in seeds() {
        let first = gpme_gen::expand(ts.clone()).to_string();
        let second = gpme_gen::expand(ts).to_string();
        assert!(first == second, "{name}: two expansions differ");
    }
}

/// Without the equations (`Options { equations: false }`, the facade's `equations` feature off),
/// the expansion carries no equation text, and the functions are the same.
#[test]
fn equations_can_be_left_out() {
    for (name, ts) in seeds() {
        let with = gpme_gen::expand(ts.clone()).to_string();
        let without = gpme_gen::expand_with(ts, gpme_gen::emit::Options { equations: false }).to_string();
        assert!(with.contains("## terms"), "{name}: the default expansion carries the equations");
        assert!(!without.contains("## terms") && !without.contains("aligned"), "{name}: equations left in");
        assert!(without.contains("equations : \"\""), "{name}: INFO.equations is not empty");
        // Everything else is the same: `with` with its two equation strings emptied is `without`.
        let emptied = ["equations : ", "equations_latex : "].iter().fold(with.clone(), |s, key| {
            let start = s.find(key).map(|i| i + key.len()).expect("an equations field");
            let body = &s[start + 1..];
            let mut end = 0;
            while let Some(k) = body[end..].find('"') {
                end += k;
                // A quote after an even run of backslashes ends the literal.
                if (body[..end].len() - body[..end].trim_end_matches('\\').len()) % 2 == 0 {
                    break;
                }
                end += 1;
            }
            format!("{}\"\"{}", &s[..start], &body[end + 1..])
        });
        assert!(emptied == without, "{name}: the expansions differ in more than the equations");
    }
}

/// Every expansion gives `Model::split` its declared split as a constant (built by the runtime's
/// `const fn fixed_split`), which eq. (12), inlined into a stage, indexes with; without it the
/// trait's default would validate the split from `INFO` at every stage.
#[test]
fn the_split_is_emitted_as_a_constant() {
    for (name, ts) in seeds() {
        let code = gpme_gen::expand(ts).to_string();
        let split = code.find("fn split (").unwrap_or_else(|| panic!("{name}: no `split` in the expansion"));
        let body: String = code[split..].chars().take(400).collect();
        assert!(body.contains("const SPLIT") && body.contains("fixed_split"), "{name}: {body}");
    }
}
