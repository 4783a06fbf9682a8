//! Task patterns in model files: every bad entry is refused with its JSON path and what to write,
//! and a timed line on a planar 2R arm gives equations whose numeric terms agree with the
//! closed form and with finite differences.

use gpme::runtime::TimeLaw;
use serde_json::{json, Value};

use super::tests::assert_refused;
use super::ModelFile;

const PLANAR: &str = include_str!("../../../models/data/planar_2r.json");
const FROM: [f64; 2] = [1.2, 0.3];
const TO: [f64; 2] = [0.9, 0.8];

/// The planar 2R arm with its tip timed along a line in its plane.
fn timed() -> Value {
    let mut v: Value = serde_json::from_str(PLANAR).unwrap();
    v["constraints"] = json!({
        "seam": {"point": "tip", "follows": "line", "from": ["x0", FROM[1], 0], "to": [TO[0], TO[1], 0],
                 "components": ["y", "x"], "about": "the plane's components only"},
        "x0": FROM[0]
    });
    v["independent"] = json!([]);
    v["time_law"] = json!({"law": "quintic", "T": 1.0});
    v
}

/// `v` with `constraints` replaced and no time law (path-only and axis entries).
fn untimed(constraints: Value) -> Value {
    let mut v = timed();
    v["constraints"] = constraints;
    v.as_object_mut().unwrap().shift_remove("time_law");
    v
}

fn edit(mut v: Value, f: impl FnOnce(&mut Value)) -> Value {
    f(&mut v);
    v
}

fn seam(f: impl FnOnce(&mut serde_json::Map<String, Value>)) -> Value {
    edit(timed(), |v| f(v["constraints"]["seam"].as_object_mut().unwrap()))
}

