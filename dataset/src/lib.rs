//! `chassis dataset`: many simulated trajectories of one model, with
//! sampled parameters, initial states and inputs, as training data and for
//! Monte Carlo studies, written as Apache Parquet (`../shared/spec/dataset.md`).
//!
//! A spec (TOML) names the model, the number of trajectories, a seed and the
//! distributions; [`Dataset::open`] reads it and checks every name against
//! the model, and [`generate`] writes the dataset:
//!
//! ```
//! use dataset::{generate, Dataset, Options, Progress, Shard};
//!
//! let dir = std::env::temp_dir().join(format!("chassis-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! let model = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/paper_diff_drive.chassis");
//! let spec = dir.join("spec.toml");
//! std::fs::write(&spec, format!(r#"
//!     model = "{model}"
//!     trajectories = 3
//!     seed = 7
//!     duration = 0.2
//!     dt = 0.05
//!     [params]
//!     m = {{ normal = [0.5, 0.05] }}
//!     "friction.mu_k" = {{ uniform = [0.02, 0.05] }}
//!     [input]
//!     kind = "forces"
//!     knot_interval = 0.1
//!     range = [-0.6, 0.6]
//! "#)).unwrap();
//!
//! let dataset = Dataset::open(&spec).unwrap();
//! let out = dir.join("out");
//! let options = Options { out: out.clone(), shard: Shard::WHOLE, jobs: 1, resume: false, progress: Progress::Quiet };
//! let summary = generate(&dataset, &options).unwrap();
//! assert_eq!(summary.trajectories, 3);
//! // One part of samples, the trajectories table and the manifest.
//! assert!(out.join("samples/part-00000.parquet").is_file());
//! assert!(out.join("trajectories.parquet").is_file());
//! assert!(out.join("dataset.json").is_file());
//! # std::fs::remove_dir_all(&dir).unwrap();
//! ```
//!
//! Trajectory `k` draws its numbers from a generator seeded by `(seed, k)`
//! alone ([`draw`]), so any shard, part, thread count or machine produces
//! the same trajectory, and it runs through [`chassis_runtime::Run`], the
//! same run as `chassis simulate`'s: every trajectory equals `chassis
//! simulate` with its values. [`generate`] simulates a part's trajectories
//! in parallel and writes each part under a temporary name renamed when
//! complete, so a stopped run leaves no part that looks complete and
//! [`Options::resume`] finishes it.

mod dataset;
pub mod distribution;
pub mod draw;
mod error;
mod generate;
mod manifest;
mod progress;
mod shard;
pub mod spec;
pub mod table;

pub use dataset::Dataset;
pub use error::Error;
pub use generate::{generate, with_prepared, Options, Summary};
pub use progress::Progress;
pub use shard::Shard;
pub use spec::Spec;
pub use table::SamplesFile;
