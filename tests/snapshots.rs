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
