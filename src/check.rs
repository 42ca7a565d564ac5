//! `tessera check`: compile shader files and print their info logs.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use tessera_glsl::Stage;

use crate::StageArg;

/// The stage of `path`, from `--stage` or the file extension.
fn stage_of(path: &Path, given: Option<StageArg>) -> Result<Stage, String> {
    match given {
        Some(StageArg::Vert) => Ok(Stage::Vertex),
        Some(StageArg::Frag) => Ok(Stage::Fragment),
        None => match path.extension().and_then(|e| e.to_str()) {
            Some("vert") => Ok(Stage::Vertex),
            Some("frag") => Ok(Stage::Fragment),
            _ => Err(format!(
                "{}: cannot tell the stage from the extension; use --stage vert|frag",
                path.display()
            )),
        },
    }
}

/// Compiles each file and prints `path: ok` or `path: failed` followed by its info log.
pub fn run(stage: Option<StageArg>, files: &[PathBuf]) -> ExitCode {
    let mut all_ok = true;
    for path in files {
        let stage = match stage_of(path, stage) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("{e}");
                all_ok = false;
                continue;
            }
        };
        let source = match std::fs::read(path) {
            Ok(bytes) => String::from_utf8_lossy(&bytes).into_owned(),
            Err(e) => {
                eprintln!("{}: {e}", path.display());
                all_ok = false;
                continue;
            }
        };
        let shader = tessera_glsl::compile(stage, &[&source]);
        println!(
            "{}: {} shader {}",
            path.display(),
            stage,
            if shader.ok { "compiled" } else { "failed" }
        );
        print!("{}", shader.info_log);
        all_ok &= shader.ok;
    }
    if all_ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}
