//! `tessera`: the command-line front of Tessera.
//!
//! - `tessera check [--stage vert|frag] FILE...`: compile shaders, print their info logs;
//!   with `--report [--precision precise|fast|all] [--json]`, link a vertex+fragment pair, a
//!   `.shader_test` or a scene's program and report what it uses and what the JIT makes of it.
//! - `tessera run PATH...`: run the conformance tests found under the paths (piglit
//!   `.shader_test` files and glslparsertests), in parallel, in a worker process that is
//!   restarted when a test kills it (`--no-isolation`: in this process).
//! - `tessera render SCENE [--size WxH] [-o out.png] [--frames N] [--threads N] [--cull on|off]`: render a
//!   scene file, print build and frame times.
//! - `tessera merge FILE... -o OUT`: combine piglit results files (e.g. of shards).
//! - `tessera gallery [--write-docs]`: the gallery alone; with `--write-docs` it refreshes the
//!   tracked `docs/gallery.md` and its images.
//! - `tessera` with no arguments: the bundled default job (every bundled scene rendered into
//!   `out/` with its page `out/gallery.md`, the bundled `.shader_test` suite in
//!   `tests/shader_tests` run); it writes nothing that git tracks.
//!
//! The command modules are thin: the work is done by `tessera-scene` (scenes, rendering, the
//! gallery), `tessera-piglit` (the conformance runner) and the pipeline crates.
//!
//! `run`, `render`, `check` and the default job take `--precision precise|fast`, the JIT's
//! precision tier (default precise; for `render`, the scene's `precision` key unless the flag
//! is given).

mod check;
mod render;
mod report;
mod run;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};
use tessera_engine::Precision;

use tessera_scene::gallery::{self, GalleryOptions};

/// Counts each test's heap (see `tessera_piglit::memory`), so a test over its budget is
/// reported.
#[global_allocator]
static ALLOC: tessera_piglit::memory::CountingAlloc = tessera_piglit::memory::CountingAlloc;

/// The source tree: the bundled scenes, references and shader tests are read from it.
fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A CPU implementation of the OpenGL 2.x shading pipeline.
#[derive(Parser, Debug)]
#[command(
    name = "tessera",
    version,
    about,
    args_conflicts_with_subcommands = true
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Precision tier of the default job (no subcommand): the bundled suite runs with it
    /// (default precise), the gallery's scenes with it in place of their own `precision`.
    #[arg(long, value_enum)]
    precision: Option<PrecisionArg>,
}

/// A switch on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum OnOff {
    /// Enabled.
    On,
    /// Disabled.
    Off,
}

/// A JIT precision tier on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum PrecisionArg {
    /// Within the GLSL precision requirements (the default).
    Precise,
    /// Lower-degree polynomials and fused multiply-adds, for previews and benchmarks.
    Fast,
    /// The fast tier plus the approximations of drafts (PSNR of at least 40 dB).
    Draft,
}

impl From<PrecisionArg> for Precision {
    fn from(p: PrecisionArg) -> Self {
        match p {
            PrecisionArg::Precise => Precision::Precise,
            PrecisionArg::Fast => Precision::Fast,
            PrecisionArg::Draft => Precision::Draft,
        }
    }
}

/// The tiers `tessera check --report` compiles for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum TiersArg {
    /// The precise tier.
    Precise,
    /// The fast tier.
    Fast,
    /// The draft tier.
    Draft,
    /// All three, side by side.
    All,
}

