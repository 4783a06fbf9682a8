//! Generated code against the independent numeric path, on seeded random states.

use gpme::runtime::eval::{DynModel, Evaluation, Generated};
use gpme::runtime::numeric::NumericModel;
use gpme_cli::model_file::ModelFile;
use gpme_tests::{data_file, rel_diff, Rng};

fn flat(m: &[Vec<f64>]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

fn fields(e: &Evaluation) -> Vec<(&'static str, Vec<f64>)> {
    vec![
        ("mass_matrix", flat(&e.mass_matrix)),
        ("coriolis", e.coriolis.clone()),
        ("gravity", e.gravity.clone()),
        ("tip", e.tip.to_vec()),
        ("tip_jacobian", flat(&e.tip_jacobian)),
        ("tip_drift", e.tip_drift.to_vec()),
        ("constraint_jacobian", flat(&e.constraint_jacobian)),
        ("constraint_bias", e.constraint_bias.clone()),
        ("joint_torques", e.joint_torques.clone()),
        ("joint_normal_forces", e.joint_normal_forces.clone()),
        ("energies", vec![e.kinetic_energy, e.potential_energy]),
    ]
}

/// Compares on `states` random states; returns the worst relative difference seen.
fn compare(generated: &dyn DynModel, numeric: &dyn DynModel, seed: u64, states: usize) -> f64 {
    compare_at(generated, numeric, seed, states, 0.0)
}

/// As [`compare`], at time `t` (inside a timed model's motion, where `s, s', s''` are not zero).
fn compare_at(generated: &dyn DynModel, numeric: &dyn DynModel, seed: u64, states: usize, t: f64) -> f64 {
    let n = generated.dof();
    assert_eq!(n, numeric.dof());
    assert_eq!(generated.coordinates(), numeric.coordinates());
    let mut rng = Rng::new(seed);
    let mut worst = 0.0f64;
    for k in 0..states {
        let q = rng.vec(n, -3.0, 3.0);
        let qd = rng.vec(n, -2.0, 2.0);
        let qdd = rng.vec(n, -5.0, 5.0);
        let (g, m) = (generated.evaluate(&q, &qd, &qdd, t), numeric.evaluate(&q, &qd, &qdd, t));
        for ((name, a), (_, b)) in fields(&g).into_iter().zip(fields(&m)) {
            let d = rel_diff(&a, &b);
            assert!(
                d < 1e-10,
                "{}: state {k} ({q:?}, {qd:?}, {qdd:?}): {name} differs by {d:e}\n generated {a:?}\n numeric   {b:?}",
                generated.name()
            );
            worst = worst.max(d);
        }
    }
    worst
}

fn load(file: &str) -> NumericModel {
    let text = std::fs::read_to_string(data_file(file)).unwrap();
    ModelFile::parse(&text).unwrap().numeric_model().unwrap()
}

#[test]
fn paper_4link_matches_numeric_path() {
    let g = Generated::<_, 4, 2>(gpme_models::paper_4link::Model::default());
    let worst = compare(&g, &load("paper_4link.json"), 1, 200);
    eprintln!("paper_4link: worst relative difference {worst:e}");
    // `compare` fails on the first field that differs; the worst difference is bounded here too.
    assert!(worst < 1e-10, "{worst:e}");
}

#[test]
fn puma560_matches_numeric_path() {
    let g = Generated::<_, 6, 0>(gpme_models::puma560::Model::default());
    let worst = compare(&g, &load("puma560.json"), 2, 200);
    eprintln!("puma560: worst relative difference {worst:e}");
    // `compare` fails on the first field that differs; the worst difference is bounded here too.
    assert!(worst < 1e-10, "{worst:e}");
}

#[test]
fn planar_2r_matches_numeric_path() {
    let g = Generated::<_, 2, 0>(gpme_models::planar_2r::Model::default());
    let worst = compare(&g, &load("planar_2r.json"), 3, 200);
    eprintln!("planar_2r: worst relative difference {worst:e}");
    // `compare` fails on the first field that differs; the worst difference is bounded here too.
    assert!(worst < 1e-10, "{worst:e}");
}

#[test]
fn panda_matches_numeric_path() {
    let g = Generated::<_, 7, 0>(gpme_models::panda::Model::default());
    let worst = compare(&g, &load("panda.json"), 4, 200);
    eprintln!("panda: worst relative difference {worst:e}");
    // `compare` fails on the first field that differs; the worst difference is bounded here too.
    assert!(worst < 1e-10, "{worst:e}");
}

/// The task models of the library against their data files, whose patterns the numeric path
/// lowers through its own (text) scalar: at a time inside each motion, and at rest after it.
#[test]
fn task_models_match_numeric_path() {
    use gpme_models::{paper_4link_timed, planar_2r_line, puma560_circle, puma560_line};
    for t in [0.37, 5.0] {
        let worst = [
            compare_at(&Generated::<_, 2, 2>(planar_2r_line::Model::default()), &load("planar_2r_line.json"), 5, 50, t),
            compare_at(
                &Generated::<_, 4, 3>(paper_4link_timed::Model::default()),
                &load("paper_4link_timed.json"),
                6,
                50,
                t,
            ),
            compare_at(&Generated::<_, 6, 5>(puma560_line::Model::default()), &load("puma560_line.json"), 7, 50, t),
            compare_at(&Generated::<_, 6, 5>(puma560_circle::Model::default()), &load("puma560_circle.json"), 8, 50, t),
        ];
        eprintln!("task models at t = {t}: worst relative differences {worst:?}");
        assert!(worst.iter().all(|w| *w < 1e-10), "{worst:?}");
    }
}
