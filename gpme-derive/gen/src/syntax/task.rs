//! The task forms of `constraint NAME: ...;` and the `time_law:` section.
//!
//! - `E follows line { from: [..], to: [..] }`: timed, `E = p(s(t))` (3 equations, or the
//!   components listed as in `E[x, y] follows ...`);
//! - `E on ellipse { center: [..], a: .., b: .. }`: path only (2 equations);
//! - `link 6 z along [0, 0, -1]`: a link frame's axis held along a direction (2 equations);
//! - `time_law: quintic { T: 1.0 };`: the law that moves `s` of the timed patterns.

use super::{parse_expr, parse_fields, Ex, Field};
use proc_macro2::Span;
use syn::parse::ParseStream;
use syn::punctuated::Punctuated;
use syn::{braced, bracketed, Ident, LitInt, Token};

/// Whether the point is timed along the curve or only kept on it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// `follows`: `P = p(s(t))`.
    Timed,
    /// `on`: the point stays on the curve.
    PathOnly,
}

/// `E[x, y] follows SHAPE { fields }` or `E on SHAPE { fields }`.
#[derive(Clone, Debug)]
pub struct PathDecl {
    pub point: Ident,
    /// `[x, y]` after the point: the components that are constrained (timed only).
    pub components: Option<(Vec<Ident>, Span)>,
    pub mode: Mode,
    pub mode_kw: Ident,
    pub shape: Ident,
    pub fields: Vec<Field>,
    pub fields_span: Span,
}

/// `link K AXIS along [x, y, z]`.
#[derive(Clone, Debug)]
pub struct AxisDecl {
    pub link: LitInt,
    pub axis: Ident,
    pub direction: Vec<Ex>,
    pub direction_span: Span,
}

/// `time_law: KIND { T: .., accel_fraction: .., jerk_fraction: .. };`
#[derive(Clone, Debug)]
pub struct TimeLawDecl {
    pub kw: Ident,
    pub kind: Ident,
    pub fields: Vec<Field>,
}

const PATH_FORMS: &str = "write `P follows SHAPE { .. }` (timed) or `P on SHAPE { .. }` (path only), e.g. \
                          `E follows line { from: [0.5, 0, 0.4], to: [0.5, 0.3, 0.4] }`";

/// Whether a constraint's body is a task rather than an equation: `link K ...`, or a name
/// followed by `follows`, `on` or `[`.
pub(super) fn is_task(input: ParseStream) -> bool {
    let fork = input.fork();
    let Ok(first) = fork.parse::<Ident>() else { return false };
    if first == "link" {
        return fork.peek(LitInt);
    }
    if fork.peek(syn::token::Bracket) {
        return true;
    }
    fork.parse::<Ident>().is_ok_and(|kw| kw == "follows" || kw == "on")
}

pub(super) fn parse_axis(input: ParseStream) -> syn::Result<AxisDecl> {
    input.parse::<Ident>()?;
    let link: LitInt = input.parse()?;
    let axis: Ident = input.parse()?;
    let along: Ident = input.parse()?;
    if along != "along" {
        return Err(syn::Error::new(
            along.span(),
            "write `link K AXIS along [x, y, z]`, e.g. `link 6 z along [0, 0, -1]`",
        ));
    }
    let content;
    let b = bracketed!(content in input);
    let items: Punctuated<Ex, Token![,]> = Punctuated::parse_terminated_with(&content, parse_expr)?;
    Ok(AxisDecl { link, axis, direction: items.into_iter().collect(), direction_span: b.span.join() })
}

pub(super) fn parse_path(input: ParseStream) -> syn::Result<PathDecl> {
    let point: Ident = input.parse()?;
    let components = if input.peek(syn::token::Bracket) {
        let content;
        let b = bracketed!(content in input);
        let items: Punctuated<Ident, Token![,]> = Punctuated::parse_terminated(&content)?;
        Some((items.into_iter().collect(), b.span.join()))
    } else {
        None
    };
    let mode_kw: Ident = input.parse().map_err(|e| syn::Error::new(e.span(), PATH_FORMS))?;
    let mode = match mode_kw.to_string().as_str() {
        "follows" => Mode::Timed,
        "on" => Mode::PathOnly,
        _ => return Err(syn::Error::new(mode_kw.span(), PATH_FORMS)),
    };
    let shape: Ident = input.parse().map_err(|e| syn::Error::new(e.span(), PATH_FORMS))?;
    let content;
    let b = braced!(content in input);
    let fields = parse_fields(&content)?;
    Ok(PathDecl { point, components, mode, mode_kw, shape, fields, fields_span: b.span.join() })
}

pub(super) fn parse_time_law(kw: Ident, input: ParseStream) -> syn::Result<TimeLawDecl> {
    input.parse::<Token![:]>()?;
    let kind: Ident = input.parse().map_err(|e| {
        syn::Error::new(e.span(), "write `time_law: quintic { T: 1.0 };` (or trapezoidal, cycloidal, s_curve)")
    })?;
    let content;
    braced!(content in input);
    let fields = parse_fields(&content)?;
    input.parse::<Token![;]>()?;
    Ok(TimeLawDecl { kw, kind, fields })
}
