//! `chassis dataset SPEC.toml --out DIR [--shard I/N] [--jobs J] [--resume] [--quiet]` (cli.md).

use dataset::{generate, Dataset, Options, Progress, Shard};
use std::path::PathBuf;

/// The options of `chassis dataset`.
#[derive(Clone, Debug, clap::Args)]
pub struct DatasetArgs {
    /// The spec file (TOML, `../shared/spec/dataset.md`).
    pub spec: PathBuf,
    /// The output folder.
    #[arg(long)]
    pub out: PathBuf,
    /// Write only shard I of N (`0 <= I < N`): the parts P with P mod N = I. `auto` takes I
    /// and N from a Slurm array task (`SLURM_ARRAY_TASK_ID`, `SLURM_ARRAY_TASK_COUNT`);
    /// `auto/N` takes I from Slurm or a Kubernetes indexed Job (`JOB_COMPLETION_INDEX`).
    #[arg(long, value_name = "I/N|auto|auto/N")]
    pub shard: Option<String>,
    /// Worker threads (default: every core).
    #[arg(long, value_name = "J")]
    pub jobs: Option<usize>,
    /// Finish a stopped run in `--out`: skip its complete parts (refused if the spec or the
    /// model changed).
    #[arg(long)]
    pub resume: bool,
    /// No progress on stderr.
    #[arg(long)]
    pub quiet: bool,
}

/// Generates the dataset; returns a one-line summary.
pub fn run(args: &DatasetArgs) -> Result<String, String> {
    let shard = match &args.shard {
        None => Shard::WHOLE,
        Some(arg) => {
            Shard::parse(arg, &|name| std::env::var(name).ok()).map_err(|e| e.to_string())?
        }
    };
    let dataset = Dataset::open(&args.spec).map_err(|e| e.to_string())?;
    let jobs = args.jobs.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    });
    let options = Options {
        out: args.out.clone(),
        shard,
        jobs,
        resume: args.resume,
        progress: Progress::for_stderr(args.quiet),
    };
    let summary = generate(&dataset, &options).map_err(|e| e.to_string())?;
    let shard_text = if shard == Shard::WHOLE {
        String::new()
    } else {
        format!(", shard {}/{}", shard.index, shard.count)
    };
    let parts = |n: u64| format!("{n} part{}", if n == 1 { "" } else { "s" });
    Ok(format!(
        "wrote {} ({} trajectories in {}{shard_text}; {} already there; {} failed, with their errors in {}) in {:.1} s\n",
        args.out.display(),
        summary.trajectories,
        parts(summary.parts_written + summary.parts_skipped),
        parts(summary.parts_skipped),
        summary.failed,
        summary.trajectories_file.display(),
        summary.seconds
    ))
}
