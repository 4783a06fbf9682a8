//! A stage with friction reads the joint forces across the joint axes only (their norms are the
//! normal forces of eq. 8), so the generated functions it calls store those two rows of every
//! joint's force map and not the axial one, which would be computed for no reader (the paper
//! arm's friction stage 302 -> 297 ns: BENCHMARKS.md). Checked on the expansion of every robot in
//! the model library.

mod common;

use common::functions;

#[test]
fn a_stage_with_friction_gets_the_forces_across_the_joint_axes_only() {
    for (name, decl) in common::declarations() {
        let code = gpme_gen::expand_with(decl, gpme_gen::emit::Options { equations: false }).to_string();
        let n =
            code.split("const N : usize = ").nth(1).and_then(|r| r.split("usize").next()).and_then(|d| d.parse().ok());
        let n: usize = n.unwrap_or_else(|| panic!("{name}: no `const N`"));
        for f in ["terms_and_normal_force_map", "projected_terms_and_normal_force_map"] {
            // The body that computes (not the dispatcher, the AVX2 copy or the trait's method,
            // which call it): one for the terms' union, one for the projection's where the model
            // projects (it then implements the trait's method; the paper arm does).
            let bodies: Vec<&str> =
                functions(&code).filter(|(g, b)| *g == f && b.contains("map . f1 [")).map(|(_, b)| b).collect();
            let projects = code.contains("fn projected_terms_and_normal_force_map (& self");
            let expected = f == "terms_and_normal_force_map" || projects;
            assert!(name != "paper_4link" || projects, "the paper arm projects");
            assert_eq!(bodies.len(), usize::from(expected), "{name}::{f}: {} bodies", bodies.len());
            for body in bodies {
                for (field, per_row) in [("f0", 1), ("f1", n)] {
                    let stores = |row: usize| -> usize {
                        (0..n).map(|i| body.matches(&format!("map . {field} [{i}usize] [{row}usize]")).count()).sum()
                    };
                    // Each entry stored once: x and y of every joint, nothing of z.
                    assert_eq!(stores(0), n * per_row, "{name}::{f}: {field} x");
                    assert_eq!(stores(1), n * per_row, "{name}::{f}: {field} y");
                    assert_eq!(stores(2), 0, "{name}::{f}: {field} z");
                }
            }
        }
    }
}
