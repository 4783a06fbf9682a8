//! The gpme model library: every model is one `gpme_model!` declaration in its own file under
//! `robots/`, with the provenance of its data, and a data file in `data/` (drives, friction,
//! initial state and integration settings, read by the `gpme` tool).
//!
//! This crate depends on `gpme` only, so a controller can embed a model without the tool.

mod robots {
    pub mod panda;
    pub mod paper_4link;
    pub mod paper_4link_timed;
    pub mod planar_2r;
    pub mod planar_2r_line;
    pub mod puma560;
    pub mod puma560_circle;
    pub mod puma560_line;
}

pub use robots::panda::panda;
pub use robots::paper_4link::paper_4link;
pub use robots::paper_4link_timed::paper_4link_timed;
pub use robots::planar_2r::planar_2r;
pub use robots::planar_2r_line::planar_2r_line;
pub use robots::puma560::puma560;
pub use robots::puma560_circle::puma560_circle;
pub use robots::puma560_line::puma560_line;

pub mod registry;
