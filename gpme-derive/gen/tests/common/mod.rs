//! What the engine's tests share: the model library's declarations.

use proc_macro2::TokenStream;
use std::str::FromStr;

/// The tokens inside `gpme::gpme_model! { ... }` of each robot in the model library, by file
/// name, in file order.
pub fn declarations() -> Vec<(String, TokenStream)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/src/robots");
    let mut out = Vec::new();
    let mut files: Vec<_> = std::fs::read_dir(dir).expect("models/src/robots").flatten().map(|e| e.path()).collect();
    files.sort();
    for path in files {
        let src = std::fs::read_to_string(&path).expect("robot file");
        let Some(start) = src.find("gpme_model! {") else { continue };
        let body = &src[start + "gpme_model! {".len()..src.rfind('}').expect("closing brace")];
        let name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        out.push((name, TokenStream::from_str(body).expect("declaration tokens")));
    }
    assert_eq!(out.len(), 8, "expected the eight robots of models/src/robots");
    out
}

/// Every function of an expansion's text: its name and its text from one `fn` to the next.
// Each test file compiles this module for itself, and not every one reads functions.
#[allow(dead_code)]
pub fn functions(code: &str) -> impl Iterator<Item = (&str, &str)> {
    code.split(" fn ").skip(1).map(|f| (f.split(['(', '<', ' ']).next().unwrap_or_default(), f))
}
