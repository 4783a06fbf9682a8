//! Four joint angles' sines and cosines at once, within 1 ulp of the C library as `sin_cos` is.
//!
//! What guided it: perf of criterion's `terms/paper_4link/generated` put 47 % of the samples in
//! libm's `sincos` and `rem_pio2`, three calls of about 100 instructions each. Joint angles are
//! small, where libm reduces by `n pi/2` (`n` up to 4) in one round and evaluates fdlibm's
//! polynomials; those steps are the same for every angle, so here they run lane by lane over
//! four, which the compiler vectorises (one register in the generated functions' AVX2 copies,
//! two in the baseline's), with the quadrant chosen by selects. The polynomials are evaluated
//! in Estrin's order rather than Horner's, which shortens a lane's dependent chain: a run's
//! stages wait on it, and with libm's order (and libm's bits) the runs were slower
//! (BENCHMARKS.md). Where one round is not enough (an angle near a nonzero multiple of pi/2,
//! where it cancels, above 9 pi/4, or not finite) the lane is libm's call, out of line.
//!
//! The four angles are read from the coordinates in place: an array built from scalars went
//! through the stack, and its load waited on the stores (in a scratch benchmark of three
//! angles, 38 ns against 20, where libm's three calls took 26).

/// libm's `rem_pio2`: pi/2 to 85 bits in two parts (its constants' bits).
const PIO2_1: f64 = f64::from_bits(0x3ff921fb_54400000);
const PIO2_1T: f64 = f64::from_bits(0x3dd0b461_1a626331);
/// libm's `k_sin` and `k_cos` (fdlibm's).
pub(super) const S1: f64 = f64::from_bits(0xbfc55555_55555549);
const S2: f64 = f64::from_bits(0x3f811111_1110f8a6);
const S3: f64 = f64::from_bits(0xbf2a01a0_19c161d5);
const S4: f64 = f64::from_bits(0x3ec71de3_57b1fe7d);
const S5: f64 = f64::from_bits(0xbe5ae5e6_8a2b9ceb);
const S6: f64 = f64::from_bits(0x3de5d93a_5acfd57c);
const C1: f64 = f64::from_bits(0x3fa55555_5555554c);
const C2: f64 = f64::from_bits(0xbf56c16c_16c15177);
const C3: f64 = f64::from_bits(0x3efa01a0_19cb1590);
const C4: f64 = f64::from_bits(0xbe927e4f_809c52ad);
const C5: f64 = f64::from_bits(0x3e21ee9e_bdb4b1c4);
const C6: f64 = f64::from_bits(0xbda8fae9_be8838d4);

/// The least `|x|` whose high word (libm's thresholds are on it) is above `w`.
const fn above(w: u64) -> f64 {
    f64::from_bits((w + 1) << 32)
}

/// `sin_cos` of `q[start..start + 4]` for the lanes that are `used` (the other lanes' values
/// are unspecified). Where the window does not fit in `q`, each used lane is libm's call, and
/// one past the end is `(0, 1)`. `start` and `used` are the generated code's constants.
#[inline(always)]
pub fn sin_cos_4<const N: usize>(q: &[f64; N], start: usize, used: [bool; 4]) -> ([f64; 4], [f64; 4]) {
    let tail = q.get(start..).unwrap_or_default();
    match tail.first_chunk::<4>() {
        Some(x) => lanes(x, used),
        None => {
            let (mut s, mut c) = ([0.0; 4], [1.0; 4]);
            for i in 0..4 {
                if let (true, Some(&x)) = (used[i], tail.get(i)) {
                    (s[i], c[i]) = libm::sincos(x);
                }
            }
            (s, c)
        }
    }
}

