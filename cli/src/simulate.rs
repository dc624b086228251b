//! `chassis simulate FILE [options] --out FILE.csv` (cli.md).

use crate::args::{Format, IntegratorName, SimulateArgs};
use crate::at::{parse_assignments, parse_number};
use crate::error::message;
use chassis_runtime::file::AtomicFile;
use chassis_runtime::run::stream;
use chassis_runtime::{csv, Column, Input, Knots, Named, Prepared, Run};
use dataset::SamplesFile;
use model_dsl::sim::{Integrator, Sample};
use std::io::Write as _;
use std::path::Path;

/// `--format`, else the extension of `--out`, else CSV; a `--format` that
/// the extension contradicts is an error.
fn format_of(args: &SimulateArgs) -> Result<Format, String> {
    let by_name = match args.out.extension().and_then(|e| e.to_str()) {
        Some("csv") => Some(Format::Csv),
        Some("parquet") => Some(Format::Parquet),
        _ => None,
    };
    match (args.format, by_name) {
        (Some(given), Some(named)) if given != named => Err(format!(
            "error: `--format {}` contradicts `--out {}`; drop one",
            given.name(),
            args.out.display()
        )),
        (Some(format), _) | (None, Some(format)) => Ok(format),
        (None, None) => Ok(Format::Csv),
    }
}

/// Bytes of CSV rows gathered before they go to the file.
const CSV_BLOCK: usize = 1 << 16;

/// Where the samples go as they come.
enum Output {
    Csv {
        file: AtomicFile,
        columns: Vec<Column>,
        /// Rows not yet handed to the file, written a block at a time.
        rows: Vec<u8>,
        written: std::io::Result<()>,
    },
    Parquet(Result<Box<SamplesFile>, String>),
}

impl Output {
    fn create(path: &Path, format: Format, columns: Vec<Column>) -> Result<Output, String> {
        Ok(match format {
            Format::Csv => {
                let file = AtomicFile::create(path).map_err(|e| message(&e))?;
                let mut rows = Vec::with_capacity(2 * CSV_BLOCK);
                csv::header(&mut rows, &columns);
                Output::Csv {
                    file,
                    columns,
                    rows,
                    written: Ok(()),
                }
            }
            Format::Parquet => Output::Parquet(Ok(Box::new(
                SamplesFile::create(path, &columns).map_err(|e| e.to_string())?,
            ))),
        })
    }

    /// Writes `sample`; the first write error is kept for [`Output::finish`].
    fn push(&mut self, sample: &Sample, body: &[f64; 3]) {
        match self {
            Output::Csv {
                file,
                columns,
                rows,
                written,
            } => {
                csv::row(rows, columns, sample, body);
                if rows.len() >= CSV_BLOCK {
                    if written.is_ok() {
                        *written = file.write_all(rows);
                    }
                    rows.clear();
                }
            }
            Output::Parquet(out) => {
                if let Ok(file) = out {
                    if let Err(e) = file.push(sample, body) {
                        *out = Err(e.to_string());
                    }
                }
            }
        }
    }

    /// The file under its name, or the first write error (and no file).
    fn finish(self) -> Result<(), String> {
        match self {
            Output::Csv {
                mut file,
                rows,
                written,
                ..
            } => {
                written
                    .and_then(|()| file.write_all(&rows))
                    .map_err(|e| message(&file.error(&e)))?;
                file.commit().map_err(|e| message(&e))
            }
            Output::Parquet(out) => out?.finish().map_err(|e| e.to_string()),
        }
    }
}

/// Runs the simulation and writes the CSV as the samples come; returns a
/// one-line summary.
pub fn run(args: &SimulateArgs) -> Result<String, String> {
    let origin = args.file.display().to_string();
    let model = crate::load::load_model(&args.file)?;
    let overrides = parse_assignments(&args.at, "--at")?;
    let prepared = Prepared::new(&model).map_err(|e| e.render(&origin))?;
    let runtime = chassis_runtime::at(&prepared, &origin, &overrides).map_err(|e| message(&e))?;
    let run = plan(args)?;
    let (scenario, config) = run.plan(&runtime).map_err(|e| message(&e))?;
    let format = format_of(args)?;
    let mut output = Output::create(&args.out, format, run.columns(&runtime))?;
    let streamed = stream(&runtime, &scenario, &config, &mut |s, body| {
        output.push(s, body)
    });
    let summary = streamed.map_err(|e| message(&e))?;
    output.finish()?;
    Ok(format!(
        "wrote {} ({} samples, {} events)\n",
        args.out.display(),
        summary.samples,
        summary.events.len()
    ))
}

