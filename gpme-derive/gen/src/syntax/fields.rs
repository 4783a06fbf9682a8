//! Blocks of `key: value` fields (link rows, inertia, patterns, time laws) and their values.

use super::{parse_expr, Ex};
use proc_macro2::Span;
use syn::parse::ParseStream;
use syn::punctuated::Punctuated;
use syn::{braced, bracketed, Ident, Token};

/// `key: value` inside a braced block.
#[derive(Clone, Debug)]
pub struct Field {
    pub key: Ident,
    pub value: Value,
}

#[derive(Clone, Debug)]
pub enum Value {
    Expr(Ex),
    /// `[e, e, e]`
    List(Vec<Ex>, Span),
    /// `{ key: value, ... }`
    Block(Vec<Field>, Span),
}

impl Value {
    pub fn span(&self) -> Span {
        match self {
            Value::Expr(e) => e.span(),
            Value::List(_, s) | Value::Block(_, s) => *s,
        }
    }
}

pub(super) fn parse_value(input: ParseStream) -> syn::Result<Value> {
    if input.peek(syn::token::Bracket) {
        let content;
        let b = bracketed!(content in input);
        let items: Punctuated<Ex, Token![,]> = Punctuated::parse_terminated_with(&content, parse_expr)?;
        Ok(Value::List(items.into_iter().collect(), b.span.join()))
    } else if input.peek(syn::token::Brace) {
        let content;
        let b = braced!(content in input);
        Ok(Value::Block(parse_fields(&content)?, b.span.join()))
    } else {
        Ok(Value::Expr(parse_expr(input)?))
    }
}

/// `key: value, key: value, ...` (trailing comma allowed).
pub fn parse_fields(input: ParseStream) -> syn::Result<Vec<Field>> {
    let mut fields = Vec::new();
    while !input.is_empty() {
        let key: Ident = input.parse()?;
        input.parse::<Token![:]>().map_err(|e| syn::Error::new(e.span(), format!("expected `:` after `{key}`")))?;
        let value = parse_value(input)?;
        fields.push(Field { key, value });
        if input.is_empty() {
            break;
        }
        input.parse::<Token![,]>()?;
    }
    Ok(fields)
}