/// The four lanes, for `|x| <= 9 pi/4`: `x - n pi/2` in one round as libm's `rem_pio2` reduces
/// there (`n` from its thresholds), and fdlibm's polynomials evaluated in Estrin's order, so
/// that a lane's dependent chain is shorter than one call's (a run waits on it, BENCHMARKS.md).
#[inline(always)]
fn lanes(x: &[f64; 4], used: [bool; 4]) -> ([f64; 4], [f64; 4]) {
    let x = *x;
    let (mut s, mut c) = ([0.0; 4], [0.0; 4]);
    let mut other = false;
    let one = |b: bool| if b { 1.0 } else { 0.0 };
    for i in 0..4 {
        let a = x[i].abs();
        // sin(-x) = -sin(x) and cos(-x) = cos(x): the lane works on |x|.
        let m = [a >= above(0x3fe921fb), a >= above(0x4002d97c), a >= above(0x400f6a7a), a >= above(0x4015fdbc)];
        let n = (one(m[0]) + one(m[1])) + (one(m[2]) + one(m[3]));
        let r = a - n * PIO2_1;
        let w = n * PIO2_1T;
        let y0 = r - w;
        let y1 = (r - y0) - w;
        // pi/2 to 85 bits leaves y0 off by under 2^-82 (n <= 4); where |y0| >= 2^-14 that is
        // 2^-68 of it, far inside an ulp. Nearer a multiple of pi/2 (where libm goes on to a
        // second round), past 9 pi/4, or not finite (NaN fails `a < ...`): libm's call.
        let inside = a < above(0x401c463b);
        other |= used[i] & (!inside | (m[0] & (y0.abs() < 1.0 / 16384.0)));
        let z = y0 * y0;
        let v = z * y0;
        let rs = sin_tail(z);
        let sin = y0 + ((v * S1 + y1) + ((v * z) * rs - (0.5 * z) * y1));
        let rc = cos_tail(z);
        let hz = 0.5 * z;
        let w = 1.0 - hz;
        let cos = w + (((1.0 - w) - hz) + (z * rc - y0 * y1));
        // The quadrant n mod 4: (s, c), (c, -s), (-s, -c), (-c, s).
        let odd = m[0] ^ m[1] ^ m[2] ^ m[3];
        let (sq, cq) = if odd { (cos, sin) } else { (sin, cos) };
        let sin_negative = m[1] & !m[3];
        let cos_negative = m[0] & !m[2];
        let sign = 1.0f64.copysign(x[i]);
        s[i] = sq * if sin_negative { -sign } else { sign };
        c[i] = if cos_negative { -cq } else { cq };
    }
    if other {
        return libm_lanes(x, used, s, c);
    }
    (s, c)
}

/// k_sin's polynomial past its `S1` term, in `z = x^2`, in Estrin's order (see [`lanes`]);
/// [`super::cos_pi`] evaluates it too.
#[inline(always)]
pub(super) fn sin_tail(z: f64) -> f64 {
    let zz = z * z;
    (S2 + z * S3) + zz * (S4 + z * S5) + (zz * zz) * S6
}

/// k_cos's polynomial `r` (`cos x = 1 - z/2 + z r`), in Estrin's order.
#[inline(always)]
pub(super) fn cos_tail(z: f64) -> f64 {
    let zz = z * z;
    z * (C1 + z * C2) + (zz * z) * (C3 + z * C4) + (zz * zz * z) * (C5 + z * C6)
}

/// The lanes one round does not reduce accurately enough: libm's call for each used one.
#[cold]
#[inline(never)]
fn libm_lanes(x: [f64; 4], used: [bool; 4], mut s: [f64; 4], mut c: [f64; 4]) -> ([f64; 4], [f64; 4]) {
    for i in 0..4 {
        if used[i] {
            (s[i], c[i]) = libm::sincos(x[i]);
        }
    }
    (s, c)
}

#[cfg(test)]
mod tests {
    use super::sin_cos_4;

