//! Constraint equations given as text at run time (`"(x_E/a)^2 + (y_E/b)^2 - 1 = 0"`), with
//! value, gradient and Hessian by forward-mode differentiation over the variables.

use std::fmt;

#[derive(Clone, Debug, PartialEq)]
enum Node {
    Num(f64),
    Var(usize),
    Neg(Box<Node>),
    Bin(char, Box<Node>, Box<Node>),
    Pow(Box<Node>, i32),
    Call(String, Box<Node>),
}

/// A parsed expression over numbered variables.
#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    root: Node,
    pub vars: usize,
}

/// A parse error with the byte offset where it happened.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseError {
    pub at: usize,
    pub message: String,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} (at character {})", self.message, self.at + 1)
    }
}

impl std::error::Error for ParseError {}

/// The deepest expression tree accepted: parsing, evaluation and differentiation recurse over
/// the tree, so a bound keeps every input far from the stack's end.
pub const MAX_DEPTH: usize = 200;

struct Parser<'a, 'b> {
    s: &'a [u8],
    i: usize,
    resolve: &'b dyn Fn(&str) -> Option<Result<usize, f64>>,
    /// Open parentheses, unary minuses and calls around the current position.
    nesting: usize,
}

/// The depth of `root`, counted without recursion.
fn depth(root: &Node) -> usize {
    let mut stack = vec![(root, 1)];
    let mut deepest = 0;
    while let Some((n, d)) = stack.pop() {
        deepest = deepest.max(d);
        match n {
            Node::Num(_) | Node::Var(_) => {}
            Node::Neg(x) | Node::Pow(x, _) | Node::Call(_, x) => stack.push((x, d + 1)),
            Node::Bin(_, l, r) => {
                stack.push((l, d + 1));
                stack.push((r, d + 1));
            }
        }
    }
    deepest
}

impl Parser<'_, '_> {
    fn ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }
    fn peek(&mut self) -> Option<u8> {
        self.ws();
        self.s.get(self.i).copied()
    }
    fn err<T>(&self, m: impl Into<String>) -> Result<T, ParseError> {
        Err(ParseError { at: self.i, message: m.into() })
    }
    fn expr(&mut self) -> Result<Node, ParseError> {
        let outer = self.nesting;
        let mut l = self.term()?;
        while let Some(c @ (b'+' | b'-')) = self.peek() {
            self.i += 1;
            // Each operator of a chain deepens the tree by one, like a parenthesis.
            self.enter()?;
            let r = self.term()?;
            l = Node::Bin(c as char, Box::new(l), Box::new(r));
        }
        self.nesting = outer;
        Ok(l)
    }
    fn term(&mut self) -> Result<Node, ParseError> {
        let outer = self.nesting;
        let mut l = self.power()?;
        while let Some(c @ (b'*' | b'/')) = self.peek() {
            self.i += 1;
            self.enter()?;
            let r = self.power()?;
            l = Node::Bin(c as char, Box::new(l), Box::new(r));
        }
        self.nesting = outer;
        Ok(l)
    }
    fn power(&mut self) -> Result<Node, ParseError> {
        let b = self.primary()?;
        if self.peek() == Some(b'^') {
            self.i += 1;
            self.ws();
            let start = self.i;
            if self.s.get(self.i) == Some(&b'-') {
                self.i += 1;
            }
            while self.i < self.s.len() && self.s[self.i].is_ascii_digit() {
                self.i += 1;
            }
            let k: i32 = std::str::from_utf8(&self.s[start..self.i])
                .ok()
                .and_then(|t| t.parse().ok())
                .ok_or(ParseError { at: start, message: "`^` takes an integer exponent".into() })?;
            return Ok(Node::Pow(Box::new(b), k));
        }
        Ok(b)
    }
    fn primary(&mut self) -> Result<Node, ParseError> {
        if !matches!(self.peek(), Some(b'-' | b'(')) {
            return self.nested();
        }
        self.enter()?;
        let node = self.nested();
        self.nesting -= 1;
        node
    }
    fn enter(&mut self) -> Result<(), ParseError> {
        self.nesting += 1;
        if self.nesting > MAX_DEPTH {
            return self.err(format!("the expression is nested deeper than {MAX_DEPTH} levels: split it"));
        }
        Ok(())
    }
    fn nested(&mut self) -> Result<Node, ParseError> {
        match self.peek() {
            Some(b'-') => {
                self.i += 1;
                Ok(Node::Neg(Box::new(self.power()?)))
            }
            Some(b'(') => {
                self.i += 1;
                let e = self.expr()?;
                if self.peek() != Some(b')') {
                    return self.err("expected `)`");
                }
                self.i += 1;
                Ok(e)
            }
            Some(c) if c.is_ascii_digit() || c == b'.' => {
                let start = self.i;
                while self.i < self.s.len()
                    && (self.s[self.i].is_ascii_digit() || matches!(self.s[self.i], b'.' | b'e' | b'E'))
                {
                    if matches!(self.s[self.i], b'e' | b'E') && matches!(self.s.get(self.i + 1), Some(b'-' | b'+')) {
                        self.i += 1;
                    }
                    self.i += 1;
                }
                let t = std::str::from_utf8(&self.s[start..self.i]).unwrap_or("");
                t.parse().map(Node::Num).or_else(|_| self.err(format!("bad number `{t}`")))
            }
            Some(c) if c.is_ascii_alphabetic() || c == b'_' => {
                let start = self.i;
                while self.i < self.s.len() && (self.s[self.i].is_ascii_alphanumeric() || self.s[self.i] == b'_') {
                    self.i += 1;
                }
                let name = std::str::from_utf8(&self.s[start..self.i]).unwrap_or("").to_string();
                if self.peek() == Some(b'(') {
                    if !["sin", "cos", "tan", "sqrt", "exp", "ln"].contains(&name.as_str()) {
                        return Err(ParseError { at: start, message: format!("unsupported function `{name}`") });
                    }
                    self.i += 1;
                    self.enter()?;
                    let a = self.expr()?;
                    self.nesting -= 1;
                    if self.peek() != Some(b')') {
                        return self.err("expected `)`");
                    }
                    self.i += 1;
                    return Ok(Node::Call(name, Box::new(a)));
                }
                match (self.resolve)(&name) {
                    Some(Ok(v)) => Ok(Node::Var(v)),
                    Some(Err(c)) => Ok(Node::Num(c)),
                    None => Err(ParseError { at: start, message: format!("unknown name `{name}`") }),
                }
            }
            _ => self.err("expected a number, a name or `(`"),
        }
    }
}

