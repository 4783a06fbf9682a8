//! Sweeps over a design space (`gpme sweep`): a spec's grid of run-time parameters ([`spec`]),
//! each case run and reduced to one row ([`run`]), the rows written and merged across shards
//! ([`results`]), and the figures drawn from them ([`figures`]). The command itself, with its
//! threads and progress bar, is [`crate::commands::sweep`].

pub mod figures;
pub mod results;
pub mod run;
pub mod spec;
