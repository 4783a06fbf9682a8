//! `gpme`: the reference dynamics of the model library, from the command line.

fn main() -> std::process::ExitCode {
    gpme_cli::cli::main()
}
