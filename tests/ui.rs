//! Malformed declarations are compile errors at the offending span, saying what to write.
//! Expected messages are checked in next to each case in `tests/ui/`.

#[test]
fn ui() {
    let t = trybuild::TestCases::new();
    t.compile_fail("ui/*.rs");
}
