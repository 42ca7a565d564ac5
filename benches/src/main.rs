//! `tessera-bench`: the side-by-side comparison of Tessera with Mesa's llvmpipe and lavapipe.
//!
//! ```text
//! cargo build --release && cargo run --release -p tessera-bench -- compare [--quick]
//!     [--threads 1,2] [--out docs/benchmarks.md] [--json FILE] [--no-suite]
//!     [--only GROUP,...]
//! ```
//!
//! Each thread count runs in a child process (`compare-phase`), because Mesa takes
//! `LP_NUM_THREADS` once per process; the piglit suite comparison runs last, with 2 jobs.
//! The report (Markdown, a PNG chart next to it, and the raw JSON) is written at the end;
//! `tessera-bench report --json FILE` rewrites it from saved results.
//! Mesa is needed at run time only: `apt-get install -y libegl1 libgl1-mesa-dri libegl-mesa0
//! mesa-vulkan-drivers piglit`; without it, the missing renderers are named in the report.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use clap::{Parser, Subcommand};
use tessera_bench::accuracy::{
    self,
    trade::{TimingConfig, TradeEffort},
};
use tessera_bench::compare::report::{self, Comparison};
use tessera_bench::compare::{self, suite, Effort, PhaseResult};
use tessera_bench::scene::TutorialSet;

#[derive(Parser, Debug)]
#[command(name = "tessera-bench")]
struct Cli {
    #[command(subcommand)]
    command: Cmd,
}

#[derive(Subcommand, Debug)]
enum Cmd {
    /// Run the comparison and write the report.
    Compare {
        /// Fewer rounds, no 1920x1080 scenes, a suite sample only (under 2 minutes).
        #[arg(long)]
        quick: bool,
        /// Thread counts, comma-separated.
        #[arg(long, default_value = "1,2", value_delimiter = ',')]
        threads: Vec<usize>,
        /// The Markdown report (the chart is written beside it as a PNG).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Also write the raw results here.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Skip the piglit suite comparison.
        #[arg(long)]
        no_suite: bool,
        /// Directory holding the tutorial scene files (NAME.toml).
        #[arg(long, default_value_os_t = TutorialSet::default_dir())]
        tutorial: PathBuf,
        /// Only these workload groups (build, fill, scenes-256, scenes-1080, vertex, cull),
        /// comma-separated; all by default.
        #[arg(long, value_delimiter = ',')]
        only: Vec<String>,
    },
    /// Rewrite the report (Markdown and chart) from the JSON a `compare --json` run saved.
    Report {
        /// The saved results.
        #[arg(long)]
        json: PathBuf,
        /// The Markdown report (the chart is written beside it as a PNG).
        #[arg(long, default_value = "docs/benchmarks.md")]
        out: PathBuf,
    },
    /// Measure the precision tiers (built-in errors, the scenes' speed/error trade, piglit
    /// counts) and write docs/accuracy.md, docs/accuracy.json and docs/accuracy.png.
    Accuracy {
        /// Fewer samples, small frames, no piglit run (under a minute).
        #[arg(long)]
        quick: bool,
        /// Skip the tutorial scenes.
        #[arg(long)]
        no_trade: bool,
        /// Skip the piglit runs.
        #[arg(long)]
        no_piglit: bool,
        /// The Markdown report (JSON and plot beside it).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Directory holding the tutorial scene files (NAME.toml).
        #[arg(long, default_value_os_t = TutorialSet::default_dir())]
        tutorial: PathBuf,
    },
    /// One thread count's workloads (run by `compare` in a child process).
    #[command(hide = true)]
    ComparePhase {
        #[arg(long)]
        threads: usize,
        #[arg(long)]
        quick: bool,
        #[arg(long)]
        json: PathBuf,
        #[arg(long)]
        tutorial: PathBuf,
        #[arg(long, value_delimiter = ',')]
        only: Vec<String>,
    },
}

fn machine() -> String {
    let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let model = cpuinfo
        .lines()
        .find_map(|l| l.strip_prefix("model name"))
        .map(|l| l.trim_start_matches([' ', '\t', ':']).to_string())
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let mem = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|m| {
            let kb: u64 = m.lines().next()?.split_whitespace().nth(1)?.parse().ok()?;
            Some(format!("{:.0} GiB", kb as f64 / 1024.0 / 1024.0))
        })
        .unwrap_or_else(|| "? GiB".into());
    format!("{model}, {cores} cores, {mem}")
}

fn utc_now() -> String {
    Command::new("date")
        .args(["-u", "+%Y-%m-%d %H:%M UTC"])
        .output()
        .ok()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_default()
}

fn phase(
    threads: usize,
    quick: bool,
    json: &Path,
    tutorial: &Path,
    only: &[String],
) -> Result<(), String> {
    let set = TutorialSet::load(tutorial).map_err(|e| e.to_string())?;
    let effort = if quick { Effort::QUICK } else { Effort::FULL };
    let result = compare::run_phase(&set, threads, effort, only, |line| println!("{line}"))?;
    let text = serde_json::to_string_pretty(&result).map_err(|e| e.to_string())?;
    std::fs::write(json, text).map_err(|e| format!("{}: {e}", json.display()))
}

