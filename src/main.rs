//! The `pnp-sketch` binary: parses the command line (see `cli.rs`) and either
//! runs a headless command or starts the editor.

mod cli;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    cli::run(cli::Cli::parse())
}

/// Starts the editor on `file` (or on the example drawing) and waits for its
/// window to close.
#[cfg(feature = "gui")]
fn start_editor(file: Option<PathBuf>) -> ExitCode {
    match pnp_sketch::app::run(file) {
        Ok(()) => ExitCode::SUCCESS,
        Err(line) => {
            eprintln!("pnp-sketch: {line}");
            ExitCode::FAILURE
        }
    }
}

/// Without the `gui` feature there is no editor.
#[cfg(not(feature = "gui"))]
fn start_editor(file: Option<PathBuf>) -> ExitCode {
    let _ = file;
    eprintln!(
        "pnp-sketch: built without the editor (cargo feature `gui`); use `pnp-sketch refine` or `pnp-sketch render`"
    );
    ExitCode::from(2)
}