/// Value, gradient and Hessian with respect to `vars` variables.
#[derive(Clone, Debug)]
pub struct Jet {
    pub v: f64,
    pub g: Vec<f64>,
    pub h: Vec<f64>,
}

impl Jet {
    fn constant(v: f64, n: usize) -> Jet {
        Jet { v, g: vec![0.0; n], h: vec![0.0; n * n] }
    }
    /// `f(self)` given `f`, `f'` and `f''` at `self.v`.
    fn chain(&self, f: f64, d1: f64, d2: f64) -> Jet {
        let n = self.g.len();
        let mut h = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                h[i * n + j] = d1 * self.h[i * n + j] + d2 * self.g[i] * self.g[j];
            }
        }
        Jet { v: f, g: self.g.iter().map(|g| d1 * g).collect(), h }
    }
    fn add(&self, o: &Jet, sign: f64) -> Jet {
        Jet {
            v: self.v + sign * o.v,
            g: self.g.iter().zip(&o.g).map(|(a, b)| a + sign * b).collect(),
            h: self.h.iter().zip(&o.h).map(|(a, b)| a + sign * b).collect(),
        }
    }
    fn mul(&self, o: &Jet) -> Jet {
        let n = self.g.len();
        let mut h = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                h[i * n + j] =
                    self.h[i * n + j] * o.v + o.h[i * n + j] * self.v + self.g[i] * o.g[j] + self.g[j] * o.g[i];
            }
        }
        Jet { v: self.v * o.v, g: self.g.iter().zip(&o.g).map(|(a, b)| a * o.v + b * self.v).collect(), h }
    }
}

impl Expr {
    /// Parses `text`; `resolve` maps a name to a variable index (`Ok`) or a constant (`Err`).
    pub fn parse(
        text: &str,
        vars: usize,
        resolve: &dyn Fn(&str) -> Option<Result<usize, f64>>,
    ) -> Result<Expr, ParseError> {
        let mut p = Parser { s: text.as_bytes(), i: 0, resolve, nesting: 0 };
        let root = p.expr()?;
        if p.peek().is_some() {
            return p.err("unexpected text after the expression");
        }
        if depth(&root) > MAX_DEPTH {
            return Err(ParseError {
                at: 0,
                message: format!("the expression is nested deeper than {MAX_DEPTH} levels: split it"),
            });
        }
        Ok(Expr { root, vars })
    }

    /// Parses `lhs = rhs` as `lhs - rhs`.
    pub fn parse_equation(
        text: &str,
        vars: usize,
        resolve: &dyn Fn(&str) -> Option<Result<usize, f64>>,
    ) -> Result<Expr, ParseError> {
        let Some(eq) = text.find('=') else {
            return Err(ParseError { at: 0, message: "a constraint is an equation `lhs = rhs`".into() });
        };
        let l = Expr::parse(&text[..eq], vars, resolve)?;
        let r = Expr::parse(&text[eq + 1..], vars, resolve).map_err(|e| ParseError { at: e.at + eq + 1, ..e })?;
        Ok(Expr { root: Node::Bin('-', Box::new(l.root), Box::new(r.root)), vars })
    }

