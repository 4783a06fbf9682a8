//! Stage 1, syntax: `impl Parse` for the declaration, kept close to what was written.
//!
//! Nothing is resolved here; names stay `Ident`s so that later stages can point at them.

mod fields;
mod task;

pub use fields::{parse_fields, Field, Value};
pub use task::{AxisDecl, Mode, PathDecl, TimeLawDecl};

use fields::parse_value;

use crate::num::Num;
use proc_macro2::Span;
use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::{braced, bracketed, parenthesized, Attribute, Ident, LitFloat, LitInt, Token, Visibility};

/// An angle unit written after a value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unit {
    Deg,
    Rad,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
}

/// An expression as written: numbers, names, `P.x` point coordinates, calls, `+ - * /`, integer
/// powers `^`, and angle units.
#[derive(Clone, Debug)]
pub enum Ex {
    Num(Num, Span),
    /// A literal that is not a finite `f64` (`1e400`), kept for the model stage to report.
    BadNum(String, Span),
    Name(Ident),
    Field(Ident, Ident),
    Call(Ident, Vec<Ex>),
    Neg(Box<Ex>, Span),
    Bin(Box<Ex>, BinOp, Box<Ex>),
    /// `x^k`; `k` as written (saturated), so that the model stage can bound it.
    Pow(Box<Ex>, i64, Span),
    Angle(Box<Ex>, Unit, Span),
}

impl Ex {
    pub fn span(&self) -> Span {
        match self {
            Ex::Num(_, s) | Ex::BadNum(_, s) | Ex::Neg(_, s) | Ex::Pow(_, _, s) | Ex::Angle(_, _, s) => *s,
            Ex::Name(i) | Ex::Field(i, _) | Ex::Call(i, _) => i.span(),
            Ex::Bin(l, _, _) => l.span(),
        }
    }

    /// The literal value, if the expression is a plain (possibly negated) number.
    pub fn literal(&self) -> Option<f64> {
        match self {
            Ex::Num(n, _) => Some(n.to_f64()),
            Ex::Neg(x, _) => x.literal().map(|v| -v),
            _ => None,
        }
    }
}

fn parse_number(input: ParseStream) -> syn::Result<Ex> {
    if input.peek(LitFloat) {
        let lit: LitFloat = input.parse()?;
        if !lit.suffix().is_empty() {
            return Err(syn::Error::new(lit.span(), "write the number without a type suffix, e.g. `0.5`"));
        }
        Ok(number(lit.base10_digits(), lit.span()))
    } else {
        let lit: LitInt = input.parse()?;
        if !lit.suffix().is_empty() {
            return Err(syn::Error::new(lit.span(), "write the number without a type suffix, e.g. `2`"));
        }
        Ok(number(lit.base10_digits(), lit.span()))
    }
}

fn number(digits: &str, span: Span) -> Ex {
    match Num::parse_decimal(digits) {
        Some(n) => Ex::Num(n, span),
        None => Ex::BadNum(digits.to_string(), span),
    }
}

/// How deeply parentheses and unary minus may nest in one expression.
pub const MAX_NESTING: usize = 64;

