//! The `gpme` tool as a library: one module per command under [`commands`], and what they share:
//! the model-file loader ([`model_file`]), the choice of a compiled model or a model file
//! ([`select`]), the paper's study ([`study`]), runs with their sizes erased ([`trajectory`]), a timed model's law at run time ([`time_law`]),
//! their analyses ([`analysis`], [`modes`], [`limits`]), and what is written ([`report`], [`output`],
//! [`plots`]). `main.rs` only calls [`cli::main`].

pub mod analysis;
pub mod cli;
pub mod commands;
pub mod fft;
pub mod limits;
pub mod model_file;
pub mod modes;
pub mod names;
pub mod output;
pub mod plots;
pub mod report;
pub mod rng;
pub mod select;
pub mod study;
pub mod sweep;
pub mod time_law;
pub mod tracking;
pub mod trajectory;

/// A failure of the tool: one readable line (the CLI prints it and exits with 2).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ToolError(pub String);

impl std::fmt::Display for ToolError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ToolError {}

/// `Err(ToolError(msg))`.
pub fn fail<T>(msg: impl Into<String>) -> Result<T, ToolError> {
    Err(ToolError(msg.into()))
}