fn run_compare(
    quick: bool,
    threads: &[usize],
    out: Option<PathBuf>,
    json: Option<PathBuf>,
    no_suite: bool,
    tutorial: &Path,
    only: &[String],
) -> Result<(), String> {
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let tmp = std::env::temp_dir().join(format!("tessera-bench-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).map_err(|e| format!("{}: {e}", tmp.display()))?;
    let mut phases: Vec<PhaseResult> = Vec::new();
    for &t in threads {
        let file = tmp.join(format!("phase-{t}.json"));
        let mut cmd = Command::new(&exe);
        cmd.args(["compare-phase", "--threads", &t.to_string(), "--json"])
            .arg(&file)
            .arg("--tutorial")
            .arg(tutorial);
        if quick {
            cmd.arg("--quick");
        }
        if !only.is_empty() {
            cmd.arg("--only").arg(only.join(","));
        }
        let status = cmd
            .status()
            .map_err(|e| format!("{}: {e}", exe.display()))?;
        if !status.success() {
            return Err(format!("the {t}-thread phase failed ({status})"));
        }
        let text =
            std::fs::read_to_string(&file).map_err(|e| format!("{}: {e}", file.display()))?;
        phases.push(serde_json::from_str(&text).map_err(|e| format!("{}: {e}", file.display()))?);
    }
    let suite = if no_suite {
        Vec::new()
    } else {
        println!("piglit suite: tessera run vs shader_runner, 2 jobs ...");
        let r = suite::run(2, if quick { 50 } else { 10 }, quick);
        for s in &r {
            println!(
                "  {}: tessera {:?}, shader_runner {:?}",
                s.name,
                s.tessera.as_ref().map(|x| x.seconds),
                s.shader_runner.as_ref().map(|x| x.seconds)
            );
        }
        r
    };
    let mut command = "cargo run --release -p tessera-bench -- compare".to_string();
    if quick {
        command.push_str(" --quick");
    }
    let c = Comparison {
        command,
        date: utc_now(),
        machine: machine(),
        quick,
        phases,
        suite,
    };
    let out = out.unwrap_or_else(|| {
        PathBuf::from(if quick {
            "out/benchmarks-quick.md"
        } else {
            "docs/benchmarks.md"
        })
    });
    write_report(&c, &out)?;
    if let Some(j) = json {
        let text = serde_json::to_string_pretty(&c).map_err(|e| e.to_string())?;
        std::fs::write(&j, text).map_err(|e| format!("{}: {e}", j.display()))?;
    }
    let _ = std::fs::remove_dir_all(&tmp);
    Ok(())
}

/// Writes the Markdown report at `out` and the chart beside it.
fn write_report(c: &Comparison, out: &Path) -> Result<(), String> {
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let chart = out.with_extension("png");
    let chart_name = chart
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    if let Err(e) = report::chart(c, &chart) {
        eprintln!("tessera-bench: chart not drawn: {e}");
    }
    std::fs::write(out, report::markdown(c, &chart_name))
        .map_err(|e| format!("{}: {e}", out.display()))?;
    println!("wrote {} and {}", out.display(), chart.display());
    Ok(())
}

fn rewrite_report(json: &Path, out: &Path) -> Result<(), String> {
    let text = std::fs::read_to_string(json).map_err(|e| format!("{}: {e}", json.display()))?;
    let c: Comparison =
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", json.display()))?;
    write_report(&c, out)
}

fn run_accuracy(
    quick: bool,
    no_trade: bool,
    no_piglit: bool,
    out: Option<PathBuf>,
    tutorial: PathBuf,
) -> Result<(), String> {
    let trade = (!no_trade).then_some(if quick {
        TradeEffort {
            configs: vec![TimingConfig {
                size: (256, 256),
                threads: 1,
            }],
            frames: 5,
            reference_size: (64, 64),
        }
    } else {
        let config = |size, threads| TimingConfig { size, threads };
        TradeEffort {
            configs: vec![
                config((1920, 1080), 1),
                config((1920, 1080), 2),
                config((256, 256), 1),
                config((256, 256), 2),
            ],
            frames: 15,
            // The tiers' promises hold at the size the speed-ups are claimed for: coarse
            // shading's error grows as triangles shrink towards its 2x2 pixels.
            reference_size: (1920, 1080),
        }
    });
    let opts = accuracy::Options {
        samples: if quick { 1 << 14 } else { 1 << 18 },
        trade,
        piglit: !no_piglit && !quick,
        tutorial,
    };
    let a = accuracy::run(&opts, machine(), utc_now(), |l| println!("{l}"))?;
    let out = out.unwrap_or_else(|| {
        PathBuf::from(if quick {
            "out/accuracy-quick.md"
        } else {
            "docs/accuracy.md"
        })
    });
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let mut command = "cargo run --release -p tessera-bench -- accuracy".to_string();
    if quick {
        command.push_str(" --quick");
    }
    if !a.trade.is_empty() {
        let png = out.with_extension("png");
        if let Err(e) = accuracy::plot(&a, &png) {
            eprintln!("tessera-bench: plot not drawn: {e}");
        }
    }
    let json = out.with_extension("json");
    let text = serde_json::to_string_pretty(&a).map_err(|e| e.to_string())?;
    std::fs::write(&json, text).map_err(|e| format!("{}: {e}", json.display()))?;
    std::fs::write(&out, accuracy::markdown(&a, &command))
        .map_err(|e| format!("{}: {e}", out.display()))?;
    println!("wrote {}, {}", out.display(), json.display());
    Ok(())
}

fn main() -> ExitCode {
    let r = match Cli::parse().command {
        Cmd::Compare {
            quick,
            threads,
            out,
            json,
            no_suite,
            tutorial,
            only,
        } => run_compare(quick, &threads, out, json, no_suite, &tutorial, &only),
        Cmd::Report { json, out } => rewrite_report(&json, &out),
        Cmd::Accuracy {
            quick,
            no_trade,
            no_piglit,
            out,
            tutorial,
        } => run_accuracy(quick, no_trade, no_piglit, out, tutorial),
        Cmd::ComparePhase {
            threads,
            quick,
            json,
            tutorial,
            only,
        } => phase(threads, quick, &json, &tutorial, &only),
    };
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("tessera-bench: {e}");
            ExitCode::FAILURE
        }
    }
}