thread_local! {
    static DEPTH: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// One level of nesting while it is parsed; errors past [`MAX_NESTING`] instead of recursing on.
struct Nested;

impl Nested {
    fn enter(span: Span) -> syn::Result<Nested> {
        let d = DEPTH.with(|d| {
            d.set(d.get() + 1);
            d.get()
        });
        let guard = Nested;
        if d > MAX_NESTING {
            return Err(syn::Error::new(
                span,
                format!("expression nested deeper than {MAX_NESTING} levels: name a part of it with a parameter or simplify it"),
            ));
        }
        Ok(guard)
    }
}

impl Drop for Nested {
    fn drop(&mut self) {
        DEPTH.with(|d| d.set(d.get().saturating_sub(1)));
    }
}

fn parse_primary(input: ParseStream) -> syn::Result<Ex> {
    let mut e = if input.peek(Token![-]) {
        let m: Token![-] = input.parse()?;
        let _level = Nested::enter(m.span)?;
        let inner = parse_power(input)?;
        return Ok(Ex::Neg(Box::new(inner), m.span));
    } else if input.peek(syn::token::Paren) {
        let content;
        let paren = parenthesized!(content in input);
        let _level = Nested::enter(paren.span.join())?;
        let e = parse_expr(&content)?;
        if !content.is_empty() {
            return Err(content.error("expected `)` after the expression"));
        }
        e
    } else if input.peek(LitFloat) || input.peek(LitInt) {
        parse_number(input)?
    } else if input.peek(Ident) {
        let id: Ident = input.parse()?;
        if input.peek(Token![.]) {
            input.parse::<Token![.]>()?;
            let field: Ident = input.parse()?;
            Ex::Field(id, field)
        } else if input.peek(syn::token::Paren) {
            let content;
            let paren = parenthesized!(content in input);
            let _level = Nested::enter(paren.span.join())?;
            let args: Punctuated<Ex, Token![,]> = Punctuated::parse_terminated_with(&content, parse_expr)?;
            Ex::Call(id, args.into_iter().collect())
        } else {
            Ex::Name(id)
        }
    } else {
        return Err(input.error("expected a number, a name, `P.x` or a parenthesised expression"));
    };
    // An angle unit binds to the value right before it: `90 deg`, `(q0 + 1) rad`.
    if input.peek(Ident) {
        let fork = input.fork();
        let unit: Ident = fork.parse()?;
        let u = match unit.to_string().as_str() {
            "deg" => Some(Unit::Deg),
            "rad" => Some(Unit::Rad),
            _ => None,
        };
        if let Some(u) = u {
            input.parse::<Ident>()?;
            e = Ex::Angle(Box::new(e), u, unit.span());
        }
    }
    Ok(e)
}

fn parse_power(input: ParseStream) -> syn::Result<Ex> {
    let base = parse_primary(input)?;
    if input.peek(Token![^]) {
        let caret: Token![^] = input.parse()?;
        let negative = input.peek(Token![-]);
        if negative {
            input.parse::<Token![-]>()?;
        }
        let k: LitInt = input.parse().map_err(|_| {
            syn::Error::new(caret.span, "`^` takes an integer exponent, e.g. `x^2`; write `sqrt(x)` for a square root")
        })?;
        let k: i64 = k.base10_parse::<u64>().map_or(i64::MAX, |k| i64::try_from(k).unwrap_or(i64::MAX));
        return Ok(Ex::Pow(Box::new(base), if negative { -k } else { k }, caret.span));
    }
    Ok(base)
}

fn parse_term(input: ParseStream) -> syn::Result<Ex> {
    let mut lhs = parse_power(input)?;
    loop {
        let op = if input.peek(Token![*]) {
            input.parse::<Token![*]>()?;
            BinOp::Mul
        } else if input.peek(Token![/]) {
            input.parse::<Token![/]>()?;
            BinOp::Div
        } else {
            return Ok(lhs);
        };
        let rhs = parse_power(input)?;
        lhs = Ex::Bin(Box::new(lhs), op, Box::new(rhs));
    }
}

/// An expression: `+ -` over `* /` over `^` over primaries.
pub fn parse_expr(input: ParseStream) -> syn::Result<Ex> {
    let mut lhs = parse_term(input)?;
    loop {
        let op = if input.peek(Token![+]) {
            input.parse::<Token![+]>()?;
            BinOp::Add
        } else if input.peek(Token![-]) && !input.peek(Token![->]) {
            input.parse::<Token![-]>()?;
            BinOp::Sub
        } else {
            return Ok(lhs);
        };
        let rhs = parse_term(input)?;
        lhs = Ex::Bin(Box::new(lhs), op, Box::new(rhs));
    }
}

/// One `link revolute { ... }` or `link prismatic { ... }` row.
#[derive(Clone, Debug)]
pub struct LinkDecl {
    pub kw: Ident,
    pub kind: Ident,
    pub fields: Vec<Field>,
}

/// `point E: link 4, [0, 0, 0]`
#[derive(Clone, Debug)]
pub struct PointDecl {
    pub name: Ident,
    pub link: LitInt,
    pub position: Vec<Ex>,
    pub span: Span,
}

/// `constraint NAME: BODY;`
#[derive(Clone, Debug)]
pub struct ConstraintDecl {
    pub name: Ident,
    pub body: ConstraintBody,
}

/// What a constraint says.
#[derive(Clone, Debug)]
pub enum ConstraintBody {
    /// `lhs = rhs`
    Equation { lhs: Ex, rhs: Ex },
    /// `E follows SHAPE { .. }` or `E on SHAPE { .. }`
    Path(PathDecl),
    /// `link K AXIS along [x, y, z]`
    Axis(AxisDecl),
}

/// `name: value` settings at the top of a declaration (`convention`, `gravity`).
#[derive(Clone, Debug)]
pub struct Setting {
    pub key: Ident,
    pub value: Value,
}

/// The whole declaration.
#[derive(Debug)]
pub struct Decl {
    pub attrs: Vec<Attribute>,
    pub vis: Visibility,
    pub name: Ident,
    pub settings: Vec<Setting>,
    pub params: Vec<(Ident, Ex)>,
    pub coordinates: Vec<Ident>,
    pub links: Vec<LinkDecl>,
    pub points: Vec<PointDecl>,
    pub constraints: Vec<ConstraintDecl>,
    pub independent: Option<(Ident, Vec<Ident>)>,
    pub time_law: Option<TimeLawDecl>,
    pub body_span: Span,
}

fn ident_list(input: ParseStream) -> syn::Result<Vec<Ident>> {
    let content;
    braced!(content in input);
    let items: Punctuated<Ident, Token![,]> = Punctuated::parse_terminated(&content)?;
    Ok(items.into_iter().collect())
}

const SECTIONS: &str = "`convention:`, `gravity:`, `params { .. }`, `coordinates { .. }`, `link revolute { .. }`, \
                        `link prismatic { .. }`, `point NAME: link K, [x, y, z];`, `constraint NAME: lhs = rhs;`, \
                        `constraint NAME: P follows SHAPE { .. };`, `time_law: KIND { T: .. };` or `independent { .. }`";

impl Parse for Decl {
    fn parse(input: ParseStream) -> syn::Result<Decl> {
        let attrs = input.call(Attribute::parse_outer)?;
        let vis: Visibility = input.parse()?;
        input
            .parse::<Token![mod]>()
            .map_err(|e| syn::Error::new(e.span(), "a model starts with `pub mod NAME { ... }`"))?;
        let name: Ident = input.parse()?;
        let body;
        let brace = braced!(body in input);
        if !input.is_empty() {
            return Err(input.error("one `gpme_model!` declares one model; write a second `gpme_model!` for another"));
        }
        let mut d = Decl {
            attrs,
            vis,
            name,
            settings: vec![],
            params: vec![],
            coordinates: vec![],
            links: vec![],
            points: vec![],
            constraints: vec![],
            independent: None,
            time_law: None,
            body_span: brace.span.join(),
        };
        let input = &body;
        while !input.is_empty() {
            let kw: Ident = input.parse()?;
            match kw.to_string().as_str() {
                "params" => {
                    let content;
                    braced!(content in input);
                    for f in parse_fields(&content)? {
                        match f.value {
                            Value::Expr(e) => d.params.push((f.key, e)),
                            v => {
                                return Err(syn::Error::new(
                                    v.span(),
                                    "a parameter's default is a number, e.g. `a: 0.3`",
                                ))
                            }
                        }
                    }
                }
                "coordinates" => d.coordinates.extend(ident_list(input)?),
                "independent" => {
                    let list = ident_list(input)?;
                    d.independent = Some((kw, list));
                }
                "link" => {
                    let kind: Ident = input.parse()?;
                    let content;
                    braced!(content in input);
                    let fields = parse_fields(&content)?;
                    d.links.push(LinkDecl { kw, kind, fields });
                }
                "point" => {
                    let name: Ident = input.parse()?;
                    input.parse::<Token![:]>()?;
                    let link_kw: Ident = input.parse()?;
                    if link_kw != "link" {
                        return Err(syn::Error::new(link_kw.span(), "write `point NAME: link K, [x, y, z];`"));
                    }
                    let link: LitInt = input.parse()?;
                    input.parse::<Token![,]>()?;
                    let content;
                    let b = bracketed!(content in input);
                    let items: Punctuated<Ex, Token![,]> = Punctuated::parse_terminated_with(&content, parse_expr)?;
                    input.parse::<Token![;]>()?;
                    d.points.push(PointDecl { name, link, position: items.into_iter().collect(), span: b.span.join() });
                }
                "constraint" => {
                    let name: Ident = input.parse()?;
                    input.parse::<Token![:]>()?;
                    let body = if task::is_task(input) {
                        if input.peek(Ident) && input.fork().parse::<Ident>().is_ok_and(|k| k == "link") {
                            ConstraintBody::Axis(task::parse_axis(input)?)
                        } else {
                            ConstraintBody::Path(task::parse_path(input)?)
                        }
                    } else {
                        let lhs = parse_expr(input)?;
                        input.parse::<Token![=]>().map_err(|e| {
                            syn::Error::new(
                                e.span(),
                                "a constraint is an equation `lhs = rhs;` (e.g. `E.z - z_a = 0;`) or a task \
                                 (`E follows line { .. };`, `E on circle { .. };`, `link 6 z along [0, 0, -1];`)",
                            )
                        })?;
                        let rhs = parse_expr(input)?;
                        ConstraintBody::Equation { lhs, rhs }
                    };
                    input.parse::<Token![;]>()?;
                    d.constraints.push(ConstraintDecl { name, body });
                }
                "time_law" if input.peek(Token![:]) => {
                    let law = task::parse_time_law(kw, input)?;
                    if d.time_law.is_some() {
                        return Err(syn::Error::new(
                            law.kw.span(),
                            "a model has one time law: remove this second `time_law:`",
                        ));
                    }
                    d.time_law = Some(law);
                }
                _ if input.peek(Token![:]) => {
                    input.parse::<Token![:]>()?;
                    let value = parse_value(input)?;
                    input.parse::<Token![;]>()?;
                    d.settings.push(Setting { key: kw, value });
                }
                other => {
                    return Err(syn::Error::new(kw.span(), format!("unknown section `{other}`: expected {SECTIONS}")));
                }
            }
        }
        Ok(d)
    }
}
