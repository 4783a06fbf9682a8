//! The models by name, behind [`DynModel`], for tools that pick a model at run time.

use gpme::runtime::eval::{DynModel, Generated};
use gpme::runtime::ModelInfo;

/// Names of the compiled models, in the order `gpme list` prints them.
pub const NAMES: [&str; 4] = ["paper_4link", "puma560", "planar_2r", "panda"];

/// A compiled model by name, with its static description.
pub fn by_name(name: &str) -> Option<(Box<dyn DynModel>, &'static ModelInfo)> {
    Some(match name {
        "paper_4link" => {
            (Box::new(Generated::<_, 4, 2>(crate::paper_4link::Model::default())), &crate::paper_4link::INFO)
        }
        "puma560" => (Box::new(Generated::<_, 6, 0>(crate::puma560::Model::default())), &crate::puma560::INFO),
        "planar_2r" => (Box::new(Generated::<_, 2, 0>(crate::planar_2r::Model::default())), &crate::planar_2r::INFO),
        "panda" => (Box::new(Generated::<_, 7, 0>(crate::panda::Model::default())), &crate::panda::INFO),
        _ => return None,
    })
}

/// The model's data file in `models/data`, for the numeric path.
pub fn data_json(name: &str) -> Option<&'static str> {
    Some(match name {
        "paper_4link" => include_str!("../data/paper_4link.json"),
        "puma560" => include_str!("../data/puma560.json"),
        "planar_2r" => include_str!("../data/planar_2r.json"),
        "panda" => include_str!("../data/panda.json"),
        _ => return None,
    })
}
