//! `gpme sweep` and `gpme sweep merge` (issue 10, items 1-3): the example specs run, shards run
//! as separate processes merge into the unsharded result, each row agrees with `gpme check`,
//! and bad specs and bad merges are one line with exit 2 and nothing written.

use std::path::{Path, PathBuf};
use std::process::Command;

const EXAMPLES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/sweeps");

mod common;
use common::{gpme, Scratch};

fn scratch(name: &str) -> Scratch {
    let p = Scratch::new("sweep", name);
    std::fs::create_dir_all(&p).unwrap();
    p
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A small timed sweep: 4 durations x 2 masses, friction off (the model has no friction data).
const SMALL: &str = "model = \"planar_2r_line\"\n[grid]\nT = [0.4, 0.6, 1.0, 2.0]\nm2 = [0.8, 3.2]\n\
    [limits.joints.q1]\ntorque = 40.0\nvelocity = 6.0\n[limits.points.E]\nacceleration = 20.0\n";

fn spec(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// results.csv without its last column (wall_ms), and summary.json without `wall`.
fn comparable(dir: &Path) -> (String, serde_json::Value) {
    let csv = std::fs::read_to_string(dir.join("results.csv")).unwrap();
    assert!(csv.lines().next().unwrap().ends_with(",wall_ms"), "{csv}");
    let rows: Vec<&str> = csv.lines().map(|l| l.rsplit_once(',').unwrap().0).collect();
    let mut summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    summary.as_object_mut().unwrap().remove("wall");
    (rows.join("\n"), summary)
}

#[test]
fn shards_run_as_separate_processes_merge_into_the_unsharded_run() {
    let dir = scratch("shards");
    let spec = spec(&dir, "small.toml", SMALL);
    let whole = dir.join("whole");
    let (code, out, err) = gpme(&["sweep", s(&spec), "--out", s(&whole)]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("8 of 8 cases"), "{out}");
    let mut parts = Vec::new();
    for k in 0..3 {
        let part = dir.join(format!("part{k}"));
        let (code, out, err) =
            gpme(&["sweep", s(&spec), "--out", s(&part), "--shard", &format!("{k}/3"), "--jobs", "1"]);
        assert_eq!(code, 0, "{out}{err}");
        let ids: Vec<usize> = std::fs::read_to_string(part.join("results.csv"))
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| l.split(',').next().unwrap().parse().unwrap())
            .collect();
        assert!(!ids.is_empty() && ids.iter().all(|id| id % 3 == k), "shard {k}: {ids:?}");
        parts.push(part);
    }
    let merged = dir.join("merged");
    let mut args = vec!["sweep", "merge"];
    args.extend(parts.iter().rev().map(|p| s(p)));
    args.extend(["--out", s(&merged)]);
    let (code, out, err) = gpme(&args);
    assert_eq!(code, 0, "{out}{err}");
    assert_eq!(comparable(&merged), comparable(&whole));
    assert!(merged.join("feasibility_map.svg").exists() && whole.join("feasibility_map.svg").exists());
    // Not every case is feasible and not every one fails: the grid crosses a limit.
    let summary = comparable(&whole).1;
    assert!(summary["feasible"].as_u64().unwrap() > 0 && summary["infeasible"].as_u64().unwrap() > 0, "{summary}");

    // Refused, naming what is wrong, with nothing written.
    let refused = |args: &[&str], want: &str| {
        let bad = dir.join("bad");
        let mut all = vec!["sweep", "merge"];
        all.extend_from_slice(args);
        all.extend(["--out", s(&bad)]);
        let (code, out, err) = gpme(&all);
        assert_eq!((code, err.lines().count()), (2, 1), "{args:?}: {out}{err}");
        assert!(err.contains(want), "{args:?}: {err}");
        assert!(!bad.join("results.csv").exists(), "{args:?}");
    };
    refused(&[s(&parts[0]), s(&parts[1])], "missing: 2, 5");
    refused(&[s(&parts[0]), s(&parts[1]), s(&parts[2]), s(&parts[1])], "case 1 is in both");
    let other = spec_dir_run(&dir, "other", &SMALL.replace("m2 = [0.8, 3.2]", "m2 = [0.8, 3.3]"));
    refused(&[s(&parts[0]), s(&parts[1]), s(&other)], "another spec");
    // Only a setting differs: the layout is the same, the digest is not.
    let step = spec_dir_run(&dir, "step", &format!("{SMALL}[settings]\nh = 2e-4\n"));
    refused(&[s(&parts[0]), s(&parts[1]), s(&step)], "another spec");
    refused(&[s(&dir.join("nothing-here"))], "summary.json");
}

fn spec_dir_run(dir: &Path, name: &str, text: &str) -> PathBuf {
    let spec = spec(dir, &format!("{name}.toml"), text);
    let out = dir.join(name);
    let (code, o, e) = gpme(&["sweep", s(&spec), "--out", s(&out), "--shard", "2/3"]);
    assert_eq!(code, 0, "{o}{e}");
    out
}

/// Every row says what `gpme check` says of the same case.
#[test]
fn each_row_agrees_with_gpme_check_of_its_case() {
    let dir = scratch("check");
    let spec = spec(&dir, "small.toml", SMALL);
    let limits = spec_limits(&dir);
    let out = dir.join("out");
    let (code, o, e) = gpme(&["sweep", s(&spec), "--out", s(&out), "--save-runs"]);
    assert_eq!(code, 0, "{o}{e}");
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    for line in csv.lines().skip(1) {
        let row: Vec<&str> = line.split(',').collect();
        let (t, m2) = (row[col("T")], row[col("m2")]);
        let (code, text, err) = gpme(&[
            "check",
            "planar_2r_line",
            "--limits",
            s(&limits),
            "--param",
            &format!("T={t}"),
            "--param",
            &format!("m2={m2}"),
            // The sweep runs each case to its T plus the data file's margin (none here).
            "--t-end",
            t,
        ]);
        assert!(code == 0 || code == 1, "{err}");
        assert_eq!(row[col("feasible")] == "true", code == 0, "T = {t}, m2 = {m2}: {line}\n{text}");
        if code == 1 {
            assert!(text.contains(&format!("{} exceeds", row[col("first_exceeded")])), "{line}\n{text}");
        }
        let id = row[0];
        assert!(out.join("runs").join(format!("case_{id}.csv")).exists(), "--save-runs: case {id}");
    }
}

fn spec_limits(dir: &Path) -> PathBuf {
    let text = SMALL.split_once("[limits.").unwrap().1;
    let p = dir.join("limits.toml");
    std::fs::write(&p, format!("[{}", text.replace("[limits.", "["))).unwrap();
    p
}

#[test]
fn the_example_specs_run_and_draw_their_maps() {
    for (name, cases) in [("paper_4link_ellipse", 50), ("planar_2r_line_payload", 48)] {
        let out = scratch(name);
        let spec = format!("{EXAMPLES}/{name}.toml");
        let (code, o, e) = gpme(&["sweep", &spec, "--out", s(&out)]);
        assert_eq!(code, 0, "{name}: {o}{e}");
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
        assert_eq!(summary["ran"], cases, "{name}");
        assert_eq!(summary["failed"], 0, "{name}: {summary}");
        assert!(summary["feasible"].as_u64().unwrap() > 0, "{name}: {summary}");
        for f in summary["figures"].as_array().unwrap() {
            assert!(out.join(f.as_str().unwrap()).exists(), "{name}: {f}");
        }
        assert!(!summary["figures"].as_array().unwrap().is_empty(), "{name}");
    }
}

#[test]
fn a_case_that_cannot_run_is_a_row_saying_why() {
    let dir = scratch("failing");
    // T = 0 is not a duration: that case fails, the others run.
    let spec = spec(&dir, "f.toml", &SMALL.replace("T = [0.4, 0.6, 1.0, 2.0]", "T = [0.5, 0, 1.0]"));
    let out = dir.join("out");
    let (code, o, e) = gpme(&["sweep", s(&spec), "--out", s(&out), "--jobs", "1"]);
    assert_eq!(code, 0, "{o}{e}");
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let failed: Vec<&str> = csv.lines().filter(|l| l.contains(",failed,")).collect();
    assert_eq!(failed.len(), 2, "{csv}");
    assert!(failed.iter().all(|l| l.contains("duration")), "{csv}");
    assert!(o.contains("2 failed to run"), "{o}");
}

#[test]
fn bad_specs_are_one_line_naming_the_key_and_write_nothing() {
    let dir = scratch("bad");
    let cases = [
        (SMALL.replace("m2 = [0.8, 3.2]", "mass2 = [0.8, 3.2]"), "`mass2` is not a parameter"),
        (SMALL.replace("T = [0.4, 0.6, 1.0, 2.0]", "T = [0.4, -1]"), "--param T"),
        (SMALL.replace("[limits.joints.q1]", "[limits.joints.q9]"), "[limits]: [joints.q9]"),
        (SMALL.replace("model = \"planar_2r_line\"", "model = \"planar_2r_lime\""), "planar_2r_line"),
        (format!("{SMALL}[settings]\nfriction = \"on\"\n"), "no friction data"),
        (SMALL.replace("T = [0.4", "T = { from = 1, to = 2 }\nX = [0.4"), "grid.T: missing field `steps`"),
        ("model = \"planar_2r_line\"\n".to_string(), "missing field `grid`"),
    ];
    for (k, (text, want)) in cases.iter().enumerate() {
        let spec = spec(&dir, &format!("bad{k}.toml"), text);
        let out = dir.join(format!("out{k}"));
        let (code, o, e) = gpme(&["sweep", s(&spec), "--out", s(&out)]);
        assert_eq!((code, e.lines().count()), (2, 1), "{want}: {o}{e}");
        assert!(e.contains(want) && e.contains("gpme: "), "{want}: {e}");
        assert!(!out.join("results.csv").exists(), "{want}");
    }
    let spec = spec(&dir, "good.toml", SMALL);
    for (flag, value, want) in [("--shard", "3/3", "--shard"), ("--jobs", "0", "--jobs"), ("--shard", "x", "--shard")] {
        let (code, _, e) = gpme(&["sweep", s(&spec), "--out", s(&dir.join("o")), flag, value]);
        assert_eq!((code, e.lines().count()), (2, 1), "{flag} {value}: {e}");
        assert!(e.contains(want), "{e}");
    }
    let (code, _, e) = gpme(&["sweep", s(&dir.join("absent.toml"))]);
    assert_eq!((code, e.lines().count()), (2, 1), "{e}");
    assert!(e.contains("cannot read sweep spec"), "{e}");
}

/// The code blocks of docs/cluster.md of a language, in order.
fn blocks(doc: &str, lang: &str) -> Vec<String> {
    let fence = format!("```{lang}\n");
    doc.split(&fence).skip(1).map(|b| b.split("```").next().unwrap().to_string()).collect()
}

/// docs/cluster.md's Slurm scripts and Indexed Job command, run as the schedulers would run them
/// (one process per task, with the variables they set), merge into the unsharded run.
#[test]
fn the_cluster_scripts_of_the_docs_run_as_written() {
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/cluster.md")).unwrap();
    let dir = scratch("cluster");
    let spec = spec(&dir, "small.toml", SMALL);
    let whole = dir.join("whole");
    assert_eq!(gpme(&["sweep", s(&spec), "--out", s(&whole)]).0, 0);
    // `gpme` on the PATH, as on a node.
    let bin = dir.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    std::os::unix::fs::symlink(env!("CARGO_BIN_EXE_gpme"), bin.join("gpme")).unwrap();
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap_or_default());
    let run = |shell: &str, script: &str, env: &[(&str, String)]| {
        let out = Command::new(shell)
            .arg("-c")
            .arg(script)
            .env("PATH", &path)
            .envs(env.iter().map(|(k, v)| (k, v)))
            .output()
            .unwrap();
        assert!(out.status.success(), "{script}\n{}", String::from_utf8_lossy(&out.stderr));
    };

    let scripts = blocks(&doc, "bash");
    assert_eq!(scripts.len(), 2, "a job script and a merge script");
    let slurm = dir.join("slurm");
    let common = [("SPEC", s(&spec).to_string()), ("OUT", s(&slurm).to_string())];
    for k in 0..3 {
        let mut env = common.to_vec();
        env.extend([("SLURM_ARRAY_TASK_ID", k.to_string()), ("SLURM_ARRAY_TASK_COUNT", "3".into())]);
        env.extend([("SLURM_ARRAY_JOB_ID", "7".into()), ("SLURM_CPUS_PER_TASK", "1".into())]);
        run("bash", &scripts[0], &env);
    }
    run("bash", &scripts[1], &common);
    assert_eq!(comparable(&slurm.join("merged")), comparable(&whole));

    // The Indexed Job: its container's command with the mounts pointed at local folders.
    let yaml = &blocks(&doc, "yaml")[0];
    let command = yaml.lines().find_map(|l| l.trim().strip_prefix("- gpme sweep ")).expect("the pod's command");
    let completions: usize =
        yaml.lines().find_map(|l| l.trim().strip_prefix("completions: ")).unwrap().trim().parse().unwrap();
    assert!(command.contains(&format!("/{completions}\"")), "N in the command is `completions`: {command}");
    let k8s = dir.join("k8s");
    let local = |c: &str| c.replace("/spec/sweep.toml", s(&spec)).replace("/results", s(&k8s));
    let command = local(command).replace(&format!("/{completions}\""), "/3\"");
    for k in 0..3 {
        run("sh", &format!("gpme sweep {command}"), &[("JOB_COMPLETION_INDEX", k.to_string())]);
    }
    let merge = doc.lines().find_map(|l| l.split('`').find(|p| p.starts_with("gpme sweep merge /results"))).unwrap();
    run("sh", &local(merge), &[]);
    assert_eq!(comparable(&k8s.join("merged")), comparable(&whole));
}
