//! The engine behind `gpme_model!`, as an ordinary library so that tests, benchmarks and tools
//! can reach it (the `pest_derive` / `pest_generator` split).
//!
//! The stages, each its own module with its own types and testable alone; later stages keep
//! only `Span`s of what was written:
//!
//! | stage | module | job | fails? |
//! |---|---|---|---|
//! | syntax | [`syntax`] | `impl Parse` for the declaration | syn errors |
//! | model | [`model`] | resolve every name into typed ids, check physics and numbers | yes, only here |
//! | lower | [`chain`] | D-H rows to constant transforms around pure joint motions, in the arena | no |
//! | recursions | [`dynamics`] over [`expr`], [`diff`], [`linalg`] | Newton-Euler, CRBA, points, constraints | no |
//! | schedule | [`schedule`] | reachable ids to statements, op counts | no |
//! | render | [`render`] | statements as text and LaTeX | no |
//! | emit | [`emit`] | statements and the generated module as Rust tokens | no |
//!
//! On any error [`expand`] returns the errors and a stub module ([`fallback`]).

pub mod chain;
pub mod diff;
pub mod dynamics;
pub mod emit;
pub mod expr;
pub mod fallback;
pub mod linalg;
pub mod model;
pub mod num;
pub mod render;
pub mod schedule;
pub mod syntax;

use proc_macro2::TokenStream;

/// Parses and validates a declaration.
pub fn parse(input: TokenStream) -> syn::Result<model::Model> {
    let decl: syntax::Decl = syn::parse2(input)?;
    model::validate(decl)
}

/// The whole pipeline: declaration tokens to the generated module, or compile errors.
pub fn expand(input: TokenStream) -> TokenStream {
    expand_with(input, emit::Options::default())
}

/// [`expand`] with the given [`emit::Options`].
pub fn expand_with(input: TokenStream, options: emit::Options) -> TokenStream {
    match parse(input.clone()) {
        Ok(model) => {
            let eq = dynamics::derive(&model);
            emit::generate(&model, &eq, options)
        }
        Err(e) => {
            let mut out = e.to_compile_error();
            out.extend(fallback::stub(input));
            out
        }
    }
}
