//! `chassis dataset SPEC.toml --out DIR [--shard I/N] [--jobs J] [--resume] [--quiet]` (cli.md).

use crate::args::DatasetArgs;
use dataset::{generate, Dataset, Error, Options, Progress, Shard};

/// Generates the dataset; returns a one-line summary.
pub fn run(args: &DatasetArgs) -> Result<String, String> {
    let shard = match &args.shard {
        None => Shard::WHOLE,
        Some(arg) => {
            Shard::parse(arg, &|name| std::env::var(name).ok()).map_err(|e| message(&e))?
        }
    };
    let dataset = Dataset::open(&args.spec).map_err(|e| message(&e))?;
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
    let summary = generate(&dataset, &options).map_err(|e| message(&e))?;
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

/// The dataset's error in the command line's words: each names the flag
/// that gave the value at fault (cli.md).
fn message(e: &Error) -> String {
    match e {
        Error::Shard { arg, problem } => format!("error: `--shard {arg}`: {problem}"),
        Error::NoThreads => "error: `--jobs 0`: give at least one thread".into(),
        Error::Started { out } => format!(
            "error: `{}` already holds parts of this run; pass `--resume` to finish it, or choose another `--out`",
            out.display()
        ),
        Error::Taken { what } => format!("error: {what}; choose another `--out`"),
        Error::Message(_) => e.to_string(),
    }
}
