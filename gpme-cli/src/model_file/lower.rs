//! Task patterns as equation text: the patterns' geometry (`gpme::runtime::pattern`, written
//! once over any scalar) evaluated over a scalar that writes expressions, so that a pattern
//! entry becomes equations that the numeric path parses like the file's own.

use gpme::runtime::pattern::Scalar;

/// An expression as text. Numbers (literals and the file's constants) are folded as they meet,
/// so only the point coordinates and `s` remain as names; `finite` is false once a folded
/// number is not finite (a zero direction normalised), which makes the pattern degenerate.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Text {
    pub text: String,
    pub value: Option<f64>,
    pub finite: bool,
}

impl Text {
    /// A variable of the constraints: `x_E`, `s`.
    pub fn var(name: &str) -> Text {
        Text { text: name.to_string(), value: None, finite: true }
    }

    fn unary(&self, f: impl Fn(f64) -> f64, name: &str) -> Text {
        match self.value {
            Some(x) => Text::num(f(x)),
            None => Text { text: format!("{name}({})", self.text), value: None, finite: self.finite },
        }
    }

    fn binary(&self, o: &Text, f: impl Fn(f64, f64) -> f64, op: char) -> Text {
        match (self.value, o.value) {
            (Some(a), Some(b)) => Text::num(f(a, b)),
            _ => {
                Text { text: format!("({} {op} {})", self.text, o.text), value: None, finite: self.finite && o.finite }
            }
        }
    }
}

impl Scalar for Text {
    fn num(x: f64) -> Text {
        // `{:?}` is the shortest text that reads back as the same f64; a negative number is
        // bracketed so that it can follow any operator.
        let text = if x < 0.0 { format!("({x:?})") } else { format!("{x:?}") };
        Text { text, value: Some(x), finite: x.is_finite() }
    }
    fn add(&self, o: &Text) -> Text {
        self.binary(o, |a, b| a + b, '+')
    }
    fn sub(&self, o: &Text) -> Text {
        self.binary(o, |a, b| a - b, '-')
    }
    fn mul(&self, o: &Text) -> Text {
        self.binary(o, |a, b| a * b, '*')
    }
    fn div(&self, o: &Text) -> Text {
        self.binary(o, |a, b| a / b, '/')
    }
    fn neg(&self) -> Text {
        match self.value {
            Some(x) => Text::num(-x),
            None => Text { text: format!("(-{})", self.text), value: None, finite: self.finite },
        }
    }
    fn sin(&self) -> Text {
        self.unary(f64::sin, "sin")
    }
    fn cos(&self) -> Text {
        self.unary(f64::cos, "cos")
    }
    fn sqrt(&self) -> Text {
        self.unary(f64::sqrt, "sqrt")
    }
    fn value(&self) -> Option<f64> {
        self.value
    }
}

/// `[x_P, y_P, z_P]`.
pub(super) fn point(name: &str) -> [Text; 3] {
    ["x", "y", "z"].map(|a| Text::var(&format!("{a}_{name}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_fold_and_names_stay() {
        let a = Text::num(0.5).mul(&Text::num(-2.0));
        assert_eq!((a.text.as_str(), a.value), ("(-1.0)", Some(-1.0)));
        let e = Text::var("x_E").sub(&a).mul(&Text::var("s").cos());
        assert_eq!(e.text, "((x_E - (-1.0)) * cos(s))");
        assert!(Text::num(0.0).div(&Text::num(0.0)).add(&Text::var("s")).finite.eq(&false));
    }
}
