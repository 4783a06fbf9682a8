//! `gpme patterns`: every task pattern of [`SHAPES`] with its fields, the two modes, the
//! orientation constraint and every time law of [`TimeLaw::KINDS`] with its numbers, all read
//! from those tables.

use gpme::runtime::pattern::{axis_along, Pattern, ShapeInfo, SHAPES};
use gpme::runtime::TimeLaw;

use crate::time_law::PARAMS;

/// How many equations a pattern function gives, read from its signature.
fn equations<A, B, const K: usize>(_: fn(A, B) -> [f64; K]) -> usize {
    K
}

/// What a kind of time law does (`gpme patterns` lists each of [`TimeLaw::KINDS`]).
fn about_kind(kind: &str) -> &'static str {
    match kind {
        "trapezoidal" => "constant acceleration, cruise, constant deceleration (jerk unbounded at the switches)",
        "quintic" => "10 tau^3 - 15 tau^4 + 6 tau^5 (tau = t / T): zero velocity and acceleration at both ends",
        "cycloidal" => "tau - sin(2 pi tau) / (2 pi): zero velocity and acceleration at both ends",
        "s_curve" => "jerk-limited: each acceleration phase ramps its acceleration up and down with constant jerk",
        _ => "",
    }
}

/// Rows of text in columns as wide as their widest cell (the last column is not padded).
fn table(rows: &[Vec<String>], indent: &str) -> String {
    let cols = rows.iter().map(Vec::len).max().unwrap_or(0);
    let width: Vec<usize> =
        (0..cols).map(|c| rows.iter().filter_map(|r| r.get(c)).map(|x| x.len()).max().unwrap_or(0)).collect();
    let mut s = String::new();
    for r in rows {
        let cells: Vec<String> = r
            .iter()
            .enumerate()
            .map(|(c, x)| if c + 1 == r.len() { x.clone() } else { format!("{x:<w$}", w = width[c]) })
            .collect();
        s += &format!("{indent}{}\n", cells.join("  "));
    }
    s
}

fn shape(info: &ShapeInfo) -> String {
    let mut rows = vec![vec!["field".into(), "unit".into(), "default".into(), "about".into()]];
    for f in info.fields {
        rows.push(vec![f.name.into(), f.unit.into(), f.default.unwrap_or("required").into(), f.about.into()]);
    }
    format!("{}: {}\n{}", info.name, info.about, table(&rows, "    "))
}

/// The whole listing.
pub fn text() -> String {
    let mut s =
        String::from("Task patterns: a point E of a link held on a curve, s = 0 at its start, s = 1 at its end.\n\n");
    for info in &SHAPES {
        s += &shape(info);
        s.push('\n');
    }
    let (timed, path) = (equations(Pattern::<f64>::position), equations(Pattern::<f64>::on_path));
    let along = equations(axis_along::<f64>);
    s += "Modes:\n";
    s += &table(
        &[
            vec![
                "E follows SHAPE {..}".into(),
                format!("timed: {timed} equations P - p(s) = 0, s(t) from the model's time law"),
            ],
            vec![
                "E on SHAPE {..}".into(),
                format!("path only: {path} equations, the motion along the curve is left to the dynamics"),
            ],
        ],
        "    ",
    );
    s += "\nOrientation:\n";
    s += &table(
        &[vec![
            "link L AXIS along [x, y, z]".into(),
            format!("{along} equations: the link's axis held along the direction"),
        ]],
        "    ",
    );
    s += "\nTime laws of the timed mode: s from 0 at t = 0 to 1 at t = T, at rest at both ends \
          (simulate --time-law KIND --param NAME=VALUE):\n";
    for kind in TimeLaw::KINDS {
        s += &format!("  {kind}: {}\n", about_kind(kind));
        let Some(law) = TimeLaw::of_kind(kind, 1.0) else { continue };
        let header = ["number", "unit", "default", "rule"].map(String::from).to_vec();
        let rows: Vec<Vec<String>> = std::iter::once(header)
            .chain(law.param_names().iter().map(|name| {
                let (unit, rule) = PARAMS
                    .iter()
                    .find(|(n, ..)| n == name)
                    .map_or(("-".to_string(), String::new()), |(_, u, e)| (u.to_string(), e.to_string()));
                // The duration comes with the model; the fractions default to the kind's.
                let default = match *name {
                    "T" => "the model's".to_string(),
                    _ => law.param(name).map_or("required".into(), |v| v.to_string()),
                };
                vec![name.to_string(), unit, default, rule]
            }))
            .collect();
        s += &table(&rows, "    ");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_is_described_and_every_number_has_a_rule() {
        for kind in TimeLaw::KINDS {
            assert!(!about_kind(kind).is_empty(), "{kind} has no description");
            let law = TimeLaw::of_kind(kind, 1.0).unwrap();
            for name in law.param_names() {
                assert!(PARAMS.iter().any(|(n, ..)| n == name), "{kind}: {name} is not in time_law::PARAMS");
            }
        }
    }

    #[test]
    fn equation_counts_come_from_the_pattern_functions() {
        let t = text();
        assert!(t.contains("timed: 3 equations P - p(s) = 0"), "{t}");
        assert!(t.contains("path only: 2 equations"), "{t}");
        assert!(t.contains("2 equations: the link's axis"), "{t}");
    }
}
