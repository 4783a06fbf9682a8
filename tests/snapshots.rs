//! Snapshots of every model's generated equations (text and LaTeX), so that any change to a
//! generated term shows up in review. Stored in the repository's `snapshots/`.

macro_rules! snap {
    ($test:ident, $model:ident) => {
        #[test]
        fn $test() {
            let info = &gpme_models::$model::INFO;
            insta::with_settings!({ snapshot_path => "../snapshots", prepend_module_to_snapshot => false }, {
                insta::assert_snapshot!(concat!(stringify!($model), "_equations"), info.equations);
                insta::assert_snapshot!(concat!(stringify!($model), "_latex"), info.equations_latex);
            });
        }
    };
}

snap!(paper_4link_equations, paper_4link);
snap!(puma560_equations, puma560);
snap!(planar_2r_equations, planar_2r);
snap!(panda_equations, panda);

fn ops(info: &gpme::runtime::ModelInfo, function: &str) -> usize {
    info.ops.iter().find(|(name, _)| *name == function).map(|(_, o)| o.total()).unwrap_or(usize::MAX)
}

/// The operation budgets of the speed issue (the snapshots pin the exact counts; this says which
/// of them are goals): sharing of products and sums in the schedule, and points by recursion.
#[test]
fn operation_counts_stay_within_their_budgets() {
    assert!(ops(&gpme_models::paper_4link::INFO, "terms") <= 380);
    assert!(ops(&gpme_models::panda::INFO, "point_flange") <= 700);
    // The goal for the Puma's M, h and g is 600; 550 since the inertias are regrouped (622 with
    // the links' own), held so that it does not grow.
    assert!(ops(&gpme_models::puma560::INFO, "terms") <= 550);
}

/// A stage with friction takes the terms and the joint-force map from one generated function;
/// it is worth having only while the two share work.
#[test]
fn the_terms_and_the_joint_force_map_share_their_work() {
    for info in [&gpme_models::paper_4link::INFO, &gpme_models::puma560::INFO, &gpme_models::panda::INFO] {
        let (terms, map) = (ops(info, "terms"), ops(info, "joint_force_map"));
        let both = ops(info, "terms_and_joint_force_map");
        eprintln!("{}: terms {terms} + joint_force_map {map} = {} -> {both} in one pass", info.name, terms + map);
        assert!(both < terms + map, "{}: {both} against {terms} + {map}", info.name);
    }
}

/// A recorded sample takes the residuals, the constraint Jacobian and both energies from one
/// generated function; it is worth having only while they share work (and a model without it
/// counts `usize::MAX`).
#[test]
fn the_sample_terms_share_their_work() {
    for info in [&gpme_models::paper_4link::INFO, &gpme_models::puma560_circle::INFO, &gpme_models::panda::INFO] {
        let apart: usize = ["constraints", "constraint_jacobian", "kinetic_energy", "potential_energy"]
            .iter()
            .map(|f| ops(info, f))
            .sum();
        let one = ops(info, "sample_terms");
        eprintln!("{}: {apart} apart -> {one} in one pass", info.name);
        assert!(one < apart, "{}: {one} against {apart}", info.name);
    }
}
