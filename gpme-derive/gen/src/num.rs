//! Exact constants: rationals while they fit in `i64`, floats when they no longer do.
//!
//! Literals in a declaration are decimal, so `0.4318` is the rational 4318/10000 and D-H angles
//! that are multiples of 90 degrees give sines and cosines that are exactly 0, 1 or -1. Only when a
//! product overflows (or a transcendental function of a constant is taken) does a constant become
//! a float; a float that happens to be an integer is turned back into a rational so that `2.0`
//! and `2` are one node.

use std::cmp::Ordering;
use std::hash::{Hash, Hasher};

/// A constant of the expression arena.
#[derive(Clone, Copy, Debug)]
pub enum Num {
    /// `num / den` in lowest terms, `den > 0`.
    Rat(i64, i64),
    /// A finite float that is not an integer of at most 2^53.
    Float(f64),
}

fn gcd(mut a: i128, mut b: i128) -> i128 {
    a = a.abs();
    b = b.abs();
    while b != 0 {
        let r = a % b;
        a = b;
        b = r;
    }
    a
}

// `add`/`mul`/`neg` are inherent on purpose: exact arithmetic with a float fallback is not the
// total, overflow-free operation the `std::ops` traits promise.
#[allow(clippy::should_implement_trait)]
impl Num {
    pub const ZERO: Num = Num::Rat(0, 1);
    pub const ONE: Num = Num::Rat(1, 1);
    pub const MINUS_ONE: Num = Num::Rat(-1, 1);

    pub fn int(n: i64) -> Num {
        Num::Rat(n, 1)
    }

    /// A rational from a wide numerator and denominator, falling back to a float on overflow.
    pub fn rat(num: i128, den: i128) -> Num {
        assert!(den != 0, "rational with zero denominator");
        let g = gcd(num, den).max(1);
        let (mut n, mut d) = (num / g, den / g);
        if d < 0 {
            n = -n;
            d = -d;
        }
        match (i64::try_from(n), i64::try_from(d)) {
            (Ok(n), Ok(d)) => Num::Rat(n, d),
            _ => Num::float(n as f64 / d as f64),
        }
    }

    /// A float, canonicalised: `-0.0` becomes `0`, integers become rationals.
    pub fn float(x: f64) -> Num {
        assert!(x.is_finite(), "non-finite constant {x}");
        if x.fract() == 0.0 && x.abs() < 9.007_199_254_740_992e15 {
            Num::Rat(x as i64, 1)
        } else {
            Num::Float(x)
        }
    }

