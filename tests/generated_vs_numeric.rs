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
    let n = generated.dof();
    assert_eq!(n, numeric.dof());
    assert_eq!(generated.coordinates(), numeric.coordinates());
    let mut rng = Rng::new(seed);
    let mut worst = 0.0f64;
    for k in 0..states {
        let q = rng.vec(n, -3.0, 3.0);
        let qd = rng.vec(n, -2.0, 2.0);
        let qdd = rng.vec(n, -5.0, 5.0);
        let (g, m) = (generated.evaluate(&q, &qd, &qdd, 0.0), numeric.evaluate(&q, &qd, &qdd, 0.0));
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
}

#[test]
fn puma560_matches_numeric_path() {
    let g = Generated::<_, 6, 0>(gpme_models::puma560::Model::default());
    let worst = compare(&g, &load("puma560.json"), 2, 200);
    eprintln!("puma560: worst relative difference {worst:e}");
}

#[test]
fn planar_2r_matches_numeric_path() {
    let g = Generated::<_, 2, 0>(gpme_models::planar_2r::Model::default());
    let worst = compare(&g, &load("planar_2r.json"), 3, 200);
    eprintln!("planar_2r: worst relative difference {worst:e}");
}

#[test]
fn panda_matches_numeric_path() {
    let g = Generated::<_, 7, 0>(gpme_models::panda::Model::default());
    let worst = compare(&g, &load("panda.json"), 4, 200);
    eprintln!("panda: worst relative difference {worst:e}");
}
