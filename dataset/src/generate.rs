//! Generating a dataset: the trajectories of a shard's parts simulated in
//! parallel, part after part; each part encoded as Parquet by the pool
//! while the next is simulated, and written by a thread of its own that
//! waits on the disk; and the run's records beside them.
//!
//! Memory is bounded by the parts in flight: the one being simulated and
//! at most [`WAITING`] simulated ones not yet on the disk, whatever the
//! number of trajectories. The pool has `--jobs` workers; the model is
//! derived once per worker (its symbolic form is not shared across
//! threads) and evaluated at each trajectory's values.

use crate::dataset::Dataset;
use crate::progress::{Progress, Reporter};
use crate::shard::Shard;
use crate::table::{self, Simulated};
use crate::Error;
use chassis_runtime::file::write_atomically;
use model_dsl::runtime::Prepared;
use model_dsl::sim::{simulate_each, Sample};
use rayon::prelude::*;
use std::cell::RefCell;
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::sync::{mpsc, Condvar, Mutex};
use std::time::Instant;

/// Simulated parts that may wait to be written while the next is simulated.
const WAITING: usize = 2;

/// A part's samples held in memory at most (numbers and flags), beyond
/// which the spec must ask for smaller parts.
const MAX_PART_BYTES: f64 = 2e9;

/// How to run: where to, which shard, how many threads.
#[derive(Clone, Debug)]
pub struct Options {
    /// The output folder.
    pub out: PathBuf,
    pub shard: Shard,
    /// Worker threads, at least 1.
    pub jobs: usize,
    /// Finish a stopped run in `out` instead of refusing a folder that
    /// holds one.
    pub resume: bool,
    pub progress: Progress,
}

/// What a run did.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Trajectories of this shard's parts.
    pub trajectories: u64,
    /// Of those written by this run, the ones the simulator could not finish.
    pub failed: u64,
    pub parts_written: u64,
    /// Parts already complete (a resumed run).
    pub parts_skipped: u64,
    pub seconds: f64,
    /// The shard's trajectories file.
    pub trajectories_file: PathBuf,
}

/// The file of part `p` in one of the part folders (`samples`, `trajectories`).
fn part_file(out: &Path, folder: &str, p: u64) -> PathBuf {
    out.join(folder).join(format!("part-{p:05}.parquet"))
}

/// Whether both files of part `p` are there under their final names.
fn complete(out: &Path, p: u64) -> bool {
    part_file(out, "samples", p).is_file() && part_file(out, "trajectories", p).is_file()
}

/// Generates `dataset` as `options` say: the shard's parts, its
/// trajectories file and `dataset.json`. Everything that can be checked is
/// checked before anything is written, every trajectory's draw included.
pub fn generate(dataset: &Dataset, options: &Options) -> Result<Summary, Error> {
    let started = Instant::now();
    let spec = &dataset.spec;
    let out = &options.out;
    if options.jobs == 0 {
        return Err(Error::NoThreads);
    }
    let rows = (spec.duration / spec.dt).floor() + 2.0;
    let bytes = spec.part_size as f64 * rows * 8.0 * (dataset.sample_columns.len() + 1) as f64;
    if bytes > MAX_PART_BYTES {
        return Err(Error::new(format!(
            "error: a part of {} trajectories of {rows} samples holds about {:.1} GB; lower `part_size` in the spec",
            spec.part_size,
            bytes / 1e9
        )));
    }
    let manifest = crate::manifest::manifest(dataset);
    let existing = crate::manifest::check_folder(dataset, &manifest, out)?;
    let owned: Vec<u64> = (0..spec.parts())
        .filter(|p| options.shard.owns(*p))
        .collect();
    let (done, pending): (Vec<u64>, Vec<u64>) = owned.iter().partition(|p| complete(out, **p));
    let shard_file = out.join(options.shard.trajectories_file());
    if !options.resume && (!done.is_empty() || shard_file.exists()) {
        return Err(Error::Started { out: out.clone() });
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.jobs)
        .build()
        .map_err(|e| Error::new(format!("error: cannot start {} threads: {e}", options.jobs)))?;
    // Every draw checked first; the error is the first trajectory's that fails.
    let unsampleable = pool.install(|| {
        pending
            .par_iter()
            .flat_map(|p| spec.part_range(*p).into_par_iter())
            .find_map_first(|k| {
                with_prepared(dataset, |prepared| dataset.draw(prepared, k).err())
                    .unwrap_or_else(Some)
            })
    });
    if let Some(e) = unsampleable {
        return Err(e);
    }

    for folder in ["samples", "trajectories"] {
        let dir = out.join(folder);
        std::fs::create_dir_all(&dir)
            .map_err(|e| Error::new(format!("error: cannot create `{}`: {e}", dir.display())))?;
    }
    if !existing {
        crate::manifest::write(out, &manifest)?;
    }
    let trajectories: u64 = owned
        .iter()
        .map(|p| spec.part_range(*p).count() as u64)
        .sum();
    let skipped: u64 = done
        .iter()
        .map(|p| spec.part_range(*p).count() as u64)
        .sum();
    let reporter = Reporter::new(options.progress, trajectories, skipped);
    let failed = Mutex::new(0u64);
    let written = Mutex::new(0u64);
    let waiting = (Mutex::new(0usize), Condvar::new());
    let failure: Mutex<Option<Error>> = Mutex::new(None);
    let fail = |e: Error| {
        failure.lock().expect("not poisoned").get_or_insert(e);
    };
    let part_left = || {
        *waiting.0.lock().expect("not poisoned") -= 1;
        waiting.1.notify_all();
    };
    // The pool simulates and encodes; one more thread waits on the disk
    // (writes and flushes), so that a part being flushed never holds up the
    // next one's simulation, even with one job.
    let (to_disk, from_pool) = mpsc::sync_channel::<(u64, Vec<u8>, Vec<u8>)>(WAITING);
    let result = std::thread::scope(|threads| {
        threads.spawn(|| {
            for (p, trajectories, samples) in from_pool {
                let written_files =
                    write_atomically(&part_file(out, "trajectories", p), &trajectories)
                        .and_then(|()| write_atomically(&part_file(out, "samples", p), &samples));
                match written_files {
                    Ok(()) => {
                        let mut n = written.lock().expect("not poisoned");
                        *n += 1;
                        reporter.part_written(p, *n);
                    }
                    Err(e) => fail(e.into()),
                }
                part_left();
            }
        });
        let simulated = pool.in_place_scope(|scope| -> Result<(), Error> {
            for &p in &pending {
                {
                    let mut count = waiting.0.lock().expect("not poisoned");
                    while *count >= WAITING {
                        count = waiting.1.wait(count).expect("not poisoned");
                    }
                }
                if let Some(e) = failure.lock().expect("not poisoned").take() {
                    return Err(e);
                }
                let part: Vec<Simulated> = pool.install(|| {
                    spec.part_range(p)
                        .into_par_iter()
                        .map(|k| {
                            let s =
                                with_prepared(dataset, |prepared| simulate(dataset, prepared, k))??;
                            reporter.trajectory_done();
                            Ok(s)
                        })
                        .collect::<Result<_, Error>>()
                })?;
                *failed.lock().expect("not poisoned") +=
                    part.iter().filter(|s| s.status != "ok").count() as u64;
                *waiting.0.lock().expect("not poisoned") += 1;
                let to_disk = to_disk.clone();
                let (fail, part_left) = (&fail, &part_left);
                scope.spawn(move |_| match encode_part(dataset, &part) {
                    Ok((trajectories, samples)) => {
                        let _ = to_disk.send((p, trajectories, samples));
                    }
                    Err(e) => {
                        fail(e);
                        part_left();
                    }
                });
            }
            Ok(())
        });
        drop(to_disk);
        simulated
    });
    reporter.finish();
    result?;
    if let Some(e) = failure.into_inner().expect("not poisoned") {
        return Err(e);
    }
    if !pending.is_empty() || !shard_file.exists() {
        let parts: Vec<PathBuf> = owned
            .iter()
            .map(|p| part_file(out, "trajectories", *p))
            .collect();
        table::gather(dataset, &parts, &shard_file)?;
    }
    Ok(Summary {
        trajectories,
        failed: failed.into_inner().expect("not poisoned"),
        parts_written: written.into_inner().expect("not poisoned"),
        parts_skipped: done.len() as u64,
        seconds: started.elapsed().as_secs_f64(),
        trajectories_file: shard_file,
    })
}

