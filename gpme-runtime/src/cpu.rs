//! What the processor running this offers, for generated code that is compiled twice (for the
//! x86-64 baseline and for AVX2) and picks its copy at each call.

/// Whether the processor has AVX2. Under `std`, the standard library's detection (run once and
/// cached, so a call is a load and a test); without `std`, or on another architecture, `false`:
/// the baseline copy runs.
#[inline(always)]
pub fn avx2() -> bool {
    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    {
        std::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(all(feature = "std", target_arch = "x86_64")))]
    {
        false
    }
}
