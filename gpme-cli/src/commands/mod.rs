//! One module per `gpme` command; `simulate` also serves `check`, and `fastest`
//! runs `check`'s run and judgement at each trial duration; `sweep` runs it for every case of a grid.

pub mod bench;
pub mod equations;
pub mod eval;
pub mod fastest;
pub mod list;
pub mod patterns;
mod progress;
pub mod simulate;
pub mod sweep;
pub mod track;
