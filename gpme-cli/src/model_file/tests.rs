//! Model files: every shipped file loads, and every class of bad file is refused with the JSON
//! path and what to write instead (one row per case).

use serde_json::{json, Value};

use super::{FrictionChoice, ModelFile};

const PAPER: &str = include_str!("../../../models/data/paper_4link.json");

fn paper() -> Value {
    serde_json::from_str(PAPER).unwrap()
}

/// Sets `value` at a slash-separated `path` of `v` (`None` removes the key).
fn with(mut v: Value, path: &str, value: Option<Value>) -> Value {
    let (parent, last) = path.rsplit_once('/').unwrap_or(("", path));
    let mut node = &mut v;
    for key in parent.split('/').filter(|k| !k.is_empty()) {
        node = match key.parse::<usize>() {
            Ok(i) => &mut node[i],
            Err(_) => &mut node[key],
        };
    }
    match (value, last.parse::<usize>()) {
        (Some(x), Ok(i)) if i == node.as_array().map_or(0, Vec::len) => node.as_array_mut().unwrap().push(x),
        (Some(x), Ok(i)) => node[i] = x,
        (Some(x), Err(_)) => node[last] = x,
        (None, _) => {
            node.as_object_mut().unwrap().shift_remove(last);
        }
    }
    v
}

#[test]
fn every_shipped_model_file_loads() {
    for e in gpme_models::registry::ENTRIES {
        let f = ModelFile::parse(e.data_json).unwrap_or_else(|err| panic!("{}: {err}", e.name));
        let m = f.numeric_model().unwrap();
        assert_eq!(m.coordinates, e.info.coordinates, "{}", e.name);
        assert_eq!(m.constraints.len(), e.info.constraints.len(), "{}", e.name);
        assert_eq!(f.ranges(), e.info.ranges, "{}: the data file and the declaration give the same travel", e.name);
    }
}

#[test]
fn the_paper_file_gives_the_papers_settings() {
    let f = ModelFile::parse(PAPER).unwrap();
    let s = f.setup::<4>().unwrap();
    assert_eq!((s.settings.h, s.settings.t_end), (1e-4, 1.0));
    assert_eq!(s.cases, Some(FrictionChoice::Both));
    let l = s.lugre.unwrap();
    assert_eq!([l[0].lever, l[3].lever], [0.025, 1.0]);
    assert_eq!(s.drives[0], gpme::runtime::Drive::Constant(20.0));
    assert!(f.setup::<3>().is_err());
}

