//! The gpme model library: every model is one `gpme_model!` declaration in its own file under
//! `robots/`, with the provenance of its data.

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

pub mod analysis;
pub mod bench;
pub mod limits;
pub mod plots;
pub mod registry;
pub mod study;
pub mod tool;
pub mod trajectory;