/// The run the arguments ask for; what needs the model is checked by
/// [`Run::plan`].
pub fn plan(args: &SimulateArgs) -> Result<Run, String> {
    if !args.force.is_empty() && !args.setpoint.is_empty() {
        return Err(
            "error: `--force` and `--setpoint` exclude each other: open loop or closed loop".into(),
        );
    }
    if args.kinematic && !args.force.is_empty() {
        return Err("error: `--kinematic` is driven by `--setpoint`, not by `--force`".into());
    }
    let input = if args.kinematic {
        match setpoints(&args.setpoint)? {
            None if args.setpoint.is_empty() => {
                return Err("error: `--kinematic` needs `--setpoint v=..,omega=..`".into())
            }
            None => Input::Kinematic(parse_assignments(&args.setpoint, "--setpoint")?),
            Some(_) => {
                return Err(
                    "error: `--kinematic` takes one constant `--setpoint v=..,omega=..`, not knots `T:..`"
                        .into(),
                )
            }
        }
    } else if !args.setpoint.is_empty() {
        match setpoints(&args.setpoint)? {
            None => Input::Setpoint(parse_assignments(&args.setpoint, "--setpoint")?),
            Some(knots) => Input::Schedule(knots),
        }
    } else {
        Input::Forces(wheel_knots("force", "F", &args.force)?)
    };
    let integrator = match args.integrator {
        IntegratorName::Rk4 => Integrator::Rk4 {
            step: args.step.unwrap_or(args.dt),
        },
        IntegratorName::Dopri => Integrator::DormandPrince {
            rtol: args.rtol,
            atol: args.atol,
        },
    };
    Ok(Run {
        duration: args.duration,
        dt: args.dt,
        integrator,
        input,
        initial: parse_assignments(&args.initial, "--initial")?,
        friction: !args.no_friction && !args.kinematic,
        steer: wheel_knots("steer", "ANGLE", &args.steer)?,
        delta: wheel_knots("delta", "ANGLE", &args.delta)?,
    })
}

/// `--setpoint T:NAME=VALUE,...` knots (a colon before the first `=`), in
/// increasing time; `None` for the constant form `NAME=VALUE,...`. The two
/// forms do not mix.
fn setpoints(args: &[String]) -> Result<Option<Vec<(f64, Named)>>, String> {
    let timed = |a: &String| a.split('=').next().is_some_and(|head| head.contains(':'));
    if !args.iter().any(timed) {
        return Ok(None);
    }
    if let Some(bare) = args.iter().find(|a| !timed(a)) {
        return Err(format!(
            "error: `--setpoint {bare}`: give one setpoint `NAME=VALUE,...` or knots `T:NAME=VALUE,...`, not both"
        ));
    }
    let mut knots: Vec<(f64, Named)> = Vec::with_capacity(args.len());
    for arg in args {
        let (t, values) = arg.split_once(':').expect("a timed knot has a colon");
        let t = parse_number(t.trim()).map_err(|e| format!("error: `--setpoint {arg}`: {e}"))?;
        if let Some(&(prev, _)) = knots.last() {
            if t <= prev {
                return Err(format!(
                    "error: `--setpoint {arg}`: knot times must increase ({t} after {prev})"
                ));
            }
        }
        knots.push((t, parse_assignments(&[values.to_string()], "--setpoint")?));
    }
    Ok(Some(knots))
}

/// `--force WHEEL=T:F,...`, `--steer` or `--delta WHEEL=T:ANGLE,...`: one list of knots
/// per named wheel; `value` names the knot's second number in errors.
fn wheel_knots(flag: &str, value: &str, args: &[String]) -> Result<Vec<(String, Knots)>, String> {
    let mut knots = Vec::with_capacity(args.len());
    for arg in args {
        let (wheel, list) = arg.split_once('=').ok_or_else(|| {
            format!("error: `--{flag} {arg}`: expected `WHEEL=T:{value},T:{value},...`")
        })?;
        let mut list_knots = Vec::new();
        for knot in list.split(',').map(str::trim) {
            let (t, f) = knot.split_once(':').ok_or_else(|| {
                format!("error: `--{flag} {arg}`: knot `{knot}` is not `T:{value}`")
            })?;
            let number = |s: &str| {
                parse_number(s.trim()).map_err(|e| format!("error: `--{flag} {arg}`: {e}"))
            };
            list_knots.push((number(t)?, number(f)?));
        }
        knots.push((wheel.trim().to_string(), list_knots));
    }
    Ok(knots)
}
