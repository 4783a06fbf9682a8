//! The compiled models by name, written once: [`ENTRIES`] for listing, [`visit`] for tools that
//! pick a model at run time and need its sizes as constants, [`by_name`] for size-erased use.

use gpme::runtime::eval::{DynModel, Generated};
use gpme::runtime::{Model, ModelInfo};

/// One compiled model: its description and the text of its data file (`models/data/NAME.json`).
#[derive(Debug)]
pub struct Entry {
    pub name: &'static str,
    pub info: &'static ModelInfo,
    pub data_json: &'static str,
}

/// Something to do with a compiled model once its type and sizes are known.
pub trait Visitor {
    type Output;
    fn visit<const N: usize, const M: usize, Mo: Model<N, M> + Default + 'static>(
        self,
        entry: &'static Entry,
    ) -> Self::Output;
}

/// The one list of compiled models: a new model is one line here.
macro_rules! registry {
    ($($name:ident),* $(,)?) => {
        /// Every compiled model, in the order `gpme list` prints them.
        pub static ENTRIES: &[Entry] = &[$(Entry {
            name: stringify!($name),
            info: &crate::$name::INFO,
            data_json: include_str!(concat!("../data/", stringify!($name), ".json")),
        }),*];

        /// Runs `visitor` on the compiled model `name`; `None` when there is none of that name.
        pub fn visit<V: Visitor>(name: &str, visitor: V) -> Option<V::Output> {
            let entry = entry(name)?;
            match name {
                $(stringify!($name) => Some(visitor.visit::<
                    { crate::$name::N },
                    { crate::$name::M },
                    crate::$name::Model,
                >(entry)),)*
                _ => None,
            }
        }
    };
}

registry![paper_4link, puma560, planar_2r, panda, paper_4link_timed, puma560_line, puma560_circle, planar_2r_line];

/// The names of the compiled models, in [`ENTRIES`] order.
pub fn names() -> impl Iterator<Item = &'static str> {
    ENTRIES.iter().map(|e| e.name)
}

/// The entry of the compiled model `name`.
pub fn entry(name: &str) -> Option<&'static Entry> {
    ENTRIES.iter().find(|e| e.name == name)
}

struct Boxed;

impl Visitor for Boxed {
    type Output = Box<dyn DynModel>;
    fn visit<const N: usize, const M: usize, Mo: Model<N, M> + Default + 'static>(
        self,
        _: &'static Entry,
    ) -> Box<dyn DynModel> {
        Box::new(Generated::<Mo, N, M>(Mo::default()))
    }
}

/// A compiled model by name behind [`DynModel`], with its static description.
pub fn by_name(name: &str) -> Option<(Box<dyn DynModel>, &'static ModelInfo)> {
    Some((visit(name, Boxed)?, entry(name)?.info))
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Sizes;

    impl Visitor for Sizes {
        type Output = (usize, usize, &'static str);
        fn visit<const N: usize, const M: usize, Mo: Model<N, M> + Default + 'static>(
            self,
            _: &'static Entry,
        ) -> Self::Output {
            (N, M, Mo::default().info().name)
        }
    }

    #[test]
    fn every_entry_is_visited_as_its_own_model_with_its_own_sizes() {
        assert_eq!(
            names().collect::<Vec<_>>(),
            [
                "paper_4link",
                "puma560",
                "planar_2r",
                "panda",
                "paper_4link_timed",
                "puma560_line",
                "puma560_circle",
                "planar_2r_line"
            ]
        );
        for e in ENTRIES {
            let (n, m, name) = visit(e.name, Sizes).expect("registered");
            assert_eq!(name, e.name);
            assert_eq!((n, m), (e.info.coordinates.len(), e.info.constraints.len()), "{}", e.name);
            assert!(e.data_json.contains(&format!("\"name\": \"{}\"", e.name)), "{}'s data file", e.name);
        }
        assert!(visit("nope", Sizes).is_none());
    }
}
