//! A shard `I/N`: which parts one process of an array job writes.

use crate::Error;

/// Shard `index` of `count`: the parts `P` with `P mod count = index`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    pub index: u64,
    pub count: u64,
}

impl Shard {
    /// The whole run, one shard.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Reads a shard: `I/N`; `auto`, which takes Slurm's array task
    /// (`SLURM_ARRAY_TASK_ID` less `SLURM_ARRAY_TASK_MIN`, of
    /// `SLURM_ARRAY_TASK_COUNT`); or `auto/N`, which takes the index from
    /// Slurm or from a Kubernetes indexed Job (`JOB_COMPLETION_INDEX`) and
    /// the count `N` from the argument (Kubernetes does not tell a pod the
    /// Job's `completions`). `env` looks variables up.
    pub fn parse(arg: &str, env: &dyn Fn(&str) -> Option<String>) -> Result<Shard, Error> {
        let (index, count) = arg.split_once('/').unwrap_or((arg, ""));
        let shard = if index.trim() == "auto" {
            let count = match count.trim() {
                "" => None,
                n => Some(number(arg, n, "count")?),
            };
            auto(arg, count, env)?
        } else {
            if count.is_empty() {
                return Err(Error::shard(
                    arg,
                    "expected `I/N` (shard I of N, from 0), `auto` or `auto/N`",
                ));
            }
            Shard {
                index: number(arg, index, "index")?,
                count: number(arg, count, "count")?,
            }
        };
        if shard.count == 0 {
            return Err(Error::shard(arg, "the count must be at least 1"));
        }
        if shard.index >= shard.count {
            return Err(Error::shard(
                arg,
                format!(
                    "shard {} does not exist among {}; shards count from 0, so the last is `{}/{}`",
                    shard.index,
                    shard.count,
                    shard.count - 1,
                    shard.count
                ),
            ));
        }
        Ok(shard)
    }

    /// Whether part `p` is this shard's.
    pub fn owns(&self, p: u64) -> bool {
        p % self.count == self.index
    }

    /// The name of this shard's trajectories file in the output folder.
    pub fn trajectories_file(&self) -> String {
        if *self == Shard::WHOLE {
            "trajectories.parquet".into()
        } else {
            format!(
                "trajectories-shard-{}-of-{}.parquet",
                self.index, self.count
            )
        }
    }
}

fn number(arg: &str, text: &str, what: &str) -> Result<u64, Error> {
    text.trim().parse().map_err(|_| {
        Error::shard(
            arg,
            format!("the {what} `{text}` is not a whole number >= 0"),
        )
    })
}

fn auto(
    arg: &str,
    count: Option<u64>,
    env: &dyn Fn(&str) -> Option<String>,
) -> Result<Shard, Error> {
    let var = |name: &str| -> Result<Option<u64>, Error> {
        match env(name) {
            None => Ok(None),
            Some(v) => v
                .trim()
                .parse()
                .map(Some)
                .map_err(|_| Error::shard(arg, format!("`{name}={v}` is not a whole number"))),
        }
    };
    if let Some(id) = var("SLURM_ARRAY_TASK_ID")? {
        let min = var("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
        let tasks = var("SLURM_ARRAY_TASK_COUNT")?.ok_or_else(|| {
            Error::shard(
                arg,
                "`SLURM_ARRAY_TASK_ID` is set but `SLURM_ARRAY_TASK_COUNT` is not",
            )
        })?;
        let max = var("SLURM_ARRAY_TASK_MAX")?.unwrap_or(min + tasks.saturating_sub(1));
        let step = var("SLURM_ARRAY_TASK_STEP")?.unwrap_or(1);
        if step != 1 || max + 1 != min + tasks || id < min {
            return Err(Error::shard(arg, format!(
                "the Slurm array must be one range of consecutive indices (`--array=0-{}`), not {min}-{max} in steps of {step} with {tasks} tasks",
                tasks.saturating_sub(1)
            )));
        }
        if let Some(n) = count.filter(|n| *n != tasks) {
            return Err(Error::shard(
                arg,
                format!("the Slurm array has {tasks} tasks, not {n}"),
            ));
        }
        return Ok(Shard {
            index: id - min,
            count: tasks,
        });
    }
    if let Some(index) = var("JOB_COMPLETION_INDEX")? {
        return match count {
            Some(count) => Ok(Shard { index, count }),
            None => Err(Error::shard(arg, format!(
                "a Kubernetes indexed Job gives the index (`JOB_COMPLETION_INDEX={index}`) but not the count; use `auto/N` with N the Job's `completions`"
            ))),
        };
    }
    Err(Error::shard(arg, "neither Slurm (`SLURM_ARRAY_TASK_ID`) nor a Kubernetes indexed Job (`JOB_COMPLETION_INDEX`) set this process's index; give the shard as `I/N`"))
}
