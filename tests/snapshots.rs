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
    // the links' own), 549 since sums that sharing leaves equal up to sign are computed once,
    // 535 since a sum reads a scheduled two-term sum it holds; held so that it does not grow.
    assert!(ops(&gpme_models::puma560::INFO, "terms") <= 535);
}

/// A stage with friction takes the terms and the normal-force map from one generated function;
/// it is worth having only while the two share work (the map is part of `joint_force_map`).
#[test]
fn the_terms_and_the_normal_force_map_share_their_work() {
    for info in [&gpme_models::paper_4link::INFO, &gpme_models::puma560::INFO, &gpme_models::panda::INFO] {
        let (terms, map) = (ops(info, "terms"), ops(info, "joint_force_map"));
        let both = ops(info, "terms_and_normal_force_map");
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

/// A stage takes eq. (12) projected onto the split from one generated function with the terms;
/// it is worth having only while the projection costs fewer operations there than the
/// runtime's numeric projection of the same sizes does (LU of `K_dc`, `M + n` solves for
/// `K_dc^-1` and `D`, then `M T`, `T' M T` and `T' M` at the dependent columns).
#[test]
fn the_generated_projection_costs_less_than_the_numeric_one() {
    let numeric = |n_all: usize, m: usize| -> usize {
        let n = n_all - m;
        let lu: usize = (0..m).map(|k| (m - k - 1) * (1 + 2 * (m - k - 1))).sum::<usize>() + m;
        let solve = 2 * m * m - m;
        lu + (m + n) * solve + n_all * n * 2 * m + n * (n + 1) * m + n * m * 2 * m
    };
    let models = [
        (&gpme_models::paper_4link::INFO, 4, 2),
        (&gpme_models::paper_4link_timed::INFO, 4, 3),
        (&gpme_models::planar_2r_line::INFO, 2, 2),
    ];
    for (info, n_all, m) in models {
        let extra = ops(info, "projected_terms").saturating_sub(ops(info, "terms"));
        let with_map =
            ops(info, "projected_terms_and_normal_force_map").saturating_sub(ops(info, "terms_and_normal_force_map"));
        let by_runtime = numeric(n_all, m);
        eprintln!("{}: the projection adds {extra} (with the map {with_map}); numerically {by_runtime}", info.name);
        assert!(extra < by_runtime && with_map < by_runtime, "{}: {extra}, {with_map} against {by_runtime}", info.name);
    }
}
