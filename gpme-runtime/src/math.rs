//! Float functions for generated code: `std` when it is there, `libm` under `no_std`; `sin_cos`,
//! which every joint angle goes through, from `libm` in both (see [`sin_cos`]), and
//! [`sin_cos_4`] for the angles of up to four coordinates in a row.
//!
//! Generated code calls these by absolute path so that one expansion works in both settings.

#[cfg(feature = "std")]
mod imp {
    #[inline(always)]
    pub fn sin(x: f64) -> f64 {
        x.sin()
    }
    #[inline(always)]
    pub fn cos(x: f64) -> f64 {
        x.cos()
    }
    #[inline(always)]
    pub fn tan(x: f64) -> f64 {
        x.tan()
    }
    #[inline(always)]
    pub fn sqrt(x: f64) -> f64 {
        x.sqrt()
    }
    #[inline(always)]
    pub fn exp(x: f64) -> f64 {
        x.exp()
    }
    #[inline(always)]
    pub fn ln(x: f64) -> f64 {
        x.ln()
    }
}

#[cfg(not(feature = "std"))]
mod imp {
    #[inline(always)]
    pub fn sin(x: f64) -> f64 {
        libm::sin(x)
    }
    #[inline(always)]
    pub fn cos(x: f64) -> f64 {
        libm::cos(x)
    }
    #[inline(always)]
    pub fn tan(x: f64) -> f64 {
        libm::tan(x)
    }
    #[inline(always)]
    pub fn sqrt(x: f64) -> f64 {
        libm::sqrt(x)
    }
    #[inline(always)]
    pub fn exp(x: f64) -> f64 {
        libm::exp(x)
    }
    #[inline(always)]
    pub fn ln(x: f64) -> f64 {
        libm::log(x)
    }
}

pub use imp::*;

mod cos_pi;
mod sin_cos_4;
pub use cos_pi::cos_pi;
pub use sin_cos_4::sin_cos_4;

/// Both at once, for every joint angle of the generated code: libm's (fdlibm's reduction and
/// kernels) in both builds rather than the C library's under `std`: within 1 ulp of it
/// (tested), faster (BENCHMARKS.md), and the `no_std` build computes the same values.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

#[cfg(all(test, feature = "std"))]
mod tests {
    /// Units in the last place between two finite values of one sign.
    fn ulps(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64).abs_diff(b.to_bits() as i64)
    }

    #[test]
    fn sin_cos_is_within_one_ulp_of_the_c_library() {
        let near_multiples = (-400i64..400).filter(|&k| k != 0).flat_map(|k| {
            let t = k as f64 * core::f64::consts::FRAC_PI_2;
            (-2i64..=2).map(move |d| f64::from_bits((t.to_bits() as i64 + d) as u64))
        });
        let spread = (0..200_000).map(|i| -60.0 + 120.0 * (i as f64 + 0.5) / 200_000.0);
        for x in spread.chain(near_multiples).chain([0.0, -0.0, 1e-300, 1e6, -3e7]) {
            let ((s, c), (es, ec)) = (super::sin_cos(x), x.sin_cos());
            assert!(s == es || ulps(s, es) <= 1, "sin {x:e}: {s:e} vs {es:e}");
            assert!(c == ec || ulps(c, ec) <= 1, "cos {x:e}: {c:e} vs {ec:e}");
        }
    }
}