/// Part `p` as the bytes of its two files: its trajectories and its
/// samples. The disk thread writes the trajectories first, so a part whose
/// samples file is there is whole.
fn encode_part(dataset: &Dataset, part: &[Simulated]) -> Result<(Vec<u8>, Vec<u8>), Error> {
    let trajectories = table::encode(&table::trajectories_batch(dataset, part)?)?;
    let samples = table::encode(&table::samples_batch(dataset, part)?)?;
    Ok((trajectories, samples))
}

/// Trajectory `k` drawn and simulated; a trajectory the simulator cannot
/// finish keeps its draw, its error as status, and no samples.
fn simulate(dataset: &Dataset, prepared: &Prepared, k: u64) -> Result<Simulated, Error> {
    let (draw, runtime) = dataset.draw(prepared, k)?;
    let spec = &dataset.spec;
    let columns = &dataset.sample_columns;
    let rows = ((spec.duration / spec.dt).floor() as usize).saturating_add(2);
    let mut samples = table::SampleColumns::new(columns, rows);
    let status = match dataset.run(&draw).plan(&runtime) {
        Err(e) => e.to_string(),
        Ok((scenario, config)) => {
            let mut each = |s: &Sample| {
                let body = chassis_runtime::columns::body_velocity(&runtime, s);
                samples.push(s, &body);
            };
            match simulate_each(&runtime.plant, &scenario, &config, &mut each) {
                Ok(_) => "ok".to_string(),
                Err(e) => {
                    samples.clear();
                    e.message
                }
            }
        }
    };
    Ok(Simulated {
        draw,
        status,
        samples,
    })
}

thread_local! {
    /// This thread's derivation of the model of the dataset with the id.
    static PREPARED: RefCell<Option<(u64, Rc<Prepared>)>> = const { RefCell::new(None) };
}

/// Calls `f` with this thread's derivation of `dataset`'s model, deriving
/// it on the thread's first trajectory of the dataset.
pub fn with_prepared<R>(dataset: &Dataset, f: impl FnOnce(&Prepared) -> R) -> Result<R, Error> {
    let cached = PREPARED.with_borrow(|slot| {
        slot.as_ref()
            .filter(|(id, _)| *id == dataset.id())
            .map(|(_, p)| Rc::clone(p))
    });
    let prepared = match cached {
        Some(p) => p,
        None => {
            let origin = dataset.model_path.display().to_string();
            let model =
                model_dsl::parse_str(&dataset.model_source).map_err(|e| e.render(&origin))?;
            let prepared = Rc::new(Prepared::new(&model).map_err(|e| e.render(&origin))?);
            PREPARED.set(Some((dataset.id(), Rc::clone(&prepared))));
            prepared
        }
    };
    Ok(f(&prepared))
}