#[test]
fn bad_pattern_entries_name_the_path_and_the_fix() {
    let rim = || json!({"point": "tip", "on": "circle", "center": [0, 0, 0], "radius": 1.1});
    let tool = || json!({"link": 2, "axis": "x", "along": [1, 0, 0]});
    let cases: Vec<(&str, Value, &str)> = vec![
        (
            "unknown shape",
            seam(|s| _ = s.insert("follows".into(), json!("lin"))),
            "constraints.seam.follows: unknown pattern `lin`; did you mean `line`?",
        ),
        (
            "unknown field",
            seam(|s| _ = s.insert("fromm".into(), json!([0, 0, 0]))),
            "constraints.seam.fromm: a line has no field `fromm`; did you mean `from`?",
        ),
        ("missing field", seam(|s| _ = s.shift_remove("to")), "constraints.seam: missing field `to` (end point)"),
        (
            "number for a vector",
            seam(|s| _ = s.insert("from".into(), json!(0.5))),
            "constraints.seam.from: `from` is a 3-vector: write `[x, y, z]`",
        ),
        (
            "vector for a number",
            untimed(json!({"rim": {"point": "tip", "on": "circle", "center": [0, 0, 0], "radius": [1, 0, 0]}})),
            "constraints.rim.radius: `radius` is a number (m), not a vector",
        ),
        (
            "short vector",
            seam(|s| _ = s.insert("from".into(), json!([1, 0]))),
            "constraints.seam.from: a vector is [x, y, z], not 2 entries",
        ),
        (
            "unknown constant",
            seam(|s| _ = s.insert("from".into(), json!(["x9", 0, 0]))),
            "constraints.seam.from[0]: `x9` is not a numeric constant of `constraints`; did you mean `x0`?",
        ),
        (
            "unknown point",
            seam(|s| _ = s.insert("point".into(), json!("tipp"))),
            "constraints.seam.point: `tipp` is not a declared point; did you mean `tip`?",
        ),
        ("no point", seam(|s| _ = s.shift_remove("point")), "constraints.seam: a pattern entry needs `point`"),
        (
            "both modes",
            seam(|s| _ = s.insert("on".into(), json!("line"))),
            "constraints.seam: has both `follows` (timed) and `on` (path only): keep one",
        ),
        (
            "neither mode",
            untimed(json!({"seam": {"point": "tip", "from": [0, 0, 0]}})),
            "constraints.seam: write `\"follows\": \"line\"` (timed) or `\"on\": \"circle\"` (path only)",
        ),
        (
            "bad component",
            seam(|s| _ = s.insert("components".into(), json!(["x", "w"]))),
            "constraints.seam.components[1]: `w` is not a component: write \"x\", \"y\" or \"z\"",
        ),
        (
            "component twice",
            seam(|s| _ = s.insert("components".into(), json!(["x", "x"]))),
            "constraints.seam.components[1]: is listed twice",
        ),
        (
            "all components by default",
            seam(|s| _ = s.shift_remove("components")),
            "constraints: 3 equations on 2 coordinates leave no motion",
        ),
        (
            "components of a path-only pattern",
            untimed(json!({"rim": edit(rim(), |r| r["components"] = json!(["x"]))})),
            "constraints.rim.components: selects equations of a timed pattern",
        ),
        (
            "both angle keys",
            untimed(json!({"rim": edit(rim(), |r| { r["start"] = json!(0.1); r["start_deg"] = json!(5) })})),
            "constraints.rim: has both `start` and `start_deg`: keep one",
        ),
        (
            "angle in degrees as a vector",
            untimed(json!({"rim": edit(rim(), |r| r["end_deg"] = json!([1, 2, 3]))})),
            "constraints.rim.end_deg: `end_deg` is a number (deg), not a vector",
        ),
        (
            "degrees of a length",
            untimed(json!({"rim": edit(rim(), |r| r["radius_deg"] = json!(1))})),
            "constraints.rim.radius_deg: a circle has no field `radius_deg`",
        ),
        (
            "zero radius",
            untimed(json!({"rim": edit(rim(), |r| r["radius"] = json!(0))})),
            "constraints.rim.radius: must be > 0 (m), not 0",
        ),
        (
            "degenerate line",
            untimed(json!({"seam": {"point": "tip", "on": "line", "from": [1, 0, 0], "to": [1, 0, 0]}})),
            "constraints.seam: a line needs `from` and `to` apart",
        ),
        (
            "timed line of no length",
            seam(|s| _ = s.insert("to".into(), s["from"].clone())),
            "constraints.seam: a line needs `from` and `to` apart",
        ),
        (
            "x_axis along the normal",
            seam(|s| {
                s.remove("from");
                s.remove("to");
                s.insert("follows".into(), json!("circle"));
                s.insert("center".into(), json!([0, 0, 0]));
                s.insert("radius".into(), json!(0.5));
                s.insert("x_axis".into(), json!([0, 0, 2]));
            }),
            "constraints.seam: is degenerate",
        ),
        (
            "link out of range",
            untimed(json!({"tool": edit(tool(), |t| t["link"] = json!(3))})),
            "constraints.tool.link: must be a link, 1 to 2, not 3",
        ),
        (
            "unknown axis",
            untimed(json!({"tool": edit(tool(), |t| t["axis"] = json!("w"))})),
            "constraints.tool.axis: `w` is not an axis: write \"x\", \"y\" or \"z\"",
        ),
        (
            "axis without along",
            untimed(json!({"tool": {"link": 2, "axis": "x"}})),
            "constraints.tool: holding an axis needs `link`, `axis` and `along`: add `along`",
        ),
        (
            "axis entry key",
            untimed(json!({"tool": edit(tool(), |t| t["point"] = json!("tip"))})),
            "constraints.tool.point: an axis entry has no field `point`",
        ),
        (
            "axis along a number",
            untimed(json!({"tool": edit(tool(), |t| t["along"] = json!(1))})),
            "constraints.tool.along: `along` is a 3-vector",
        ),
        (
            "axis point taken",
            edit(untimed(json!({"tool": tool()})), |v| v["points"]["tool_axis"] = json!({"link": 1})),
            "constraints.tool: needs a point `tool_axis` of its own",
        ),
        (
            "entry name",
            untimed(json!({"a tool": tool()})),
            "constraints.a tool: name a pattern entry with letters, digits and `_`",
        ),
        (
            "timed without a law",
            edit(timed(), |v| _ = v.as_object_mut().unwrap().shift_remove("time_law")),
            "constraints.seam: a timed pattern (`follows`) needs a top-level `time_law`",
        ),
        (
            "a law without a timed pattern",
            edit(untimed(json!({"rim": rim()})), |v| v["time_law"] = json!({"law": "quintic", "T": 1})),
            "time_law: no constraint follows a pattern: remove `time_law`",
        ),
        (
            "unknown law",
            edit(timed(), |v| v["time_law"]["law"] = json!("quintc")),
            "time_law.law: unknown law `quintc`; did you mean `quintic`?",
        ),
        ("bad duration", edit(timed(), |v| v["time_law"]["T"] = json!(-1)), "time_law.T: the duration T must be"),
        (
            "fraction the law lacks",
            edit(timed(), |v| v["time_law"]["accel_fraction"] = json!(0.2)),
            "time_law.accel_fraction: a quintic law has no `accel_fraction`: remove it",
        ),
        (
            "fraction out of range",
            edit(timed(), |v| v["time_law"] = json!({"law": "trapezoidal", "T": 1, "accel_fraction": 0.7})),
            "time_law.accel_fraction: the fraction of accelerating time must be in (0, 0.5]",
        ),
        (
            "law key",
            edit(timed(), |v| v["time_law"]["TT"] = json!(1)),
            "time_law.TT: unknown field `TT`, expected one of `law`, `T`",
        ),
    ];
    assert_refused(cases);
}

