//! The gpme model library: every model is one `gpme_model!` declaration in its own file under
//! `robots/`, with the provenance of its data, and a data file in `data/` (drives, friction,
//! initial state and integration settings, read by the `gpme` tool).
//!
//! This crate depends on `gpme` only, so a controller can embed a model without the tool.

mod robots {
    pub mod panda;
    pub mod paper_4link;
    pub mod planar_2r;
    pub mod puma560;
}

pub use robots::panda::panda;
pub use robots::paper_4link::paper_4link;
pub use robots::planar_2r::planar_2r;
pub use robots::puma560::puma560;

pub mod registry;
