//! One module per `gpme` command; `simulate` also serves `check`.

pub mod bench;
pub mod equations;
pub mod eval;
pub mod list;
pub mod patterns;
pub mod simulate;
