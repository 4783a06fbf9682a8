//! `gpme simulate`, `check` and `bench` run as a user would: files, exit codes, bad input.

use std::path::Path;

mod common;
use common::{gpme, Scratch};

fn scratch(name: &str) -> Scratch {
    Scratch::new("study", name)
}

fn file(dir: &Path, name: &str, text: &str) -> String {
    std::fs::create_dir_all(dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|d| d.map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect())
        .unwrap_or_default();
    v.sort();
    v
}

#[test]
fn simulate_writes_every_file_of_the_study() {
    let out = scratch("full");
    let (code, stdout, stderr) = gpme(&["simulate", "paper_4link", "--t-end", "0.6", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.is_empty(), "no progress bar or noise when stderr is not a terminal: {stderr}");
    assert_eq!(
        listing(&out),
        [
            "fig3_joint_coordinates.svg",
            "fig4_tip_path.svg",
            "friction.csv",
            "modes_psi3.svg",
            "nofriction.csv",
            "report.json",
            "torque_power.svg",
            "vibration_psi3.svg"
        ]
    );
    let csv = std::fs::read_to_string(out.join("friction.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(&header[..6], ["t", "psi1", "psi2", "psi3", "z4", "psi1_dot"]);
    for name in [
        "psi1_ddot",
        "z_psi1",
        "friction_z4",
        "normal_force_psi2",
        "torque_psi3",
        "power_total",
        "lambda_ellipse",
        "E_x",
        "E_az",
        "phi_height",
        "phi_dot_ellipse",
        "kinetic_energy",
    ] {
        assert!(header.contains(&name), "missing column {name}");
    }
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 6001, "one row per step and the end state");
    // The rows are formatted in blocks on several threads: they must come back in time order.
    let t: Vec<f64> = rows.iter().map(|r| r.split(',').next().unwrap().parse().unwrap()).collect();
    assert!(t.windows(2).all(|w| w[0] < w[1]), "rows out of time order");
    let last: Vec<f64> = rows[6000].split(',').map(|v| v.parse().unwrap()).collect();
    assert!((last[0] - 0.6).abs() < 1e-12 && last.iter().all(|v| v.is_finite()));
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["cases"].as_array().unwrap().len(), 2);
    // The cases run on threads of their own and are reported in the order they are declared.
    assert_eq!(
        (report["cases"][0]["case"].as_str(), report["cases"][1]["case"].as_str()),
        (Some("friction"), Some("nofriction"))
    );
    assert_eq!(report["cases"][0]["completed"], true);
    // Friction damps the vibration of link 3: the paper's observation, as a number.
    let amp = |k: usize| report["cases"][k]["vibration"][0]["amplitude"].as_f64().unwrap();
    assert!(amp(0) < 0.5 * amp(1), "with friction {} vs without {}", amp(0), amp(1));
    for fig in ["fig3_joint_coordinates.svg", "fig4_tip_path.svg"] {
        let svg = std::fs::read_to_string(out.join(fig)).unwrap();
        assert!(svg.contains("with friction") && svg.contains("without friction") && svg.contains("t (s)"), "{fig}");
    }
    assert!(stdout.contains("max|qd|") && stdout.contains("vibration after"));
}

#[test]
fn check_gates_on_limits() {
    let dir = scratch("check");
    let tight = file(&dir, "tight.toml", "[joints.psi1]\nvelocity = 1.0\n\n[points.E]\nspeed = 100.0\n");
    let loose = file(&dir, "loose.toml", "[joints.psi1]\nvelocity = 1000.0\n[constraints]\nresidual = 1e-6\n");
    let (code, out, err) = gpme(&["check", "paper_4link", "--t-end", "0.3", "--friction", "off", "--limits", &tight]);
    assert_eq!(code, 1, "{err}");
    assert!(out.contains("joint psi1 velocity exceeds 1 by") && out.contains("first at t ="), "{out}");
    assert!(!out.contains("point E"), "{out}");
    let (code, out, err) = gpme(&["check", "paper_4link", "--t-end", "0.3", "--friction", "off", "--limits", &loose]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("every limit holds"), "{out}");
}

#[test]
fn bench_prints_the_json_keys() {
    let (code, out, err) = gpme(&["bench", "planar_2r", "--json", "--sweep-cases", "6"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for k in [
        "generated_terms_ns",
        "numeric_terms_ns",
        "ratio",
        "full_run_ms",
        "stage_ns",
        "sweep_cases_per_s",
        "sweep_cases_per_s_1_thread",
    ] {
        assert!(v[k].as_f64().is_some_and(|x| x > 0.0), "{k}: {out}");
    }
    assert_eq!((v["sweep_cases"].as_u64(), v["sweep_parameter"].as_str()), (Some(6), Some("m1")), "{out}");
    // planar_2r has no friction data: no friction stage, no iterations.
    assert!(v["stage_friction_ns"].is_null() && v["friction_iterations_per_stage"] == 0.0, "{out}");
}

#[test]
fn a_model_file_works_with_every_subcommand() {
    let model = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/data/paper_4link.json");
    let out = scratch("file");
    let (code, _, err) =
        gpme(&["simulate", model, "--t-end", "0.02", "--friction", "on", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(listing(&out).contains(&"friction.csv".to_string()));
    let (code, text, err) = gpme(&["equations", model]);
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("numeric path") && text.contains("joint 4 Prismatic"), "{text}");
    let limits = file(&out, "l.toml", "[joints.psi3]\ntorque = 1e6\n");
    let (code, _, err) = gpme(&["check", model, "--t-end", "0.02", "--limits", &limits]);
    assert_eq!(code, 0, "{err}");
    let puma = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/data/puma560.json");
    let (code, text, err) = gpme(&["bench", puma, "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert!(v["generated_terms_ns"].is_null() && v["numeric_terms_ns"].as_f64().is_some());
    // A model file has no parameter to sweep.
    assert!(v["sweep_cases_per_s"].is_null(), "{text}");
}

#[test]
fn bad_input_is_one_line_exit_2_and_leaves_no_files() {
    let dir = scratch("bad");
    let bad_toml = file(&dir, "bad.toml", "[joints.psi1\nvelocity = 1\n");
    let unknown_key = file(&dir, "key.toml", "[joints.psi1]\nspeed = 1\n");
    let unknown_coord = file(&dir, "coord.toml", "[joints.psi9]\nvelocity = 1\n");
    let negative = file(&dir, "neg.toml", "[joints.psi1]\nvelocity = -1\n");
    let blocker = file(&dir, "not_a_folder", "a file where the output folder should go");
    let paper = include_str!("../../models/data/paper_4link.json");
    let negative_mass = file(&dir, "mass.json", &paper.replacen("\"mass\": 15.0", "\"mass\": -15.0", 1));
    let typo = file(&dir, "typo.json", &paper.replacen("\"h_s\"", "\"hs\"", 1));
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["simulate", "paper4link", "--out", o], "did you mean `paper_4link`"),
        (vec!["simulate", "paper_4link", "--param", "bb=0.3", "--out", o], "did you mean `b`"),
        (vec!["simulate", "paper_4link", "--param", "d1=0.3", "--out", o], "folded at compile time"),
        (vec!["simulate", "paper_4link", "--param", "b", "--out", o], "NAME=VALUE"),
        (vec!["simulate", "paper_4link", "--param", "b=inf", "--out", o], "must be finite"),
        (vec!["simulate", "paper_4link", "--param", "b=abc", "--out", o], "not a number"),
        (vec!["simulate", "paper_4link", "--h", "-1", "--out", o], "--h must be a positive"),
        (vec!["simulate", "paper_4link", "--t-end", "nan", "--out", o], "--t-end must be a positive"),
        (vec!["simulate", "paper_4link", "--h", "2", "--t-end", "1", "--out", o], "longer than the run"),
        (vec!["simulate", "puma560", "--friction", "on", "--out", o], "no friction data"),
        (vec!["simulate", "paper_4link", "--vibration", "psi4", "--out", o], "did you mean `psi1`"),
        (
            vec![
                "simulate",
                "paper_4link",
                "--t-end",
                "0.01",
                "--vibration",
                "psi3",
                "--vibration",
                "psi3",
                "--out",
                o,
            ],
            "--vibration psi3 is given twice",
        ),
        (vec!["simulate", "paper_4link", "--limits", &bad_toml, "--out", o], "limits file"),
        (vec!["simulate", "paper_4link", "--limits", &unknown_key, "--out", o], "unknown field `speed`"),
        (vec!["simulate", "paper_4link", "--limits", &unknown_coord, "--out", o], "no coordinate `psi9`"),
        (vec!["check", "paper_4link", "--limits", &negative], ">= 0"),
        (vec!["check", "paper_4link", "--limits", "/nonexistent/limits.toml"], "cannot read limits file"),
        (vec!["simulate", "paper_4link", "--t-end", "0.01", "--out", &blocker], "cannot create output folder"),
        (vec!["simulate", "/nonexistent/model.json", "--out", o], "cannot read model file"),
        (vec!["bench", "nosuchmodel"], "unknown model"),
        (vec!["simulate", &negative_mass, "--out", o], "mass.json`: joints[0].mass: must be >= 0, not -15"),
        (vec!["eval", &typo, "--states", &typo], "typo.json`: integration.hs: unknown field `hs`"),
    ];
    for (args, expect) in cases {
        let (code, stdout, stderr) = gpme(&args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stdout.is_empty(), "{args:?} printed {stdout}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
        assert!(stderr.contains(expect), "{args:?}: {stderr}");
        assert!(listing(&out).is_empty(), "{args:?} left files in {o}: {:?}", listing(&out));
    }
}

#[test]
fn lugre_mu_swapped_runs_the_usual_stribeck_curve() {
    let final_q = |mu: &str| {
        let out = scratch(&format!("mu-{mu}"));
        let args = ["simulate", "paper_4link", "--t-end", "0.2", "--friction", "on", "--lugre-mu", mu];
        let (code, text, err) = gpme(&[&args[..], &["--out", out.to_str().unwrap()]].concat());
        assert_eq!(code, 0, "{err}");
        assert_eq!(text.contains("mu_s and mu_k are swapped"), mu == "swapped", "{text}");
        let report: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
        let q: Vec<f64> =
            report["cases"][0]["final_q"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        q
    };
    let (printed, swapped) = (final_q("printed"), final_q("swapped"));
    // Once moving, friction is about mu_k: 0.1 swapped against 0.2 printed, so the turntable
    // travels further.
    assert!(swapped[0] > printed[0] + 1e-3, "psi1 printed {} swapped {}", printed[0], swapped[0]);
}

#[test]
fn leaving_a_joints_travel_is_reported() {
    // A plane 5 m up sends the slider far below its travel of [0, 0.4] m.
    let dir = scratch("travel");
    let limits = file(&dir, "none.toml", "");
    let args =
        ["check", "paper_4link", "--t-end", "0.05", "--friction", "off", "--param", "z_a=5", "--limits", &limits];
    let (code, out, err) = gpme(&args);
    assert_eq!(code, 1, "{out}{err}");
    assert!(out.contains("joint z4 position exceeds 0"), "{out}");
    let (code, out, err) = gpme(&["check", "paper_4link", "--t-end", "0.05", "--friction", "off", "--limits", &limits]);
    assert_eq!(code, 0, "{out}{err}");
}

#[test]
fn every_kind_of_limit_can_be_exceeded_and_an_early_stop_fails_check() {
    let dir = scratch("every-limit");
    let tight = file(
        &dir,
        "tight.toml",
        "[joints.psi2]\nacceleration = 1e-3\njerk = 1e-3\ntorque = 1e-3\npower = 1e-3\n\n\
         [points.E]\nspeed = 1e-3\nacceleration = 1e-3\njerk = 1e-3\n\n[constraints]\nresidual = 1e-20\n",
    );
    let (code, out, err) = gpme(&["check", "paper_4link", "--t-end", "0.05", "--friction", "off", "--limits", &tight]);
    assert_eq!(code, 1, "{err}");
    for what in [
        "joint psi2 acceleration",
        "joint psi2 jerk",
        "joint psi2 torque",
        "joint psi2 power",
        "point E speed",
        "point E acceleration",
        "point E jerk",
        "constraint residual",
    ] {
        assert!(out.contains(&format!("{what} exceeds")), "{what}: {out}");
    }
    // A step target makes the friction loop fail at 11.65 ms: the run stops early.
    let paper = include_str!("../../models/data/paper_4link.json");
    let step =
        paper.replacen("\"profile\": \"cosine_ramp\"", "\"profile\": \"step\"", 1).replacen("\"t_end_s\": 0.5,", "", 1);
    let model = file(&dir, "step.json", &step);
    let none = file(&dir, "none.toml", "");
    let (code, out, err) = gpme(&["check", &model, "--t-end", "0.02", "--friction", "on", "--limits", &none]);
    assert_eq!(code, 1, "{out}{err}");
    assert!(out.contains("the run stopped early") && out.contains("friction loop"), "{out}");
}

#[test]
fn a_failure_while_placing_the_files_takes_back_what_was_placed() {
    let out = scratch("placing");
    // A non-empty folder where a figure should go: its rename fails after the CSVs are in place.
    std::fs::create_dir_all(out.join("fig4_tip_path.svg")).unwrap();
    std::fs::write(out.join("fig4_tip_path.svg").join("keep"), "x").unwrap();
    let (code, stdout, stderr) = gpme(&["simulate", "paper_4link", "--t-end", "0.01", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{stdout}{stderr}");
    assert!(stderr.contains("cannot move") && stderr.contains("fig4_tip_path.svg"), "{stderr}");
    assert_eq!(listing(&out), ["fig4_tip_path.svg"], "only what was there before remains");
}