#[test]
fn pattern_entries_name_their_equations_tasks_and_points() {
    let f = ModelFile::parse(&timed().to_string()).unwrap();
    let m = f.numeric_model().unwrap();
    let names: Vec<&str> = m.constraints.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["seam_x", "seam_y"]);
    assert_eq!(m.tasks, ["seam: tip follows line (timed)"]);
    assert_eq!(m.time_law, Some(TimeLaw::Quintic { duration: 1.0 }));
    assert_eq!(m.tip, Some(0));

    let tool = untimed(json!({"tool": {"link": 2, "axis": "x", "along": ["one", 0, 0]}, "one": 1.0}));
    let m = ModelFile::parse(&tool.to_string()).unwrap().numeric_model().unwrap();
    let names: Vec<&str> = m.constraints.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["tool_1", "tool_2"]);
    assert_eq!(m.tasks, ["tool: link 2 x along [one, 0, 0]"]);
    let points: Vec<(&str, usize)> = m.points.iter().map(|p| (p.name.as_str(), p.link)).collect();
    assert_eq!(points, [("tip", 1), ("tool_origin", 1), ("tool_axis", 1)]);
    // The axis entry's points are not the tip: no declared point is used.
    assert_eq!(m.tip, None);
    assert_eq!(m.time_law, None);
    // Link 2's x axis is along the arm's last rod: held along the base x at q1 + q2 = 0.
    let c = m.constraint_terms(&[0.4, -0.4], &[0.0; 2], 0.0);
    assert!(c.phi.iter().all(|x| x.abs() < 1e-12), "{:?}", c.phi);
    let c = m.constraint_terms(&[0.4, -0.1], &[0.0; 2], 0.0);
    assert!((c.phi[0].abs().max(c.phi[1].abs()) - 0.3f64.sin()).abs() < 1e-12, "{:?}", c.phi);

    let rim = untimed(json!({
        "rim": {"point": "tip", "on": "ellipse", "center": [0, 0, "z_a"], "a": "a", "b": "b", "start_deg": 180},
        "a": 1.2, "b": 0.9, "z_a": 0.0
    }));
    let m = ModelFile::parse(&rim.to_string()).unwrap().numeric_model().unwrap();
    assert_eq!(m.tasks, ["rim: tip on ellipse"]);
    assert_eq!(m.tip, Some(0));
    // The ellipse's first equation is (x/a)^2 + (y/b)^2 - 1 in the plane; the second its height.
    let q = [0.4, 0.9];
    let c = m.constraint_terms(&q, &[0.0; 2], 0.0);
    let e = m.tip(&q, &[0.0; 2]).position;
    let closed = (e[0] / 1.2).powi(2) + (e[1] / 0.9).powi(2) - 1.0;
    assert!((c.phi[0] - closed).abs() < 1e-12, "{} vs {closed}", c.phi[0]);
    assert!(c.phi[1].abs() < 1e-12);
}