    /// Whether variable `var` occurs in the expression.
    pub fn uses(&self, var: usize) -> bool {
        fn go(n: &Node, var: usize) -> bool {
            match n {
                Node::Num(_) => false,
                Node::Var(i) => *i == var,
                Node::Neg(a) | Node::Pow(a, _) | Node::Call(_, a) => go(a, var),
                Node::Bin(_, a, b) => go(a, var) || go(b, var),
            }
        }
        go(&self.root, var)
    }

    /// Value, gradient and Hessian at `x`.
    pub fn jet(&self, x: &[f64]) -> Jet {
        fn go(n: &Node, x: &[f64]) -> Jet {
            let k = x.len();
            match n {
                Node::Num(c) => Jet::constant(*c, k),
                Node::Var(i) => {
                    let mut j = Jet::constant(x[*i], k);
                    j.g[*i] = 1.0;
                    j
                }
                Node::Neg(a) => go(a, x).chain(-go(a, x).v, -1.0, 0.0),
                Node::Bin(op, a, b) => {
                    let (a, b) = (go(a, x), go(b, x));
                    match op {
                        '+' => a.add(&b, 1.0),
                        '-' => a.add(&b, -1.0),
                        '*' => a.mul(&b),
                        _ => a.mul(&b.chain(1.0 / b.v, -1.0 / (b.v * b.v), 2.0 / (b.v * b.v * b.v))),
                    }
                }
                Node::Pow(a, p) => {
                    let a = go(a, x);
                    let pf = *p as f64;
                    a.chain(a.v.powi(*p), pf * a.v.powi(p - 1), pf * (pf - 1.0) * a.v.powi(p - 2))
                }
                Node::Call(f, a) => {
                    let a = go(a, x);
                    let v = a.v;
                    match f.as_str() {
                        "sin" => a.chain(v.sin(), v.cos(), -v.sin()),
                        "cos" => a.chain(v.cos(), -v.sin(), -v.cos()),
                        "tan" => {
                            let t = v.tan();
                            a.chain(t, 1.0 + t * t, 2.0 * t * (1.0 + t * t))
                        }
                        "sqrt" => {
                            let s = v.sqrt();
                            a.chain(s, 0.5 / s, -0.25 / (s * v))
                        }
                        "exp" => a.chain(v.exp(), v.exp(), v.exp()),
                        _ => a.chain(v.ln(), 1.0 / v, -1.0 / (v * v)),
                    }
                }
            }
        }
        go(&self.root, x)
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn deep_expressions_are_refused_not_a_stack_overflow() {
        let none = |_: &str| None;
        let x = |n: &str| (n == "x").then_some(Ok(0));
        for text in [
            format!("{}x{}", "(".repeat(100_000), ")".repeat(100_000)),
            format!("{}x", "-".repeat(100_000)),
            format!("{}x{}", "sin(".repeat(100_000), ")".repeat(100_000)),
            vec!["x"; 100_000].join(" + "),
        ] {
            let e = Expr::parse(&text, 1, &x).unwrap_err();
            assert!(e.message.contains("nested deeper than 200"), "{}", e.message);
        }
        let ok = format!("{}1{}", "(".repeat(150), ")".repeat(150));
        assert!(Expr::parse(&ok, 0, &none).is_ok());
    }

    use super::*;

    #[test]
    fn ellipse_jet() {
        let resolve = |n: &str| match n {
            "x" => Some(Ok(0)),
            "y" => Some(Ok(1)),
            "a" => Some(Err(2.0)),
            _ => None,
        };
        let e = Expr::parse_equation("(x/a)^2 + y^2 - 1 = 0", 2, &resolve).unwrap();
        let j = e.jet(&[1.0, 0.5]);
        assert!((j.v - (0.25 + 0.25 - 1.0)).abs() < 1e-15);
        assert!((j.g[0] - 0.5).abs() < 1e-15 && (j.g[1] - 1.0).abs() < 1e-15);
        assert!((j.h[0] - 0.5).abs() < 1e-15 && (j.h[3] - 2.0).abs() < 1e-15 && j.h[1] == 0.0);
        assert!(Expr::parse("foo(x)", 2, &resolve).unwrap_err().message.contains("unsupported"));
        assert!(Expr::parse("x + q", 2, &resolve).unwrap_err().message.contains("unknown name"));
    }
}
