//! The `gpme_model!` procedural macro. All the work happens in `gpme-gen`; this crate only
//! forwards tokens. See the `gpme` crate for the declaration syntax.

/// Declares a manipulator and generates its reference dynamics. See the `gpme` crate docs.
#[proc_macro]
pub fn gpme_model(input: proc_macro::TokenStream) -> proc_macro::TokenStream {
    let options = gpme_gen::emit::Options { equations: cfg!(feature = "equations") };
    gpme_gen::expand_with(input.into(), options).into()
}