impl TiersArg {
    /// The tiers, most accurate first.
    pub fn tiers(self) -> Vec<Precision> {
        match self {
            TiersArg::Precise => vec![Precision::Precise],
            TiersArg::Fast => vec![Precision::Fast],
            TiersArg::Draft => vec![Precision::Draft],
            TiersArg::All => Precision::ALL.to_vec(),
        }
    }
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
    /// Compile shader files and print each info log; exit status 1 if any fails. With
    /// --report, link them and report what the program uses and what the JIT generates.
    Check {
        /// Stage of every file (default: from the extension, `.vert` or `.frag`).
        #[arg(long, value_enum, conflicts_with = "report")]
        stage: Option<StageArg>,
        /// Link and report, per program: packed uniforms, varyings, attributes, built-ins,
        /// samplers, early depth, and CLIF instructions per fragment and per vertex. FILES is
        /// a vertex+fragment pair, a `.shader_test` or a scene `.toml`.
        #[arg(long)]
        report: bool,
        /// The JIT tiers to report (default: all, side by side).
        #[arg(long, value_enum, requires = "report")]
        precision: Option<TiersArg>,
        /// The report as JSON.
        #[arg(long, requires = "report")]
        json: bool,
        /// Shader source files (or, with --report, a `.shader_test` or a scene file).
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// Run the conformance tests found under the paths: piglit .shader_test files (as
    /// shader_runner runs them) and glslparsertest .vert/.frag files.
    Run {
        /// Files or directories.
        #[arg(required = true)]
        paths: Vec<PathBuf>,
        /// Suite root: test names, shards and expectation paths are relative to it
        /// (default: the directory above `tests/` or `generated_tests/` on the first path).
        #[arg(long)]
        root: Option<PathBuf>,
        /// Worker threads (default: one per CPU).
        #[arg(short, long)]
        jobs: Option<usize>,
        /// Per-test timeout in seconds; a test over it is reported and the run goes on.
        #[arg(long, default_value_t = 10.0)]
        timeout: f64,
        /// Per-test heap budget in MiB for tests without `rlimit` in [require].
        #[arg(long, default_value_t = 2048)]
        memory_budget: u64,
        /// Run only shard K of N (by a stable hash of the path), e.g. `--shard 2/8`.
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
        /// Known results (`path,status # reason` lines): the exit status is 0 exactly when
        /// the run matches them.
        #[arg(long, value_name = "FILE")]
        expect: Option<PathBuf>,
        /// With --expect: accept skips of tests the file does not list (by default a skip
        /// must be listed, so a pass that turns into a skip is a difference).
        #[arg(long, requires = "expect")]
        allow_unlisted_skips: bool,
        /// Write an expectation file of this run's non-passing results (reasons kept from
        /// --expect where it lists the test).
        #[arg(long, value_name = "FILE")]
        write_expect: Option<PathBuf>,
        /// Write piglit's results JSON (readable by `piglit summary`).
        #[arg(long, value_name = "FILE")]
        results: Option<PathBuf>,
        /// Write JUnit XML.
        #[arg(long, value_name = "FILE")]
        junit: Option<PathBuf>,
        /// Write, for each failing probe, a PNG of the frame and one marking the bad pixels.
        #[arg(long, value_name = "DIR")]
        save_failures: Option<PathBuf>,
        /// Only one kind of test.
        #[arg(long, value_enum)]
        only: Option<KindArg>,
        /// Print each failure's full log (compile logs, every failed probe, GL errors).
        #[arg(short, long)]
        verbose: bool,
        /// No progress bar or progress lines.
        #[arg(short, long)]
        quiet: bool,
        /// Print where the time went (parse, compile and link, draws, probes), summed over
        /// the tests.
        #[arg(long)]
        profile: bool,
        /// The JIT's precision tier; recorded in the results file and the summary line.
        #[arg(long, value_enum, default_value_t = PrecisionArg::Precise)]
        precision: PrecisionArg,
        /// The approximations to make in place of the tier's: a comma-separated list of knob
        /// names (see docs/accuracy.md), or `none`; recorded in the summary line.
        #[arg(long, value_name = "LIST")]
        knobs: Option<tessera_engine::Knobs>,
        /// Add each test's program report (what `tessera check --report` prints, for the
        /// run's tier) to the results file.
        #[arg(long, requires = "results")]
        report: bool,
        /// Run the tests in this process, as threads only: faster to start and simpler to
        /// debug, but an abort, stack overflow or fault in one test ends the whole run (by
        /// default they run in a worker process, and such a test is recorded as `crash`).
        #[arg(long)]
        no_isolation: bool,
    },
    /// The worker process of `tessera run` (reads its tests on stdin, writes results on
    /// stdout); not for direct use.
    #[command(name = "__worker", hide = true)]
    Worker,
    /// Render a scene file (see docs/scenes.md) to a PNG; with --frames, time the frames.
    Render {
        /// The scene file (`.toml`).
        scene: PathBuf,
        /// Framebuffer size WxH (default: the scene's `size`).
        #[arg(long, value_name = "WxH")]
        size: Option<String>,
        /// The PNG to write (default: <scene name>.png).
        #[arg(short, long, value_name = "FILE")]
        output: Option<PathBuf>,
        /// Timed frames after one warm-up; prints build and frame times.
        #[arg(long, value_name = "N")]
        frames: Option<u32>,
        /// Rasterizer threads (default: one per CPU).
        #[arg(long, value_name = "N")]
        threads: Option<usize>,
        /// The JIT's precision tier (default: the scene's `precision`, else precise).
        #[arg(long, value_enum)]
        precision: Option<PrecisionArg>,
        /// Culling of static geometry before vertex shading (the mesh is drawn from buffer
        /// objects either way; images are identical).
        #[arg(long, value_enum, default_value = "on")]
        cull: OnOff,
        /// The approximations to make in place of the tier's: a comma-separated list of knob
        /// names (see docs/accuracy.md), or `none`.
        #[arg(long, value_name = "LIST")]
        knobs: Option<tessera_engine::Knobs>,
    },
    /// Render every bundled scene into out/ with the page out/gallery.md, comparing each with
    /// the llvmpipe reference image (the default job's first half).
    Gallery {
        /// Write the tracked page docs/gallery.md and its images in docs/gallery/ instead.
        #[arg(long)]
        write_docs: bool,
        /// The JIT's precision tier for every scene (default: each scene's own).
        #[arg(long, value_enum)]
        precision: Option<PrecisionArg>,
    },
    /// Combine piglit results files (e.g. the shards of one run) into one.
    Merge {
        /// Results files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// The merged file.
        #[arg(short, long, value_name = "FILE")]
        output: PathBuf,
    },
}

/// A kind of conformance test.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum KindArg {
    /// piglit `.shader_test` files.
    ShaderTest,
    /// glslparsertest `.vert` / `.frag` files.
    GlslParser,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Some(Command::Check {
            stage,
            report,
            precision,
            json,
            files,
        }) => {
            if report {
                report::cli(&files, precision.unwrap_or(TiersArg::All).tiers(), json)
            } else {
                check::run(stage, &files)
            }
        }
        Some(Command::Run {
            paths,
            root,
            jobs,
            timeout,
            memory_budget,
            shard,
            expect,
            allow_unlisted_skips,
            write_expect,
            results,
            junit,
            save_failures,
            only,
            verbose,
            quiet,
            profile,
            precision,
            knobs,
            report,
            no_isolation,
        }) => run::run(run::RunArgs {
            paths,
            root,
            jobs,
            timeout,
            memory_budget_mib: memory_budget,
            shard,
            expect,
            allow_unlisted_skips,
            write_expect,
            results,
            junit,
            save_failures,
            only: only.map(|k| match k {
                KindArg::ShaderTest => tessera_piglit::Kind::ShaderTest,
                KindArg::GlslParser => tessera_piglit::Kind::GlslParser,
            }),
            verbose,
            quiet,
            profile,
            precision: precision.into(),
            knobs,
            report,
            no_isolation,
        }),
        Some(Command::Worker) => match tessera_piglit::supervise::worker_main() {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("tessera __worker: {e}");
                ExitCode::from(2)
            }
        },
        Some(Command::Merge { files, output }) => run::merge(&files, &output),
        Some(Command::Render {
            scene,
            size,
            output,
            frames,
            threads,
            precision,
            cull,
            knobs,
        }) => render::run(
            &scene,
            size.as_deref(),
            output.as_deref(),
            tessera_scene::render::RenderOptions {
                size: None,
                frames: frames.unwrap_or(0),
                threads,
                precision: precision.map(Precision::from),
                cull: Some(cull == OnOff::On),
                knobs,
            },
        ),
        Some(Command::Gallery {
            write_docs,
            precision,
        }) => {
            let opts = if write_docs {
                GalleryOptions::docs(&repo())
            } else {
                GalleryOptions::default_job(&repo())
            };
            gallery_status(opts, precision.map(Precision::from))
        }
        None => {
            // The gallery renders every bundled scene; a scene that fails is reported by it
            // and the suite still runs.
            let precision = cli.precision.map(Precision::from);
            let gallery = gallery_status(GalleryOptions::default_job(&repo()), precision);
            let suite = run::run(run::RunArgs {
                precision: precision.unwrap_or_default(),
                ..run::RunArgs::bundled(repo().join("tests/shader_tests"))
            });
            if gallery == ExitCode::SUCCESS {
                suite
            } else {
                gallery
            }
        }
    }
}

/// Runs the gallery with `opts` (every scene in place of its own tier when `precision` is
/// given); failure when it could not start or a scene failed (the gallery names each).
fn gallery_status(opts: Result<GalleryOptions, String>, precision: Option<Precision>) -> ExitCode {
    match opts.and_then(|opts| gallery::run(&GalleryOptions { precision, ..opts })) {
        Err(e) => {
            eprintln!("tessera: gallery: {e}");
            ExitCode::FAILURE
        }
        Ok(g) if !g.failures.is_empty() => ExitCode::FAILURE,
        Ok(_) => ExitCode::SUCCESS,
    }
}
