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
    use gpme::runtime::numeric::Expr;
    use gpme::runtime::pattern::{Field, FieldKind, Pattern, SHAPES};

    use super::*;

    #[test]
    fn numbers_fold_and_names_stay() {
        let a = Text::num(0.5).mul(&Text::num(-2.0));
        assert_eq!((a.text.as_str(), a.value), ("(-1.0)", Some(-1.0)));
        let e = Text::var("x_E").sub(&a).mul(&Text::var("s").cos());
        assert_eq!(e.text, "((x_E - (-1.0)) * cos(s))");
        assert!(!Text::num(0.0).div(&Text::num(0.0)).add(&Text::var("s")).finite);
    }

    /// Every field of every shape, away from its default.
    fn value(name: &str) -> Vec<f64> {
        match name {
            "from" => vec![0.1, -0.2, 0.3],
            "to" => vec![0.4, 0.25, -0.1],
            "center" => vec![0.2, 0.1, 0.4],
            "normal" => vec![0.2, -0.1, 1.0],
            "x_axis" => vec![1.0, 0.3, 0.0],
            "radius" | "a" => vec![0.3],
            "b" => vec![0.2],
            "pitch" => vec![0.05],
            "start" => vec![0.4],
            _ => vec![2.0],
        }
    }

    fn build<S: Scalar>(shape: gpme::runtime::pattern::Shape) -> Pattern<S> {
        Pattern::build(shape, |f| {
            let v: Vec<S> = value(f.name).into_iter().map(S::num).collect();
            Some(match f.kind {
                FieldKind::Vector => Field::Vector([v[0].clone(), v[1].clone(), v[2].clone()]),
                FieldKind::Scalar => Field::Scalar(v[0].clone()),
            })
        })
        .unwrap()
    }

    #[test]
    fn lowered_text_evaluates_to_the_patterns_numbers() {
        let names = ["x_P", "y_P", "z_P", "s"];
        let resolve = |n: &str| names.iter().position(|x| *x == n).map(Ok);
        let (p, s) = ([0.3, -0.2, 0.5], 0.37);
        let x = [p[0], p[1], p[2], s];
        let eval = |t: &Text| Expr::parse_equation(&format!("{} = 0", t.text), 4, &resolve).unwrap().jet(&x).v;
        for info in SHAPES {
            let (f, t) = (build::<f64>(info.shape), build::<Text>(info.shape));
            let (at, pos) = (point("P"), t.position(&Text::var("s")));
            let want = f.position(&s);
            for r in 0..3 {
                let got = eval(&at[r].sub(&pos[r]));
                assert!((got - (p[r] - want[r])).abs() < 1e-14, "{} position {r}: {got}", info.name);
            }
            let (want, got) = (f.on_path(&p), t.on_path(&at));
            for k in 0..2 {
                assert!((eval(&got[k]) - want[k]).abs() < 1e-14, "{} on_path {k}: {}", info.name, eval(&got[k]));
            }
        }
    }
}
