//! Seeded mutations of the shipped model files and of flag lists: the binary exits with 0, 1 or
//! 2 only, says a failure in one line, and leaves either every file of a study or none.

use std::path::Path;
use std::process::Command;

use gpme_cli::rng::Rng;
use serde_json::Value;

mod common;
use common::Scratch;

const PAPER: &str = include_str!("../../models/data/paper_4link.json");
const PUMA: &str = include_str!("../../models/data/puma560.json");

fn scratch(name: &str) -> Scratch {
    let p = Scratch::new("fuzz", name);
    std::fs::create_dir_all(&p).unwrap();
    p
}

fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|d| d.map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect())
        .unwrap_or_default();
    v.sort();
    v
}

/// Runs `gpme args` and checks the exit code, the one-line failure and the output folder.
fn check(args: &[String], out: &Path) -> i32 {
    let _ = std::fs::remove_dir_all(out);
    let run = Command::new(env!("CARGO_BIN_EXE_gpme")).args(args).output().unwrap();
    let code = run.status.code().unwrap_or(-1);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(matches!(code, 0..=2), "{args:?}: exit {code}\n{stderr}");
    if code == 2 {
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
        assert!(listing(out).is_empty(), "{args:?} failed but left {:?}", listing(out));
    }
    let files = listing(out);
    if args[0] == "simulate" && code == 0 {
        assert!(!files.is_empty(), "{args:?}: exit 0 but nothing written");
    }
    if !files.is_empty() {
        // A complete study: the report, the figures every study has, and one CSV per case.
        let has = |f: &str| files.iter().any(|x| x == f);
        assert!(
            has("report.json") && has("fig3_joint_coordinates.svg") && has("torque_power.svg"),
            "{args:?}: {files:?}"
        );
        let report: Value = serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
        for case in report["cases"].as_array().unwrap() {
            assert!(has(&format!("{}.csv", case["case"].as_str().unwrap())), "{args:?}: {files:?}");
        }
        assert!(!files.iter().any(|f| f.starts_with(".gpme-staging")), "{args:?}: staging left {files:?}");
    }
    code
}

/// Every leaf of a JSON value, as a path of keys and indices.
fn leaves(v: &Value, path: &mut Vec<Value>, out: &mut Vec<Vec<Value>>) {
    match v {
        Value::Object(m) => m.iter().for_each(|(k, x)| {
            path.push(Value::from(k.as_str()));
            leaves(x, path, out);
            path.pop();
        }),
        Value::Array(a) => a.iter().enumerate().for_each(|(i, x)| {
            path.push(Value::from(i));
            leaves(x, path, out);
            path.pop();
        }),
        _ => out.push(path.clone()),
    }
    out.push(path.clone());
}

/// The entry at `path`, if an earlier mutation left it there.
fn at<'a>(v: &'a mut Value, path: &[Value]) -> Option<&'a mut Value> {
    path.iter().try_fold(v, |v, k| match k {
        Value::String(s) => v.get_mut(s.as_str()),
        k => v.get_mut(k.as_u64()? as usize),
    })
}

fn mutate(rng: &mut Rng, text: &str) -> String {
    let mut v: Value = serde_json::from_str(text).unwrap();
    let mut paths = Vec::new();
    leaves(&v, &mut Vec::new(), &mut paths);
    for _ in 0..1 + rng.next_u64() % 3 {
        let path = &paths[(rng.next_u64() % paths.len() as u64) as usize];
        let replacement = match rng.next_u64() % 9 {
            0 => Value::from(-1.0),
            1 => Value::from(0.0),
            2 => Value::from(1e300),
            3 => Value::from("psi1"),
            4 => Value::Null,
            5 => Value::from(vec![0.0; (rng.next_u64() % 6) as usize]),
            6 => serde_json::json!({"kind": "spring"}),
            7 => Value::from(rng.uniform(-10.0, 10.0)),
            _ => {
                // Remove the entry.
                if let Some((last, parent)) = path.split_last() {
                    match (at(&mut v, parent), last) {
                        (Some(Value::Object(m)), Value::String(k)) => {
                            m.shift_remove(k.as_str());
                        }
                        (Some(Value::Array(a)), k) if (k.as_u64().unwrap_or(0) as usize) < a.len() => {
                            a.remove(k.as_u64().unwrap_or(0) as usize);
                        }
                        _ => {}
                    }
                }
                continue;
            }
        };
        if let Some(x) = at(&mut v, path) {
            *x = replacement;
        }
    }
    let text = serde_json::to_string_pretty(&v).unwrap();
    // Sometimes cut the file short or repeat a key.
    match rng.next_u64() % 10 {
        0 => text[..(rng.next_u64() as usize % text.len())].to_string(),
        1 => text.replacen("\"name\":", "\"name\": \"x\", \"name\":", 1),
        _ => text,
    }
}