/// Joint angles that put the planar 2R tip at `p` (elbow down).
fn inverse(p: [f64; 2]) -> [f64; 2] {
    let (a1, a2) = (1.0, 0.7);
    let c2 = (p[0] * p[0] + p[1] * p[1] - a1 * a1 - a2 * a2) / (2.0 * a1 * a2);
    let q2 = c2.acos();
    [p[1].atan2(p[0]) - (a2 * q2.sin()).atan2(a1 + a2 * c2), q2]
}

#[test]
fn a_timed_line_holds_on_the_line_and_its_terms_match_finite_differences() {
    let m = ModelFile::parse(&timed().to_string()).unwrap().numeric_model().unwrap();
    let law = TimeLaw::Quintic { duration: 1.0 };
    let phi = |q: [f64; 2], t: f64| m.constraint_terms(&q, &[0.0; 2], t).phi;
    // A path that leaves the line, so that every term counts.
    let path = |t: f64| [0.2 + 0.6 * t.sin(), 1.1 - 0.4 * t * t];
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-6 * (1.0 + b.abs());
    for t in [-0.5, 0.0, 0.3, 0.55, 0.9, 1.0, 1.4] {
        let s = law.at(t).s;
        let on = inverse([FROM[0] + s * (TO[0] - FROM[0]), FROM[1] + s * (TO[1] - FROM[1])]);
        assert!(phi(on, t).iter().all(|x| x.abs() < 1e-12), "t = {t}: {:?}", phi(on, t));
    }
    // Away from the law's ends, where the jerk jumps and a second difference across them is not
    // second-order accurate.
    for t in [0.3, 0.55, 0.9, 1.4] {
        let (q, h) = (path(t), 1e-4);
        let qd = [0.6 * t.cos(), -0.8 * t];
        let qdd = [-0.6 * t.sin(), -0.8];
        let c = m.constraint_terms(&q, &qd, t);
        let (p0, pp, pm) = (phi(q, t), phi(path(t + h), t + h), phi(path(t - h), t - h));
        for k in 0..2 {
            for i in 0..2 {
                let (mut up, mut down) = (q, q);
                up[i] += h;
                down[i] -= h;
                let fd = (phi(up, t)[k] - phi(down, t)[k]) / (2.0 * h);
                assert!(close(c.a[k][i], fd), "t = {t}: A[{k}][{i}] = {}, FD {fd}", c.a[k][i]);
            }
            let fd_t = (phi(q, t + h)[k] - phi(q, t - h)[k]) / (2.0 * h);
            assert!(close(c.phi_t[k], fd_t), "t = {t}: phi_t[{k}] = {}, FD {fd_t}", c.phi_t[k]);
            let a_qdd = c.a[k][0] * qdd[0] + c.a[k][1] * qdd[1];
            let second = (pp[k] - 2.0 * p0[k] + pm[k]) / (h * h);
            assert!(close(a_qdd + c.b[k], second), "t = {t}: A qdd + b = {}, FD {second}", a_qdd + c.b[k]);
        }
    }
}

