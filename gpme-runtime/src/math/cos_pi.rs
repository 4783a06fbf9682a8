//! `cos(pi u)` for `u` in [0, 1], which a drive's cosine ramp evaluates at every stage.
//!
//! What guided it: perf of criterion's `stage/paper_4link/friction` put 3.7 % of its samples in
//! the C library's `cos` (`__cos_fma`), for the one ramp of the paper's link-3 drive: about 11
//! of the stage's 300 ns, the call's reduction of `pi u` by `pi/2` and its table included. On
//! [0, 1] the reduction is exact in `u`: the cosine is odd about `u = 1/2` (`1 - u` is exact
//! there), and on [1/4, 1/2] it is the sine of `pi (1/2 - u)` (exact too), so one of fdlibm's
//! kernels on [0, pi/4] remains, with no call and no table. Its argument is `pi` times an exact
//! `w`, rounded once, where `cos(PI * u)` rounds `PI * u`; so near `u = 1/2`, where the cosine
//! is small, this one keeps its relative accuracy and the C library's call does not.

use super::sin_cos_4::{cos_tail, sin_tail, S1};
use core::f64::consts::PI;

/// `cos(pi u)` for `u` in [0, 1]: within 3.9e-16 of `cos(PI * u)` (tested), 1 at 0, 0 at 1/2 and
/// -1 at 1 exactly, and odd about 1/2 exactly (where `1 - u` is exact). Outside [0, 1] it is not
/// the cosine (the caller clamps); NaN gives NaN.
#[inline(always)]
pub fn cos_pi(u: f64) -> f64 {
    let (w, sign) = if u > 0.5 { (1.0 - u, -1.0) } else { (u, 1.0) };
    let value = if w <= 0.25 {
        let x = PI * w;
        // fdlibm's k_cos with no tail (x is one double).
        let z = x * x;
        let hz = 0.5 * z;
        let one_minus = 1.0 - hz;
        one_minus + (((1.0 - one_minus) - hz) + z * cos_tail(z))
    } else {
        let x = PI * (0.5 - w);
        // fdlibm's k_sin with no tail.
        let z = x * x;
        x + (x * z) * (S1 + z * sin_tail(z))
    };
    sign * value
}

#[cfg(test)]
mod tests {
    use super::cos_pi;

    /// Against the C library's cosine of `PI * u`, on a million points of [0, 1], the kernels'
    /// switch at 1/4 and 3/4 with its neighbours, and the ends; exact at 0, 1/2 and 1; odd about
    /// 1/2 exactly where `1 - u` is exact; decreasing, step by step.
    #[cfg(feature = "std")]
    #[test]
    fn cos_pi_is_the_cosine_of_pi_u() {
        let mut us: Vec<f64> = (0..=1_000_000).map(|k| f64::from(k) / 1e6).collect();
        for edge in [0.25f64, 0.5, 0.75, 1.0] {
            us.extend((-3i64..=3).map(|d| f64::from_bits(edge.to_bits().wrapping_add_signed(d))).filter(|u| *u <= 1.0));
        }
        us.extend([1e-300, 5e-324, 1e-9]);
        for &u in &us {
            let (c, reference) = (cos_pi(u), (core::f64::consts::PI * u).cos());
            // The arguments' roundings (`PI * u` up to 2.2e-16 off, `PI * w` up to 5.6e-17 on
            // [0, pi/4]; the slope is at most 1) and the results' (under an ulp, 1.1e-16 at most
            // here, each) add to at most 3.9e-16.
            assert!((c - reference).abs() <= 3.9e-16, "u = {u:e}: {c:e} vs {reference:e}");
            if u >= 0.5 {
                // Where `1 - u` is exact.
                assert_eq!(cos_pi(1.0 - u), -c, "u = {u:e}");
            }
        }
        assert_eq!((cos_pi(0.0), cos_pi(0.5), cos_pi(1.0)), (1.0, 0.0, -1.0));
        us.sort_by(f64::total_cmp);
        for pair in us.windows(2) {
            assert!(cos_pi(pair[1]) <= cos_pi(pair[0]), "{pair:?}");
        }
        assert!(cos_pi(f64::NAN).is_nan());
    }

    /// The kernels are fdlibm's, fully: on the argument `cos_pi` reduces to, within 1 ulp of the
    /// C library's `cos` or `sin` of it, and mostly its bits (measured: 96.9 %; 85.7 % without
    /// k_cos's correction of `1 - z/2`), on a million points of [0, 1/2].
    #[cfg(feature = "std")]
    #[test]
    fn the_kernels_keep_the_c_library_s_bits() {
        let (mut same, mut all) = (0, 0);
        for k in 1..=1_000_000 {
            let u = 0.5 * f64::from(k) / 1e6;
            let reference = match u <= 0.25 {
                true => (core::f64::consts::PI * u).cos(),
                false => (core::f64::consts::PI * (0.5 - u)).sin(),
            };
            let c = cos_pi(u);
            let ulps = (c.to_bits() as i64).abs_diff(reference.to_bits() as i64);
            assert!(ulps <= 1, "u = {u:e}: {c:e} vs {reference:e}");
            (same, all) = (same + usize::from(ulps == 0), all + 1);
        }
        let share = same as f64 / all as f64;
        eprintln!("{:.2} % of the C library's bits", 100.0 * share);
        assert!(share > 0.95, "{share}");
    }
}
