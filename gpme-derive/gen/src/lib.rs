//! The engine behind `gpme_model!`, as an ordinary library so that tests, benchmarks and tools
//! can reach it (the `pest_derive` / `pest_generator` split).
//!
//! The stages, each its own module and testable alone:
//!
//! | stage | module | job |
//! |---|---|---|
//! | syntax | [`syntax`] | `impl Parse` for the declaration |
//! | model | [`model`] | resolve names, check physics; the only stage that fails |
//! | chain | [`chain`] | D-H rows to constant transforms around pure joint motions |
//! | expressions | [`dynamics`] over [`expr`] and [`diff`] | M, h, g, A, b, points, energies, wrenches |
//! | emit | [`emit`], [`codegen`] | schedule, straight-line Rust, text, LaTeX, op counts |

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
    match parse(input.clone()) {
        Ok(model) => {
            let eq = dynamics::derive(&model);
            emit::generate(&model, &eq)
        }
        Err(e) => {
            let mut out = e.to_compile_error();
            out.extend(fallback::stub(input));
            out
        }
    }
}
