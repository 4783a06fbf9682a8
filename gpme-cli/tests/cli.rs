//! The `gpme` binary: output shape, and bad input as one line with exit code 2.

mod common;
use common::{gpme, Scratch};

fn states_file(name: &str, text: &str) -> Scratch {
    let p = Scratch::new("cli", &format!("{name}.json"));
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn list_names_every_model() {
    let (code, out, _) = gpme(&["list"]);
    assert_eq!(code, 0);
    for name in gpme_models::registry::names() {
        assert!(out.contains(name), "{out}");
    }
}

#[test]
fn eval_prints_every_key_and_agrees_with_numeric() {
    let f = states_file(
        "ok",
        r#"[{"q": [0.1, 4.5, 0.2, 0.3], "qd": [0.1, 0.2, -0.3, 0.1], "qdd": [1, 0, 0, 0]}, {"q": [0, 4.7, 0, 0.3], "qd": [0, 0, 0, 0]}]"#,
    );
    let (code, out, err) = gpme(&["eval", "paper_4link", "--states", f.arg()]);
    assert_eq!(code, 0, "{err}");
    let (code, num, err) = gpme(&["eval", "paper_4link", "--states", f.arg(), "--numeric"]);
    assert_eq!(code, 0, "{err}");
    let g: serde_json::Value = serde_json::from_str(&out).unwrap();
    let n: serde_json::Value = serde_json::from_str(&num).unwrap();
    assert_eq!(g.as_array().unwrap().len(), 2);
    let keys = [
        "mass_matrix",
        "coriolis",
        "gravity",
        "tip",
        "tip_jacobian",
        "tip_drift",
        "constraint_jacobian",
        "constraint_bias",
        "joint_torques",
        "joint_normal_forces",
        "kinetic_energy",
        "potential_energy",
    ];
    for k in keys {
        assert!(g[0].get(k).is_some(), "missing {k}");
    }
    assert_eq!(g[0]["mass_matrix"].as_array().unwrap().len(), 4);
    assert_eq!(g[0]["constraint_jacobian"].as_array().unwrap().len(), 2);
    assert_agree(&g, &n);
    // The two paths compute differently, so some last digit differs: --numeric was obeyed.
    assert_ne!(out, num, "--numeric printed the generated path's output");
}

/// Every number of two `gpme eval` outputs agrees to 1e-10 (relative to the entry's scale).
fn assert_agree(a: &serde_json::Value, b: &serde_json::Value) {
    fn flat(v: &serde_json::Value, out: &mut Vec<f64>) {
        match v {
            serde_json::Value::Number(x) => out.push(x.as_f64().unwrap()),
            serde_json::Value::Array(xs) => xs.iter().for_each(|x| flat(x, out)),
            serde_json::Value::Object(m) => m.values().for_each(|x| flat(x, out)),
            _ => {}
        }
    }
    let (mut x, mut y) = (Vec::new(), Vec::new());
    flat(a, &mut x);
    flat(b, &mut y);
    assert_eq!(x.len(), y.len());
    for (p, q) in x.iter().zip(&y) {
        assert!((p - q).abs() <= 1e-10 * p.abs().max(1.0), "{p} vs {q}");
    }
}

#[test]
fn eval_loads_a_model_file() {
    let f = states_file("puma", r#"[{"q": [0, 0.5, 0, 0, 0, 0], "qd": [0, 0, 0, 0, 0, 0]}]"#);
    let model = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/data/puma560.json");
    let (code, out, err) = gpme(&["eval", model, "--states", f.arg()]);
    assert_eq!(code, 0, "{err}");
    let (code, compiled, err) = gpme(&["eval", "puma560", "--states", f.arg()]);
    assert_eq!(code, 0, "{err}");
    let (a, b): (serde_json::Value, serde_json::Value) =
        (serde_json::from_str(&out).unwrap(), serde_json::from_str(&compiled).unwrap());
    assert!(a[0]["joint_torques"].as_array().is_some_and(|t| t.len() == 6), "{out}");
    assert_agree(&a, &b);
    assert_ne!(out, compiled, "the model file was not evaluated on the numeric path");
}

#[test]
fn bad_input_is_one_line_and_exit_2() {
    let good = states_file("good", r#"[{"q": [0, 4.7, 0, 0.3], "qd": [0, 0, 0, 0]}]"#);
    let short = states_file("short", r#"[{"q": [0, 4.7], "qd": [0, 0, 0, 0]}]"#);
    let nonfinite = states_file("nonfinite", r#"[{"q": [0, 4.7, 0, "x"], "qd": [0, 0, 0, 0]}]"#);
    let broken = states_file("broken", "[{");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["eval", "paper4link", "--states", good.arg()], "did you mean `paper_4link`"),
        (vec!["eval", "paper_4link", "--states", "/nonexistent/states.json"], "cannot read states file"),
        (vec!["eval", "paper_4link", "--states", short.arg()], "has 2 entries"),
        (
            vec!["eval", "paper_4link", "--states", nonfinite.arg()],
            "[0].q[3]: invalid type: string \"x\", expected f64",
        ),
        (vec!["eval", "paper_4link", "--states", broken.arg()], "not valid JSON"),
        (vec!["frobnicate"], "unrecognized subcommand"),
    ];
    for (args, expect) in cases {
        let (code, out, err) = gpme(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty(), "{args:?} printed {out}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(expect), "{args:?}: {err}");
    }
}

#[test]
fn patterns_lists_every_shape_field_and_time_law_of_the_tables() {
    use gpme::runtime::pattern::SHAPES;
    use gpme::runtime::TimeLaw;
    let (code, out, err) = gpme(&["patterns"]);
    assert_eq!(code, 0, "{err}");
    for shape in &SHAPES {
        assert!(out.contains(&format!("{}: {}", shape.name, shape.about)), "{} missing:\n{out}", shape.name);
        // Each field's row, after the shape's heading: its name, unit and default (or "required").
        let section = out.split(&format!("{}: ", shape.name)).nth(1).unwrap();
        for f in shape.fields {
            let row = section.lines().find(|l| l.split_whitespace().next() == Some(f.name));
            let row = row.unwrap_or_else(|| panic!("{}.{} missing:\n{out}", shape.name, f.name));
            assert!(row.contains(f.unit) && row.contains(f.default.unwrap_or("required")), "{row}");
            assert!(row.ends_with(f.about), "{row}");
        }
    }
    for kind in TimeLaw::KINDS {
        let section = out.split(&format!("  {kind}: ")).nth(1).unwrap_or_else(|| panic!("{kind} missing:\n{out}"));
        let law = TimeLaw::of_kind(kind, 1.0).unwrap();
        for name in law.param_names() {
            assert!(section.lines().any(|l| l.split_whitespace().next() == Some(name)), "{kind}.{name}:\n{out}");
        }
    }
    for mode in ["E follows SHAPE {..}", "E on SHAPE {..}", "link L AXIS along [x, y, z]"] {
        assert!(out.contains(mode), "{mode}:\n{out}");
    }
}

#[test]
fn a_time_law_flag_is_refused_in_one_line_where_it_cannot_apply() {
    let limits = states_file("limits", "[joints.psi1]\nvelocity = 10\n");
    let cases: [(&[&str], &str); 3] = [
        (
            &["simulate", "paper_4link", "--time-law", "cycloid"],
            "--time-law: `cycloid` is not a time law; did you mean `cycloidal`?",
        ),
        (
            &["check", "paper_4link", "--time-law", "quintic", "--limits", limits.arg()],
            "paper_4link has no timed pattern",
        ),
        (&["simulate", "paper_4link", "--time-law", "quintic", "--t-end", "0.001"], "paper_4link has no timed pattern"),
    ];
    for (args, expect) in cases {
        let (code, out, err) = gpme(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty(), "{args:?} printed {out}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(expect), "{args:?}: {err}");
    }
}

/// A compiled timed model with its law and duration chosen on the command line: the run uses
/// them (E at the closed form of the cycloid of 0.8 s, at rest at the end) and says so; a bad
/// duration is one line naming the flag; `gpme list` names the model's task and law.
#[test]
fn a_compiled_timed_model_takes_its_law_from_the_command_line() {
    let dir = Scratch::new("cli", "timed");
    let d = dir.arg();
    let (code, out, err) =
        gpme(&["simulate", "planar_2r_line", "--time-law", "cycloidal", "--param", "T=0.8", "--out", d]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("time law: cycloidal, T = 0.8 s"), "{out}");
    let csv = std::fs::read_to_string(dir.join("nofriction.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (t, x, y) = (col("t"), col("E_x"), col("E_y"));
    let mut worst = 0.0f64;
    for row in lines {
        let v: Vec<f64> = row.split(',').map(|c| c.parse().unwrap()).collect();
        let u = (v[t] / 0.8).min(1.0);
        let s = u - (2.0 * std::f64::consts::PI * u).sin() / (2.0 * std::f64::consts::PI);
        worst = worst.max((v[x] - (1.2 - 0.6 * s)).abs()).max((v[y] - (0.4 + 0.6 * s)).abs());
    }
    assert!(worst < 1e-9, "E off the cycloidal line by {worst:e}");
    let _ = std::fs::remove_dir_all(&dir);

    let (code, _, err) = gpme(&["simulate", "planar_2r_line", "--param", "T=-1", "--out", d]);
    assert_eq!(code, 2);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("--param T"), "{err}");
    assert!(!dir.exists(), "a refused run wrote {d}");

    let (code, out, _) = gpme(&["list"]);
    assert_eq!(code, 0);
    let line = out.lines().find(|l| l.contains("planar_2r_line")).unwrap();
    assert!(line.contains("E[x, y] follows line") && line.contains("quintic"), "{line}");
}
