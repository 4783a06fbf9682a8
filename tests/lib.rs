//! Helpers shared by the integration tests: the project's seeded generator and tolerant
//! comparison.

pub use gpme_cli::rng::Rng;

/// Largest absolute difference between `a` and `b`, relative to the largest entry of either.
///
/// The scale is at least 1e-3 so that two round-off residues of an exact zero (1e-16 against
/// 0, say) do not count as a relative difference of order one. A NaN or an infinity on either
/// side is an infinite difference.
pub fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "length mismatch");
    // `f64::max` passes over a NaN: without this, a NaN would compare equal to anything.
    if a.iter().chain(b).any(|x| !x.is_finite()) {
        return f64::INFINITY;
    }
    let scale = a.iter().chain(b).fold(0.0f64, |m, x| m.max(x.abs())).max(1e-3);
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
}

/// Path of a file in the repository's `models/data`.
pub fn data_file(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/data").join(name)
}