#[test]
fn bad_files_name_the_path_and_the_fix() {
    let p = paper;
    let cases: Vec<(&str, Value, &str)> = vec![
        (
            "unknown key",
            with(p(), "joints/0/masss", Some(json!(1.0))),
            "joints[0].masss: unknown field `masss`, expected one of `type`",
        ),
        ("unknown top key", with(p(), "gravty", Some(json!([0, 0, -9.81]))), "unknown field `gravty`"),
        ("wrong type", with(p(), "joints/1/mass", Some(json!("3"))), "joints[1].mass: invalid type: string"),
        (
            "bad enum",
            with(p(), "joints/1/type", Some(json!("spherical"))),
            "joints[1].type: unknown variant `spherical`",
        ),
        ("short vector", with(p(), "gravity", Some(json!([0, 0]))), "gravity: invalid length 2"),
        ("negative mass", with(p(), "joints/2/mass", Some(json!(-3.0))), "joints[2].mass: must be >= 0"),
        ("negative inertia", with(p(), "joints/2/inertia/xx", Some(json!(-1.0))), "joints[2].inertia.xx: must be >= 0"),
        ("both angle keys", with(p(), "joints/0/alpha", Some(json!(1.0))), "has both `alpha` and `alpha_deg`"),
        (
            "revolute without name",
            with(p(), "joints/0/theta", Some(json!(0.5))),
            "a revolute joint's `theta` is its coordinate's name",
        ),
        (
            "prismatic theta name",
            with(with(p(), "joints/3/theta_deg", None), "joints/3/theta", Some(json!("q"))),
            "joints[3].theta: a prismatic joint's `theta` is an angle",
        ),
        (
            "coordinate mismatch",
            with(p(), "coordinates/1", Some(json!("psi9"))),
            "joints[1]: moves `psi2`, but coordinate 1 is `psi9`",
        ),
        (
            "coordinates too long",
            with(p(), "coordinates/4", Some(json!("q5"))),
            "coordinates: has 5 entries, the model has 4 joints",
        ),
        ("point link", with(p(), "points/E/link", Some(json!(5))), "points.E.link: must be 1 to 4, not 5"),
        (
            "independent twice",
            with(p(), "independent", Some(json!(["psi1", "psi1"]))),
            "independent[1]: `psi1` is listed twice",
        ),
        (
            "independent unknown",
            with(p(), "independent/1", Some(json!("psi33"))),
            "independent[1]: `psi33` is not a coordinate; did you mean `psi3`?",
        ),
        ("independent count", with(p(), "independent", Some(json!(["psi1"]))), "leave 2 independent, but 1 are listed"),
        (
            "dependent wrong",
            with(p(), "dependent", Some(json!(["psi1", "z4"]))),
            "dependent: must be the coordinates that are not independent: [psi2, z4]",
        ),
        ("bad equation", with(p(), "constraints/height", Some(json!("z_E - = 0"))), "constraints.height:"),
        (
            "drive joint",
            with(p(), "drives/joint9", Some(json!({"kind": "constant", "torque_Nm": 1.0}))),
            "drives.joint9: name a joint: `joint1` to `joint4`",
        ),
        (
            "drive unit",
            with(p(), "drives/joint1", Some(json!({"kind": "constant", "force_N": 1.0}))),
            "drives.joint1.force_N: this joint is Revolute: write `torque_Nm`",
        ),
        (
            "malformed damping",
            with(p(), "drives/joint3/damping", Some(json!("lots"))),
            "drives.joint3.damping: invalid type: string",
        ),
        (
            "negative damping",
            with(p(), "drives/joint3/damping", Some(json!(-1.0))),
            "drives.joint3.damping: must be >= 0",
        ),
        (
            "spring without target",
            with(p(), "drives/joint3/target", None),
            "drives.joint3: a spring drive needs a `target` profile",
        ),
        (
            "ramp backwards",
            with(p(), "drives/joint3/target/t_end_s", Some(json!(0.0))),
            "drives.joint3.target.t_end_s: must be after t_start_s",
        ),
        (
            "profile key",
            with(p(), "drives/joint3/target/value", Some(json!(1.0))),
            "drives.joint3.target.value: a `CosineRamp` profile has no `value`",
        ),
        (
            "friction length",
            with(p(), "friction_lugre/mu_s", Some(json!([0.1, 0.1]))),
            "friction_lugre.mu_s: has 2 entries, the model has 4 joints",
        ),
        (
            "negative sigma",
            with(p(), "friction_lugre/sigma0/1", Some(json!(-2.5))),
            "friction_lugre.sigma0[1]: must be >= 0",
        ),
        (
            "zero stribeck",
            with(p(), "friction_lugre/stribeck_velocity/0", Some(json!(0.0))),
            "friction_lugre.stribeck_velocity[0]: must be > 0",
        ),
        (
            "missing diameter",
            with(p(), "friction_lugre/joint_diameter_m/1", Some(Value::Null)),
            "friction_lugre.joint_diameter_m[1]: a revolute joint's friction torque is mu f_n d / 2",
        ),
        (
            "negative diameter",
            with(p(), "friction_lugre/joint_diameter_m/1", Some(json!(-0.05))),
            "friction_lugre.joint_diameter_m[1]: must be > 0",
        ),
        (
            "prismatic diameter",
            with(p(), "friction_lugre/joint_diameter_m/3", Some(json!(0.05))),
            "a prismatic joint has no diameter (eq. 8.2): write null",
        ),
        ("malformed step", with(p(), "integration/h_s", Some(json!("1e-4"))), "integration.h_s: invalid type: string"),
        ("negative step", with(p(), "integration/h_s", Some(json!(-1e-4))), "integration.h_s: must be > 0"),
        (
            "step over run",
            with(p(), "integration/h_s", Some(json!(2.0))),
            "integration.h_s: 2 s is longer than the run (1 s)",
        ),
        (
            "method",
            with(p(), "integration/method", Some(json!("euler"))),
            "integration.method: `euler`: only \"RK4, fixed step\" is available",
        ),
        (
            "stabilisation",
            with(p(), "integration/stabilisation", Some(json!("magic"))),
            "integration.stabilisation: unknown variant `magic`",
        ),
        (
            "case twice",
            with(p(), "integration/cases/1", Some(json!("without friction"))),
            "integration.cases[1]: is listed twice",
        ),
        (
            "case without data",
            with(with(p(), "friction_lugre", None), "integration/cases", Some(json!(["with friction"]))),
            "integration.cases[0]: there is no `friction_lugre` section",
        ),
        (
            "initial length",
            with(p(), "initial/q", Some(json!([0.0, 4.7]))),
            "initial.q: has 2 entries, the model has 4 joints",
        ),
        (
            "range backwards",
            with(p(), "joints/3/range", Some(json!([0.4, 0.0]))),
            "joints[3].range: write [min, max] with min < max",
        ),
        (
            "range in degrees on a slider",
            with(with(p(), "joints/3/range", None), "joints/3/range_deg", Some(json!([0, 10]))),
            "joints[3].range_deg: a prismatic joint's travel is in m",
        ),
        ("no joints", with(p(), "joints", Some(json!([]))), "joints: a model needs at least one joint"),
    ];
    assert_refused(cases);
}

#[test]
fn a_repeated_key_is_an_error_not_the_last_one_wins() {
    let text = PAPER.replacen("\"points\": {", "\"points\": {\n  \"E\": {\"link\": 1},", 1);
    let err = ModelFile::parse(&text).unwrap_err().to_string();
    assert!(err.contains("points: `E` appears twice: keep one"), "{err}");
    let text = PAPER.replacen("\"name\": \"paper_4link\",", "\"name\": \"a\", \"name\": \"b\",", 1);
    let err = ModelFile::parse(&text).unwrap_err().to_string();
    assert!(err.contains("duplicate field `name`"), "{err}");
}

/// Every case is refused in one line that contains its expected text.
pub(super) fn assert_refused(cases: Vec<(&str, Value, &str)>) {
    let mut wrong = Vec::new();
    for (what, v, expect) in cases {
        match ModelFile::parse(&v.to_string()) {
            Ok(_) => wrong.push(format!("{what}: accepted, expected `{expect}`")),
            Err(e) if !e.to_string().contains(expect) || e.to_string().contains('\n') => {
                wrong.push(format!("{what}: got `{e}`, expected `{expect}`"))
            }
            Err(_) => {}
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