    /// Parses a decimal literal such as `0.4318`, `12`, `1e-3` or `2.5E2` exactly when it can.
    pub fn parse_decimal(text: &str) -> Option<Num> {
        let text = text.replace('_', "");
        let (mantissa, exp) = match text.find(['e', 'E']) {
            Some(i) => (&text[..i], text[i + 1..].parse::<i32>().ok()?),
            None => (&text[..], 0),
        };
        let (int_part, frac_part) = match mantissa.find('.') {
            Some(i) => (&mantissa[..i], &mantissa[i + 1..]),
            None => (mantissa, ""),
        };
        let digits = format!("{int_part}{frac_part}");
        if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
            return None;
        }
        let scale = exp - frac_part.len() as i32;
        let exact = digits.trim_start_matches('0');
        if exact.len() <= 18 && scale.abs() <= 18 {
            let n: i128 = if exact.is_empty() { 0 } else { exact.parse().ok()? };
            let p = 10i128.pow(scale.unsigned_abs());
            return Some(if scale >= 0 { Num::rat(n * p, 1) } else { Num::rat(n, p) });
        }
        text.parse::<f64>().ok().filter(|x| x.is_finite()).map(Num::float)
    }

    pub fn to_f64(self) -> f64 {
        match self {
            Num::Rat(n, d) => n as f64 / d as f64,
            Num::Float(x) => x,
        }
    }

    pub fn is_zero(self) -> bool {
        matches!(self, Num::Rat(0, _))
    }

    pub fn is_one(self) -> bool {
        matches!(self, Num::Rat(1, 1))
    }

    pub fn is_negative(self) -> bool {
        self.to_f64() < 0.0
    }

    pub fn add(self, o: Num) -> Num {
        match (self, o) {
            (Num::Rat(a, b), Num::Rat(c, d)) => {
                Num::rat(a as i128 * d as i128 + c as i128 * b as i128, b as i128 * d as i128)
            }
            _ => Num::float(self.to_f64() + o.to_f64()),
        }
    }

    pub fn mul(self, o: Num) -> Num {
        match (self, o) {
            (Num::Rat(a, b), Num::Rat(c, d)) => Num::rat(a as i128 * c as i128, b as i128 * d as i128),
            _ => Num::float(self.to_f64() * o.to_f64()),
        }
    }

    pub fn neg(self) -> Num {
        self.mul(Num::MINUS_ONE)
    }

    /// `self^k`; `None` for `0^k` with `k < 0`.
    pub fn powi(self, k: i32) -> Option<Num> {
        if self.is_zero() && k < 0 {
            return None;
        }
        let base = if k < 0 { self.recip()? } else { self };
        let mut acc = Num::ONE;
        for _ in 0..k.unsigned_abs() {
            acc = acc.mul(base);
        }
        Some(acc)
    }

    pub fn recip(self) -> Option<Num> {
        match self {
            Num::Rat(0, _) => None,
            Num::Rat(n, d) => Some(Num::rat(d as i128, n as i128)),
            Num::Float(x) => Some(Num::float(1.0 / x)),
        }
    }

    /// The exact square root of a rational square, or the float root.
    pub fn sqrt(self) -> Option<Num> {
        if self.is_negative() {
            return None;
        }
        if let Num::Rat(n, d) = self {
            let (rn, rd) = ((n as f64).sqrt().round() as i64, (d as f64).sqrt().round() as i64);
            if rn.checked_mul(rn) == Some(n) && rd.checked_mul(rd) == Some(d) {
                return Some(Num::Rat(rn, rd));
            }
        }
        Some(Num::float(self.to_f64().sqrt()))
    }

    fn key(self) -> (u8, i64, i64) {
        match self {
            Num::Rat(n, d) => (0, n, d),
            Num::Float(x) => (1, x.to_bits() as i64, 0),
        }
    }
}

impl PartialEq for Num {
    fn eq(&self, o: &Num) -> bool {
        self.key() == o.key()
    }
}
impl Eq for Num {}
impl Hash for Num {
    fn hash<H: Hasher>(&self, h: &mut H) {
        self.key().hash(h)
    }
}
impl PartialOrd for Num {
    fn partial_cmp(&self, o: &Num) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Num {
    fn cmp(&self, o: &Num) -> Ordering {
        self.key().cmp(&o.key())
    }
}

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Num::Rat(n, 1) => write!(f, "{n}"),
            Num::Rat(n, d) => write!(f, "{n}/{d}"),
            Num::Float(x) => write!(f, "{x:?}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_are_exact() {
        assert_eq!(Num::parse_decimal("0.4318"), Some(Num::Rat(2159, 5000)));
        assert_eq!(Num::parse_decimal("1e-3"), Some(Num::Rat(1, 1000)));
        assert_eq!(Num::parse_decimal("2.5E2"), Some(Num::Rat(250, 1)));
        assert_eq!(Num::parse_decimal("-1"), None);
        assert_eq!(Num::float(-0.0), Num::ZERO);
        assert_eq!(Num::float(2.0), Num::int(2));
    }

    #[test]
    fn overflow_falls_back_to_float() {
        let x = Num::parse_decimal("1.5811388300841898").unwrap();
        let y = x.mul(x).mul(x);
        assert!(matches!(y, Num::Float(_)));
        assert!((y.to_f64() - 1.5811388300841898f64.powi(3)).abs() < 1e-15);
    }

    #[test]
    fn exact_roots() {
        assert_eq!(Num::Rat(9, 4).sqrt(), Some(Num::Rat(3, 2)));
        assert_eq!(Num::Rat(-1, 1).sqrt(), None);
    }
}