#[test]
fn mutated_model_files_exit_0_1_or_2_and_leave_all_or_nothing() {
    let dir = scratch("files");
    let out = dir.join("out");
    let states = dir.join("states.json");
    std::fs::write(&states, r#"[{"q": [0, 4.7, 0, 0.3], "qd": [0, 0, 0, 0]}]"#).unwrap();
    let mut rng = Rng::new(2026);
    let (mut ok, mut refused) = (0, 0);
    for k in 0..120 {
        let base = if k % 4 == 3 { PUMA } else { PAPER };
        let file = dir.join(format!("m{k}.json"));
        std::fs::write(&file, mutate(&mut rng, base)).unwrap();
        let f = file.to_string_lossy().into_owned();
        let o = out.to_string_lossy().into_owned();
        let args: Vec<String> = match k % 3 {
            0 => vec!["simulate", &f, "--t-end", "0.003", "--out", &o],
            1 => vec!["eval", &f, "--states", states.to_str().unwrap()],
            _ => vec!["equations", &f],
        }
        .into_iter()
        .map(String::from)
        .collect();
        match check(&args, &out) {
            2 => refused += 1,
            _ => ok += 1,
        }
    }
    // The mutations must reach both sides: files that still run, and files that are refused.
    assert!(ok > 10 && refused > 40, "{ok} ran, {refused} refused");
}

#[test]
fn random_flag_lists_exit_0_1_or_2_and_leave_all_or_nothing() {
    let dir = scratch("flags");
    let out = dir.join("out");
    let limits = dir.join("l.toml");
    std::fs::write(&limits, "[joints.psi1]\nvelocity = 1e-4\n").unwrap();
    let pool: &[(&str, &[&str])] = &[
        ("--t-end", &["0.004", "0", "-1", "nan", "1e9", "x", "0.00015"]),
        ("--h", &["1e-4", "0", "2", "inf", "5e-4"]),
        ("--friction", &["on", "off", "both", "maybe"]),
        ("--param", &["b=0.25", "b=", "=1", "zz=1", "b=nan", "a=0"]),
        ("--stabilize", &["none", "baumgarte", "projection", "yes"]),
        ("--vibration", &["psi3", "psi1", "q9", ""]),
        ("--vibration-from", &["0.001", "-1", "nan"]),
        ("--vibration-min-freq", &["10", "0", "-5"]),
        ("--lugre-mu", &["printed", "swapped", "both"]),
        ("--limits", &["LIMITS", "/nonexistent.toml"]),
        ("--time-law", &["quintic", "cycloid", ""]),
    ];
    let mut rng = Rng::new(7);
    let mut seen = [0; 3];
    for _ in 0..100 {
        let command = if rng.next_u64().is_multiple_of(3) { "check" } else { "simulate" };
        let mut args = vec![command.to_string(), "paper_4link".to_string(), "--t-end".into(), "0.004".into()];
        for _ in 0..rng.next_u64() % 5 {
            let (flag, values) = pool[(rng.next_u64() % pool.len() as u64) as usize];
            let value = values[(rng.next_u64() % values.len() as u64) as usize];
            args.push(flag.into());
            args.push(value.replace("LIMITS", limits.to_str().unwrap()));
        }
        if command == "simulate" {
            args.extend(["--out".to_string(), out.to_string_lossy().into_owned()]);
        } else if !args.iter().any(|a| a == "--limits") {
            args.extend(["--limits".to_string(), limits.to_string_lossy().into_owned()]);
        }
        seen[check(&args, &out) as usize] += 1;
    }
    // The lists must reach every outcome: runs that pass, limits exceeded, and refusals.
    assert!(seen.iter().all(|&n| n > 0), "exit 0, 1, 2 seen {seen:?} times");
}
