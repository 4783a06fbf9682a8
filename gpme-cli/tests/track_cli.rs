//! `gpme track` (issue 11): the README's three cases, where every law must cut the open-loop tip
//! error at least tenfold; computed torque on a perfect plant; and bad input.

mod common;
use common::{gpme, Scratch};

fn scratch(name: &str) -> Scratch {
    Scratch::new("track", name)
}

/// Runs `gpme track` and returns its report.
fn track(model: &str, law: &str, extra: &[&str]) -> serde_json::Value {
    let out = scratch(&format!("{model}-{law}-{}", extra.join("_").replace(['=', '.'], "")));
    let mut args = vec!["track", model, "--controller", law, "--out", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    let (code, o, e) = gpme(&args);
    assert_eq!(code, 0, "{args:?}: {o}{e}");
    for f in ["track.csv", "tracking.svg", "report.json"] {
        assert!(out.join(f).exists(), "{f}");
    }
    serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap()
}

fn max_tip_error(r: &serde_json::Value) -> f64 {
    r["max_tip_error_m"].as_f64().unwrap()
}

/// Each law against the reference torques applied open loop, on a plant the controller does not
/// know: at least ten times smaller a tip error.
fn every_law_beats_open_loop_tenfold(model: &str, plant: &[&str]) -> Vec<(String, f64)> {
    let open = max_tip_error(&track(model, "open_loop", plant));
    let mut out = vec![("open_loop".to_string(), open)];
    for law in ["ff_pd", "computed_torque", "slotine_li"] {
        let e = max_tip_error(&track(model, law, plant));
        assert!(e * 10.0 <= open, "{model} {plant:?}: {law} {e:e} m against open loop {open:e} m");
        out.push((law.to_string(), e));
    }
    out
}

#[test]
fn puma560_circle_with_a_2_kg_payload_the_controller_does_not_know() {
    let errors = every_law_beats_open_loop_tenfold("puma560_circle", &["--plant-param", "payload=2"]);
    eprintln!("{errors:?}");
}

#[test]
fn the_papers_model_with_friction_in_the_plant_only() {
    let errors = every_law_beats_open_loop_tenfold("paper_4link", &["--plant-param", "friction=1", "--hz", "10"]);
    eprintln!("{errors:?}");
}

/// The paper's link-3 drive is a spring (s = 1e4 N m/rad): in the plant the controller's torque
/// on psi3 goes through it, the spring's far end held between ticks.
#[test]
fn the_papers_flexible_drive_in_the_plant() {
    let errors = every_law_beats_open_loop_tenfold("paper_4link", &["--plant-param", "flexible_drive=1", "--hz", "10"]);
    eprintln!("{errors:?}");
}

/// With the plant equal to the model and the controller evaluated continuously, computed torque
/// follows the reference to round-off: the reference's interpolation, the plant on the numeric
/// path and the generated terms agree.
#[test]
fn computed_torque_on_a_perfect_plant_tracks_to_a_micrometre() {
    for model in ["puma560_circle", "paper_4link"] {
        let r = track(model, "computed_torque", &["--rate", "0"]);
        assert!(max_tip_error(&r) < 1e-6, "{model}: {r}");
        // Slotine-Li too: its C(q, qd) qd_s by polarisation of h is exact.
        let sl = track(model, "slotine_li", &["--rate", "0"]);
        assert!(max_tip_error(&sl) < 1e-6, "{model}: {sl}");
        // The payload is felt: the same law on a heavier plant tracks worse.
        let heavier = track(model, "computed_torque", &["--rate", "0", "--plant-param", "payload=2"]);
        assert!(max_tip_error(&heavier) > 1e3 * max_tip_error(&r), "{model}: {heavier}");
    }
    // Sample and hold at 1 kHz, and noise on the measurements, each cost accuracy.
    let held = max_tip_error(&track("puma560_circle", "computed_torque", &[]));
    let noisy = max_tip_error(&track("puma560_circle", "computed_torque", &["--noise", "1e-4"]));
    assert!(held > 1e-9 && noisy > 2.0 * held, "held {held:e}, noisy {noisy:e}");
}

#[test]
fn torque_limits_report_saturation() {
    let dir = scratch("limits");
    std::fs::create_dir_all(&dir).unwrap();
    let limits = dir.join("l.toml");
    std::fs::write(&limits, "[joints.q2]\ntorque = 20.0\n").unwrap();
    let r = track("puma560_circle", "computed_torque", &["--limits", limits.to_str().unwrap()]);
    let s = &r["saturation"][0];
    assert_eq!(s["coordinate"], "q2", "{r}");
    // q2 needs about 41 N m at its peak (README): the 20 N m limit is exceeded.
    assert!(s["ticks_over"].as_u64().unwrap() > 0 && s["max_excess"].as_f64().unwrap() > 10.0, "{r}");
}

#[test]
fn bad_input_is_one_line_with_exit_2() {
    let out = scratch("bad");
    let o = out.to_str().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["track", "puma560_circle", "--controller", "pid", "--out", o], "--controller"),
        (&["track", "puma560_circle", "--controller", "ff_pd", "--plant-param", "paylod=2", "--out", o], "payload"),
        (&["track", "puma560_circle", "--controller", "ff_pd", "--plant-param", "payload=-1", "--out", o], "payload"),
        (
            &["track", "puma560_circle", "--controller", "ff_pd", "--plant-param", "friction=1", "--out", o],
            "no friction data",
        ),
        (&["track", "puma560_circle", "--controller", "slotine_li", "--zeta", "0.7", "--out", o], "--zeta"),
        (&["track", "puma560_circle", "--controller", "ff_pd", "--rate", "-5", "--out", o], "--rate"),
        (
            &["track", "puma560_circle", "--controller", "ff_pd", "--rate", "0", "--noise", "1e-4", "--out", o],
            "--noise",
        ),
        (&["track", "nosuch", "--controller", "ff_pd", "--out", o], "nosuch"),
        (
            &["track", "puma560_circle", "--controller", "ff_pd", "--plant-param", "flexible_drive=1", "--out", o],
            "spring drive",
        ),
    ];
    for (args, want) in cases {
        let (code, text, err) = gpme(args);
        assert_eq!((code, err.lines().count()), (2, 1), "{args:?}: {text}{err}");
        assert!(err.contains(want), "{args:?}: {err}");
        assert!(!out.join("report.json").exists(), "{args:?}");
    }
}
