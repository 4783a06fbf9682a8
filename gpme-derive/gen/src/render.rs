//! Render: a scheduled program as plain text and as LaTeX, for `INFO.equations` and the
//! snapshots.

use crate::expr::{Arena, Func, Id, Node};
use crate::num::Num;
use crate::schedule::{Op, Program};
use std::fmt::Write;

impl Program {
    /// The program as plain text: one assignment per line, then the outputs by name.
    pub fn text(&self, a: &Arena, outputs: &[(String, Id)]) -> String {
        let mut s = String::new();
        for (k, (_, op)) in self.stmts.iter().enumerate() {
            match op {
                Op::SinCos(x) => {
                    let x = self.text_operand(a, *x, false);
                    let (sn, cn) = self.sin_cos_names(k);
                    let _ = writeln!(s, "{sn} = sin({x}); {cn} = cos({x})");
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
                    let (sn, cn) = self.sin_cos_names(k);
                    let _ = writeln!(s, "{} &= \\sin {x}, \\quad {} = \\cos {x} \\\\", tex_var(&sn), tex_var(&cn));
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
        match self.leaf(a, id) {
            Some(Node::Num(n)) => {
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
            Some(Node::Sym(s)) => {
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
                    tex_var(&v)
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

/// A statement variable in LaTeX: `x12` -> `x_{12}`, `s2` -> `s_{2}`, `sx7` -> `\tilde{s}_{7}`.
fn tex_var(v: &str) -> String {
    let split = v.find(|c: char| c.is_ascii_digit()).unwrap_or(v.len());
    let (stem, k) = v.split_at(split);
    match stem.strip_suffix('x').filter(|s| !s.is_empty()) {
        Some(f) => format!("\\tilde{{{f}}}_{{{k}}}"),
        None => format!("{stem}_{{{k}}}"),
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
    fn names() {
        assert_eq!(latex_name("psi1_dot"), "\\dot{\\psi}_{1}");
        assert_eq!(latex_name("z_a"), "z_{a}");
        assert_eq!(latex_name("q3"), "q_{3}");
        assert_eq!(tex_var("x12"), "x_{12}");
        assert_eq!(tex_var("c2"), "c_{2}");
        assert_eq!(tex_var("sx7"), "\\tilde{s}_{7}");
    }
}