    /// Within 1 ulp of the C library in every used lane, as `sin_cos` is, and mostly libm's
    /// bits: on 4 million random angles in [-8, 8] (past the lanes' range, so the calls out of
    /// line are checked too), tiny ones, libm's thresholds with their neighbours, multiples of
    /// pi/2 and their neighbours (where one round cancels), both zeros, infinities and NaN; in
    /// windows at every offset of a longer array, with each lane unused in turn. An angle and
    /// its negative give the same cosine and opposite sines, bit for bit.
    #[cfg(feature = "std")]
    #[test]
    fn every_lane_is_within_one_ulp_of_the_c_library() {
        let mut seed = 0x2545f4914f6cdd1du64;
        let mut uniform = move |lo: f64, hi: f64| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            lo + (hi - lo) * ((seed >> 11) as f64 / (1u64 << 53) as f64)
        };
        let mut xs: Vec<f64> = vec![0.0, -0.0, 1e-300, -5e-324, 1e-9, f64::NAN, f64::INFINITY, -f64::INFINITY, 1e6];
        for w in [0x3e46a09eu64, 0x3fe921fb, 0x4002d97c, 0x400f6a7a, 0x4015fdbc, 0x401c463b] {
            for d in -3i64..=3 {
                let x = f64::from_bits(((w + 1) << 32).wrapping_add_signed(d));
                xs.extend([x, -x]);
            }
        }
        for k in -6i64..=6 {
            let t = k as f64 * core::f64::consts::FRAC_PI_2;
            xs.extend((-2000i64..=2000).map(|d| f64::from_bits(t.to_bits().wrapping_add_signed(d * d * d))));
        }
        xs.extend((0..4_000_000).map(|_| uniform(-8.0, 8.0)));
        xs.extend((0..100_000).map(|_| uniform(-1e-6, 1e-6)));
        let ulps = |a: f64, b: f64| (a.to_bits() as i64).abs_diff(b.to_bits() as i64);
        let (mut lanes, mut libm_bits) = (0usize, 0usize);
        for (k, window) in xs.windows(6).enumerate().step_by(4) {
            let window: &[f64; 6] = window.try_into().unwrap();
            let (start, unused) = (k % 3, k / 4 % 5);
            let used: [bool; 4] = core::array::from_fn(|i| i != unused);
            let (s, c) = sin_cos_4(window, start, used);
            let (ns, nc) = sin_cos_4(&window.map(|x| -x), start, used);
            for i in (0..4).filter(|&i| used[i]) {
                let x = window[start + i];
                let (es, ec) = x.sin_cos();
                if x.is_finite() {
                    assert!(s[i] == es || ulps(s[i], es) <= 1, "sin {x:e} ({:#x}): {} vs {es}", x.to_bits(), s[i]);
                    assert!(c[i] == ec || ulps(c[i], ec) <= 1, "cos {x:e} ({:#x}): {} vs {ec}", x.to_bits(), c[i]);
                    assert!(ns[i].to_bits() == (-s[i]).to_bits() && nc[i].to_bits() == c[i].to_bits(), "{x:e}");
                } else {
                    assert!(s[i].is_nan() && c[i].is_nan(), "{x:e}: {} {}", s[i], c[i]);
                }
                let (ls, lc) = libm::sincos(x);
                lanes += 1;
                libm_bits += usize::from(ls.to_bits() == s[i].to_bits() && lc.to_bits() == c[i].to_bits());
            }
        }
        // Estrin's order rounds differently from libm's Horner's now and then.
        assert!(libm_bits as f64 > 0.98 * lanes as f64, "{libm_bits} of {lanes}");
    }

    /// A window past the end of the coordinates is computed lane by lane, for the lanes inside.
    #[test]
    fn a_window_past_the_end_is_computed_lane_by_lane() {
        let q = [0.3, -1.2];
        let (s, c) = sin_cos_4(&q, 0, [true, true, false, false]);
        for i in 0..2 {
            assert_eq!((s[i], c[i]), libm::sincos(q[i]));
        }
        // Lanes past the end have no angle: the sine and cosine of 0.
        let (s1, c1) = libm::sincos(q[1]);
        assert_eq!(sin_cos_4(&q, 1, [true; 4]), ([s1, 0.0, 0.0, 0.0], [c1, 1.0, 1.0, 1.0]));
        assert_eq!(sin_cos_4(&q, usize::MAX, [true; 4]), ([0.0; 4], [1.0; 4]));
    }
}
