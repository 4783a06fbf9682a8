//! A timed pattern end to end: `gpme simulate` on a model file whose point follows a line, and
//! the point in the CSV on the closed form `from + s(t) (to - from)`.

use std::process::Command;

use serde_json::{json, Value};

mod common;
use common::Scratch;

const FROM: [f64; 2] = [1.2, 0.3];
const TO: [f64; 2] = [0.9, 0.8];

/// The quintic law's `s` on [0, 1] and held outside, written out here rather than taken from
/// the runtime.
fn quintic(t: f64) -> f64 {
    let u = t.clamp(0.0, 1.0);
    u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)
}

#[test]
fn simulate_moves_a_timed_point_along_its_line() {
    let dir = Scratch::new("pattern", "timed");
    std::fs::create_dir_all(&dir).unwrap();
    let mut v: Value =
        serde_json::from_str(include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../models/data/planar_2r.json")))
            .unwrap();
    // Start at rest on the line's start (elbow down): the law starts at rest too.
    let (a1, a2) = (1.0, 0.7);
    let c2 = (FROM[0] * FROM[0] + FROM[1] * FROM[1] - a1 * a1 - a2 * a2) / (2.0 * a1 * a2);
    let q2 = f64::acos(c2);
    let q1 = FROM[1].atan2(FROM[0]) - (a2 * q2.sin()).atan2(a1 + a2 * c2);
    v["points"] = json!({"E": {"link": 2}});
    v["constraints"] = json!({
        "seam": {"point": "E", "follows": "line", "from": [FROM[0], FROM[1], 0], "to": [TO[0], TO[1], 0],
                 "components": ["x", "y"]}
    });
    v["independent"] = json!([]);
    v["time_law"] = json!({"law": "quintic", "T": 1.0});
    v["initial"] = json!({"q": [q1, q2], "qd": [0, 0]});
    v["integration"] = json!({"h_s": 1e-3, "t_end_s": 1.2});
    let file = dir.join("timed.json");
    std::fs::write(&file, v.to_string()).unwrap();
    let out_dir = dir.join("out");
    let out = Command::new(env!("CARGO_BIN_EXE_gpme"))
        .args(["simulate", file.to_str().unwrap(), "--out", out_dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));

    let csv = std::fs::read_to_string(out_dir.join("nofriction.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no column {name}"));
    let (ct, cx, cy) = (col("t"), col("E_x"), col("E_y"));
    assert!(header.contains(&"phi_seam_x") && header.contains(&"lambda_seam_y"), "{header:?}");
    let mut rows = 0;
    let mut worst: f64 = 0.0;
    for line in lines {
        let r: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let s = quintic(r[ct]);
        worst = worst
            .max((r[cx] - (FROM[0] + s * (TO[0] - FROM[0]))).abs())
            .max((r[cy] - (FROM[1] + s * (TO[1] - FROM[1]))).abs());
        rows += 1;
    }
    assert_eq!(rows, 1201);
    assert!(worst < 1e-9, "E leaves the line's closed form by {worst} m");
}
