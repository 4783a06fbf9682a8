//! Joint angles that share a window of four coordinates go through one `sin_cos_4` call (four
//! lanes for about one call's cost: BENCHMARKS.md), the rest through `sin_cos`. Checked on the
//! expansion of every robot in the model library.

mod common;

use common::functions;

#[test]
fn joint_angles_in_one_window_are_one_call() {
    for (name, decl) in common::declarations() {
        let code = gpme_gen::expand_with(decl, gpme_gen::emit::Options { equations: false }).to_string();
        let windows = code.matches(":: sin_cos_4 (").count();
        let single = code.matches(":: sin_cos (").count();
        // psi1, psi2 and psi3 are q[0..3]; z4, the fourth lane, is prismatic.
        if name == "paper_4link" {
            let call = "let ([s1 , s2 , s3 , _] , [c1 , c2 , c3 , _]) = :: gpme :: runtime :: math :: sin_cos_4 (q , 0usize , [true , true , true , false]) ;";
            for f in ["terms", "projected_terms_and_normal_force_map"] {
                // The body both copies run (the dispatcher computes nothing).
                let bodies: Vec<&str> =
                    functions(&code).filter(|(g, b)| *g == f && b.contains("sin_cos")).map(|(_, b)| b).collect();
                assert!(!bodies.is_empty(), "{name}::{f}");
                for body in bodies {
                    assert!(body.contains(call) && !body.contains(":: sin_cos ("), "{name}::{f}: {body}");
                }
            }
        }
        if name.starts_with("planar_2r") {
            // Two coordinates: no window.
            assert_eq!(windows, 0, "{name}");
        } else {
            assert!(windows > single, "{name}: {windows} windows, {single} single calls");
        }
    }
}
