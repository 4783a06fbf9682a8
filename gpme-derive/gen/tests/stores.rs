//! Every output of a generated function is stored right after the statement that computes it,
//! not after all of them: stored at the end, the outputs computed early stayed live to the end,
//! and the compiler spilled them to the stack and loaded them back only to store them
//! (BENCHMARKS.md). Checked on the expansion of every robot in the model library.

mod common;

/// A statement variable of the generated code: `x12`, or a sine or cosine (`s2`, `c2`, `sx7`).
fn statement_variable(s: &str) -> bool {
    let digits = s.trim_start_matches(['x', 's', 'c']);
    let prefix = &s[..s.len() - digits.len()];
    !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()) && ["x", "s", "c", "sx", "cx"].contains(&prefix)
}

#[test]
fn each_output_is_stored_after_the_statement_that_computes_it() {
    for (name, decl) in common::declarations() {
        // Without the equations' text, whose lines read like assignments.
        let code = gpme_gen::expand_with(decl, gpme_gen::emit::Options { equations: false }).to_string();
        assert!(!code.contains("compile_error"), "{name} does not expand");
        // Statements end at `;` (or at a brace): the names the last `let` binds.
        let (mut last, mut checked) = (Vec::<String>::new(), 0);
        for stmt in code.split([';', '{', '}']) {
            let words: Vec<&str> = stmt.split_whitespace().collect();
            if words.first() == Some(&"let") {
                let names = words[1..].iter().take_while(|w| **w != "=" && **w != ":");
                last = names.map(|w| w.trim_matches(['(', ')', ',', '[', ']']).to_string()).collect();
                continue;
            }
            // `place = variable` with a place that is not a comparison or a compound assignment.
            let Some(eq) = words.iter().position(|w| *w == "=") else { continue };
            if eq + 2 == words.len() && statement_variable(words[eq + 1]) {
                let value = words[eq + 1];
                assert!(
                    last.iter().any(|n| n == value),
                    "{name}: `{}` stored after `let {}`",
                    stmt.trim(),
                    last.join(" ")
                );
                checked += 1;
            }
        }
        assert!(checked > 50, "{name}: only {checked} stores checked");
    }
}
