//! One module per `gpme` command; `simulate` also serves `check`, and `fastest`
//! runs `check`'s run and judgement at each trial duration.

pub mod bench;
pub mod equations;
pub mod eval;
pub mod fastest;
pub mod list;
pub mod patterns;
pub mod simulate;
