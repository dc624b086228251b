//! Progress on stderr: a bar on a terminal, a line per finished part
//! otherwise, or nothing.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// How a run reports its progress.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Progress {
    Quiet,
    /// A line per finished part (for logs: a batch job's, a pipe).
    Lines,
    /// A bar with the trajectories done, the rate and the time left.
    Bar,
}

impl Progress {
    /// A bar where stderr is a terminal, lines elsewhere, nothing if `quiet`.
    pub fn for_stderr(quiet: bool) -> Progress {
        use std::io::IsTerminal;
        match (quiet, std::io::stderr().is_terminal()) {
            (true, _) => Progress::Quiet,
            (false, true) => Progress::Bar,
            (false, false) => Progress::Lines,
        }
    }
}

/// The counters of one run, shared by its threads.
pub(crate) struct Reporter {
    kind: Progress,
    bar: Option<ProgressBar>,
    started: Instant,
    /// Trajectories of this run's parts, those skipped on resuming included.
    total: u64,
    /// Trajectories already there when the run started.
    skipped: u64,
    done: AtomicU64,
}

impl Reporter {
    pub fn new(kind: Progress, total: u64, skipped: u64) -> Reporter {
        let bar = (kind == Progress::Bar).then(|| {
            let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
            bar.set_style(
                ProgressStyle::with_template(
                    "{wide_bar} {pos}/{len} trajectories  {per_sec}  {eta} left",
                )
                .expect("a valid template"),
            );
            bar.set_position(skipped);
            bar
        });
        Reporter {
            kind,
            bar,
            started: Instant::now(),
            total,
            skipped,
            done: AtomicU64::new(skipped),
        }
    }

    pub fn trajectory_done(&self) {
        self.done.fetch_add(1, Ordering::Relaxed);
        if let Some(bar) = &self.bar {
            bar.inc(1);
        }
    }

    pub fn part_written(&self, part: u64, written: u64) {
        if self.kind != Progress::Lines {
            return;
        }
        let done = self.done.load(Ordering::Relaxed);
        let seconds = self.started.elapsed().as_secs_f64();
        let rate = (done - self.skipped) as f64 / seconds.max(1e-9);
        eprintln!(
            "part {part:05} written ({written} of this run's parts): {done}/{} trajectories, {rate:.1} trajectories/s",
            self.total
        );
    }

    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
