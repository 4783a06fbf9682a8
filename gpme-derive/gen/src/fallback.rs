//! Fallback: what `gpme_model!` emits next to its errors (thiserror's `fallback.rs`).
//!
//! A declaration that does not validate still declares a module with the declared name, its
//! `Params` (with the parameter fields, if those parse) and a `Model`, so that user code such as
//! `NAME::Model::default()` type-checks and the user sees their real error, not a cascade.

use proc_macro2::{Delimiter, TokenStream, TokenTree};
use quote::quote;
use syn::parse::{Parse, ParseStream};
use syn::{braced, Attribute, Ident, Token, Visibility};

/// As much of the declaration as a stub needs: `#[attrs] vis mod NAME { body }`.
struct Outline {
    attrs: Vec<Attribute>,
    vis: Visibility,
    name: Ident,
    body: TokenStream,
}

impl Parse for Outline {
    fn parse(input: ParseStream) -> syn::Result<Outline> {
        let attrs = input.call(Attribute::parse_outer)?;
        let vis: Visibility = input.parse()?;
        input.parse::<Token![mod]>()?;
        let name: Ident = input.parse()?;
        let content;
        braced!(content in input);
        let body: TokenStream = content.parse()?;
        Ok(Outline { attrs, vis, name, body })
    }
}

/// The parameter names of the first `params { name: value, ... }` block, each a name followed
/// by `:` at the start of a comma-separated entry.
fn param_names(body: TokenStream) -> Vec<Ident> {
    let mut tokens = body.into_iter().peekable();
    while let Some(t) = tokens.next() {
        let TokenTree::Ident(kw) = &t else { continue };
        if kw != "params" {
            continue;
        }
        let Some(TokenTree::Group(g)) = tokens.peek() else { continue };
        if g.delimiter() != Delimiter::Brace {
            continue;
        }
        let mut names: Vec<Ident> = Vec::new();
        let mut entry: Vec<TokenTree> = Vec::new();
        let mut flush = |entry: &mut Vec<TokenTree>| {
            if let [TokenTree::Ident(id), TokenTree::Punct(p), ..] = &entry[..] {
                let usable = syn::parse2::<Ident>(TokenTree::Ident(id.clone()).into()).is_ok();
                if p.as_char() == ':' && usable && !names.iter().any(|n| n == id) {
                    names.push(id.clone());
                }
            }
            entry.clear();
        };
        for t in g.stream() {
            match &t {
                TokenTree::Punct(p) if p.as_char() == ',' => flush(&mut entry),
                _ => entry.push(t),
            }
        }
        flush(&mut entry);
        return names;
    }
    Vec::new()
}

/// The stub module for a declaration that failed, or nothing if not even its outline parses.
pub fn stub(input: TokenStream) -> TokenStream {
    let Ok(Outline { attrs, vis, name, body }) = syn::parse2::<Outline>(input) else {
        return TokenStream::new();
    };
    let params = param_names(body);
    let name_str = name.to_string();
    quote! {
        #(#attrs)*
        #[allow(non_snake_case, dead_code, clippy::all)]
        #vis mod #name {
            /// Parameters (stub: the declaration has errors).
            #[derive(Clone, Copy, Debug, Default, PartialEq)]
            pub struct Params { #(pub #params: f64,)* }

            /// The model (stub: the declaration has errors).
            #[derive(Clone, Copy, Debug, Default, PartialEq)]
            pub struct Model { pub params: Params }

            /// Static description (stub: the declaration has errors).
            pub static INFO: ::gpme::runtime::ModelInfo = ::gpme::runtime::ModelInfo {
                name: #name_str,
                convention: "standard",
                coordinates: &[],
                joints: &[],
                ranges: &[],
                params: &[],
                points: &[],
                constraints: &[],
                independent: &[],
                dependent: &[],
                tip: None,
                tasks: &[],
                time_law: None,
                mass_algorithm: "",
                ops: &[],
                equations: "",
                equations_latex: "",
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use std::str::FromStr;

    fn expand(src: &str) -> String {
        crate::expand(proc_macro2::TokenStream::from_str(src).unwrap_or_default()).to_string()
    }

    #[test]
    fn errors_come_with_a_stub_of_the_declared_names() {
        // A syntax error (no `:` after `mass`) still leaves the outline and the parameters.
        let out = expand("pub mod arm { params { a: 0.3, b: 1 / 0, } coordinates { q1 } link revolute { mass 1 } }");
        assert!(out.contains("compile_error"));
        assert!(out.contains("pub mod arm"));
        assert!(out.contains("pub struct Params { pub a : f64 , pub b : f64 , }"), "{out}");
        assert!(out.contains("pub struct Model"));
        assert!(out.contains("pub static INFO"));
    }

    #[test]
    fn no_outline_no_stub() {
        let out = expand("struct Nope;");
        assert!(out.contains("compile_error"));
        assert!(!out.contains("struct Params"));
    }
}
