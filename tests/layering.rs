//! The module layering ARCHITECTURE.md promises, read from the sources: each module of the
//! runtime uses only modules further down its table (so there is no import cycle), and no stage
//! of the generator after the model stage sees the syntax tree.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Every `.rs` file under `dir`, with its text.
fn sources(dir: &Path) -> Vec<(PathBuf, String)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                let text = std::fs::read_to_string(&p).unwrap();
                out.push((p, text));
            }
        }
    }
    out.sort();
    out
}

/// The first path segment of every `crate::` reference in code (not in comments).
fn crate_refs(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    // Comments out, statements on one line: a `use crate::{` may continue on the next lines.
    let code: String = text.lines().map(|l| l.split("//").next().unwrap_or("")).collect::<Vec<_>>().join(" ");
    {
        let mut rest = code.as_str();
        while let Some(i) = rest.find("crate::") {
            rest = &rest[i + "crate::".len()..];
            if let Some(list) = rest.strip_prefix('{') {
                // `crate::{a::b, C, d::{e, f}}`: the first segment of each top-level item.
                let (mut depth, mut item) = (0, String::new());
                for c in list.chars() {
                    match c {
                        '{' => depth += 1,
                        '}' if depth == 0 => break,
                        '}' => depth -= 1,
                        ',' if depth == 0 => {
                            out.push(item.split("::").next().unwrap().trim().to_string());
                            item.clear();
                            continue;
                        }
                        _ => {}
                    }
                    item.push(c);
                }
                out.push(item.split("::").next().unwrap().trim().to_string());
            } else {
                out.push(rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect());
            }
        }
    }
    out.retain(|s| !s.is_empty());
    out
}

/// The module a file belongs to: its first path component under `src`.
fn module_of(src: &Path, file: &Path) -> String {
    let rel = file.strip_prefix(src).unwrap();
    let first = rel.components().next().unwrap().as_os_str().to_string_lossy().into_owned();
    first.trim_end_matches(".rs").to_string()
}

/// Names re-exported at the crate root, to the module they come from (`pub use model::{Model}`).
fn root_exports(lib: &str) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    let flat = lib.replace('\n', " ");
    for stmt in flat.split(';') {
        let Some(rest) = stmt.trim().strip_prefix("pub use ") else { continue };
        let Some((module, names)) = rest.split_once("::") else { continue };
        let names = names.trim().trim_start_matches('{').trim_end_matches('}');
        for n in names.split(',') {
            let n = n.trim();
            if !n.is_empty() {
                out.insert(n.to_string(), module.trim().to_string());
            }
        }
    }
    out
}

/// Modules that `layers` (top first) puts at or above the module using them.
fn upward_uses(src: &Path, layers: &[&[&str]]) -> Vec<String> {
    let level = |m: &str| layers.iter().position(|l| l.contains(&m));
    let exports = root_exports(&std::fs::read_to_string(src.join("lib.rs")).unwrap());
    let mut wrong = Vec::new();
    for (file, text) in sources(src) {
        let module = module_of(src, &file);
        if module == "lib" {
            continue;
        }
        let Some(mine) = level(&module) else {
            wrong.push(format!("{}: module `{module}` is in no layer of the table", file.display()));
            continue;
        };
        for r in crate_refs(&text) {
            let target = exports.get(&r).cloned().unwrap_or(r.clone());
            match level(&target) {
                Some(l) if target == module || l > mine => {}
                Some(_) => wrong.push(format!("{}: `{module}` uses `crate::{r}` (module `{target}`)", file.display())),
                None => wrong.push(format!("{}: `crate::{r}` is no module of the table", file.display())),
            }
        }
    }
    wrong
}

#[test]
fn runtime_modules_use_only_modules_further_down() {
    // The table in gpme-runtime/src/lib.rs, top first.
    let layers: &[&[&str]] = &[
        &["control"],
        &["eval"],
        &["numeric"],
        &["simulate"],
        &["record"],
        &["state"],
        &["gpme"],
        &["drive", "lugre"],
        &["model"],
        &["time_law"],
        &["linalg"],
        &["math", "cpu"],
    ];
    let wrong = upward_uses(&root().join("gpme-runtime/src"), layers);
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn the_reference_parser_sees_every_kind_of_use() {
    let text = "use crate::{a::b, C, d::{e, f}};\n// crate::comment\nlet x = crate::math::sqrt(2.0);\nuse crate::{\n    g::h,\n    I,\n};";
    assert_eq!(crate_refs(text), ["a", "C", "d", "math", "g", "I"]);
}

#[test]
fn no_generator_stage_after_the_model_sees_the_syntax_tree() {
    let src = root().join("gpme-derive/gen/src");
    let mut wrong = Vec::new();
    for (file, text) in sources(&src) {
        let module = module_of(&src, &file);
        // The parser, the model stage that resolves it, and the stub emitted on errors.
        if ["lib", "syntax", "model", "fallback"].contains(&module.as_str()) {
            continue;
        }
        if crate_refs(&text).iter().any(|r| r == "syntax") {
            wrong.push(format!("{}: `{module}` uses `crate::syntax`", file.display()));
        }
        // Spans and identifiers are all a later stage keeps of what was written.
        for line in text.lines().filter(|l| !l.trim_start().starts_with("//")) {
            if line.contains("syn::") && !line.contains("syn::Ident") && !line.contains("syn::Span") {
                wrong.push(format!("{}: `{module}` uses syn: {}", file.display(), line.trim()));
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