/// The field tables of `docs/model-file.md`'s "Task patterns", from the patterns' own table.
fn field_tables() -> String {
    let mut out = String::new();
    for s in gpme::runtime::pattern::SHAPES {
        out += &format!("`{}`: {}\n\n| field | unit | default | meaning |\n|---|---|---|---|\n", s.name, s.about);
        for f in s.fields {
            let kind = match f.kind {
                gpme::runtime::pattern::FieldKind::Vector => "[x, y, z]",
                gpme::runtime::pattern::FieldKind::Scalar => "number",
            };
            let deg = if f.unit == "rad" { format!(" (or `{}_deg` in deg)", f.name) } else { String::new() };
            out += &format!(
                "| `{}`{deg} | {kind}, {} | {} | {} |\n",
                f.name,
                f.unit,
                f.default.unwrap_or("required"),
                f.about
            );
        }
        out += "\n";
    }
    out
}

#[test]
fn the_docs_list_every_pattern_field_with_its_unit_and_default() {
    let docs = include_str!("../../../docs/model-file.md");
    let tables = field_tables();
    assert!(docs.contains(&tables), "docs/model-file.md, section Task patterns, should hold:\n{tables}");
}

/// The ```json blocks of the docs' "Task patterns" section, each as the object it belongs in.
fn docs_examples() -> Vec<Value> {
    let docs = include_str!("../../../docs/model-file.md");
    let section = docs.split("## Task patterns").nth(1).unwrap_or_default();
    section
        .split("```json")
        .skip(1)
        .map(|b| serde_json::from_str(&format!("{{{}}}", b.split("```").next().unwrap())).unwrap())
        .collect()
}

#[test]
fn the_docs_examples_load_and_the_ellipse_is_the_papers() {
    let ex = docs_examples();
    assert_eq!(ex.len(), 2);
    // The seam with a vertical tool on a six-joint arm.
    let mut arm: Value = serde_json::from_str(include_str!("../../../models/data/puma560.json")).unwrap();
    arm["points"] = json!({"E": {"link": 6, "position": [0, 0, 0.1]}});
    arm["constraints"] = ex[0]["constraints"].clone();
    arm["time_law"] = ex[0]["time_law"].clone();
    arm["independent"] = json!(["q1"]);
    let m = ModelFile::parse(&arm.to_string()).unwrap().numeric_model().unwrap();
    assert_eq!(m.tasks, ["seam: E follows line (timed)", "tool: link 6 z along [0, 0, -1]"]);
    // The paper's ellipse written as a pattern gives the paper's equations, term by term.
    let paper: Value = serde_json::from_str(include_str!("../../../models/data/paper_4link.json")).unwrap();
    let text = ModelFile::parse(&paper.to_string()).unwrap().numeric_model().unwrap();
    let rim = edit(paper, |v| v["constraints"] = ex[1]["constraints"].clone());
    let rim = ModelFile::parse(&rim.to_string()).unwrap().numeric_model().unwrap();
    for (q, qd) in [([0.1, 4.5, 0.2, 0.3], [0.1, 0.2, -0.3, 0.1]), ([-0.4, 4.7, 1.0, 0.05], [0.5, -0.2, 0.3, -0.1])] {
        let (a, b) = (text.constraint_terms(&q, &qd, 0.3), rim.constraint_terms(&q, &qd, 0.3));
        for k in 0..2 {
            assert!((a.phi[k] - b.phi[k]).abs() < 1e-12, "phi {k}: {} vs {}", a.phi[k], b.phi[k]);
            assert!((a.b[k] - b.b[k]).abs() < 1e-9, "b {k}: {} vs {}", a.b[k], b.b[k]);
            for i in 0..4 {
                assert!((a.a[k][i] - b.a[k][i]).abs() < 1e-12, "A {k} {i}");
            }
        }
    }
}
