//! `tessera`: the command-line front of Tessera.
//!
//! - `tessera check [--stage vert|frag] FILE...`: compile shaders, print their info logs.
//! - `tessera run PATH...`: run the conformance tests found under the paths.
//! - `tessera` with no arguments: the bundled default job.

mod check;
mod run;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

/// A CPU implementation of the OpenGL 2.x shading pipeline.
#[derive(Parser, Debug)]
#[command(name = "tessera", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

/// The pipeline stage of a shader file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum StageArg {
    /// Vertex shader.
    Vert,
    /// Fragment shader.
    Frag,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Compile shader files and print each info log; exit status 1 if any fails.
    Check {
        /// Stage of every file (default: from the extension, `.vert` or `.frag`).
        #[arg(long, value_enum)]
        stage: Option<StageArg>,
        /// Shader source files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// Run the conformance tests (piglit glslparsertest files) found under the paths.
    Run {
        /// Files or directories.
        #[arg(required = true)]
        paths: Vec<PathBuf>,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Some(Command::Check { stage, files }) => check::run(stage, &files),
        Some(Command::Run { paths }) => run::run(&paths),
        None => check::run(None, &bundled_shaders()),
    }
}

/// The tutorial shaders shipped in the repository.
fn bundled_shaders() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("shaders/tutorial");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| matches!(p.extension().and_then(|e| e.to_str()), Some("vert" | "frag")))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}
