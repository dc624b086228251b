//! `chassis identify MODEL --data FILE[,FILE...] --fit NAME[=LO..HI][@GUESS],...`
//! (cli.md): the fit of `chassis_identify` as a table or one JSON object,
//! and with `--out DIR` a plot per data file and the fitted model file.

use crate::args::IdentifyArgs;
use crate::at::{parse_assignments, parse_number};
use crate::error::identify_message;
use chassis_identify::{fit, model_text, Data, Fit, Options, Parameter, Problem, INITIAL};
use chassis_runtime::file::write_atomically;
use plotters::prelude::*;
use serde_json::{json, Map, Value};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Fits, writes the report to `out` (and the files to `--out`), and fails
/// with the reason when the fit did not converge.
pub fn run(args: &IdentifyArgs, out: &mut dyn Write) -> Result<(), String> {
    let origin = args.file.display().to_string();
    let source = chassis_runtime::read(&args.file).map_err(|e| crate::error::message(&e))?;
    let parameters = args
        .fit
        .iter()
        .flat_map(|a| a.split(','))
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(parameter)
        .collect::<Result<Vec<_>, _>>()?;
    let options = Options {
        outputs: (!args.outputs.is_empty()).then(|| args.outputs.clone()),
        weights: parse_assignments(&args.weights, "--weights")?,
        step: args.step,
    };
    if !(options.step.is_finite() && options.step > 0.0) {
        return Err(format!(
            "error: `--step {}`: the RK4 step must be a number of seconds > 0",
            options.step
        ));
    }
    let data = args
        .data
        .iter()
        .map(|p| Data::read(p))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| identify_message(&e))?;
    let problem = Problem::new(&source, &origin, data, parameters, &options)
        .map_err(|e| identify_message(&e))?;
    let fit = fit(&problem).map_err(|e| identify_message(&e))?;
    let files = match &args.out {
        Some(dir) => Some(outputs(dir, &args.file, &source, &problem, &fit)?),
        None => None,
    };
    let report = match args.json {
        true => format!("{:#}\n", to_json(&problem, &fit)),
        false => table(&problem, &fit),
    };
    out.write_all(report.as_bytes())
        .map_err(|e| format!("error: cannot write the report: {e}"))?;
    if let Some(files) = files {
        for (path, contents) in files {
            write_atomically(&path, &contents).map_err(|e| crate::error::message(&e))?;
        }
    }
    match fit.stop.converged() {
        true => Ok(()),
        false => Err(format!("error: the fit did not converge: {}", fit.stop)),
    }
}

/// `NAME[=LO..HI][@GUESS]`; either bound may be left out (`0..`).
fn parameter(item: &str) -> Result<Parameter, String> {
    let fail = |why: String| format!("error: `--fit {item}`: {why}");
    let (head, guess) = match item.split_once('@') {
        Some((head, guess)) => (head, Some(parse_number(guess.trim()).map_err(fail)?)),
        None => (item, None),
    };
    let (name, lower, upper) = match head.split_once('=') {
        None => (head, f64::NEG_INFINITY, f64::INFINITY),
        Some((name, range)) => {
            let (lo, hi) = range
                .split_once("..")
                .ok_or_else(|| fail(format!("expected bounds `LO..HI`, not `{range}`")))?;
            let bound = |text: &str, open: f64| match text.trim() {
                "" => Ok(open),
                t => parse_number(t).map_err(fail),
            };
            (
                name,
                bound(lo, f64::NEG_INFINITY)?,
                bound(hi, f64::INFINITY)?,
            )
        }
    };
    let name = name.trim();
    if name.is_empty() {
        return Err(fail("the name is empty".into()));
    }
    Ok(Parameter {
        name: name.to_string(),
        lower,
        upper,
        guess,
    })
}

/// A finite number, or `null`.
fn number(v: f64) -> Value {
    match v.is_finite() {
        true => json!(v),
        false => Value::Null,
    }
}

/// cli.md's object: estimates, correlation, residual RMS, iterations, stop
/// and warnings; also the RMS per file and the weights used.
fn to_json(problem: &Problem, fit: &Fit) -> Value {
    let mut estimates = Map::new();
    for (k, name) in fit.names.iter().enumerate() {
        let (lo, hi) = fit.bounds[k];
        estimates.insert(
            name.clone(),
            json!({
                "value": fit.estimates[k],
                "std_error": fit.uncertainty.std_errors[k].map_or(Value::Null, number),
                "bounds": [number(lo), number(hi)],
            }),
        );
    }
    let c = &fit.uncertainty.correlation;
    let matrix: Vec<Vec<Value>> = (0..c.nrows())
        .map(|i| (0..c.ncols()).map(|j| number(c[(i, j)])).collect())
        .collect();
    let by_output: Map<String, Value> = fit
        .rms_by_output()
        .into_iter()
        .map(|(name, rms)| (name, json!(rms)))
        .collect();
    let by_file: Map<String, Value> = problem
        .data()
        .zip(&fit.rms)
        .map(|(data, rms)| {
            let values: Map<String, Value> = rms
                .iter()
                .map(|(name, v, _)| (name.clone(), json!(v)))
                .collect();
            (data.path.display().to_string(), Value::Object(values))
        })
        .collect();
    json!({
        "estimates": estimates,
        "correlation": {"names": fit.names, "matrix": matrix},
        "residual_rms": by_output,
        "residual_rms_per_file": by_file,
        "weights": problem.sigmas,
        "iterations": fit.iterations,
        "stopped": fit.stop.to_string(),
        "converged": fit.stop.converged(),
        "warnings": fit.uncertainty.warnings.iter().map(|w| w.to_string()).collect::<Vec<_>>(),
    })
}

/// The report for a person: the estimates, the correlations above 0.9, the
/// residual RMS per output and per file, the stop and the warnings.
fn table(problem: &Problem, fit: &Fit) -> String {
    let width = fit.names.iter().map(String::len).max().unwrap_or(4).max(4);
    let mut s = format!(
        "{:<width$}  {:>14}  {:>12}  bounds\n",
        "name", "estimate", "std error"
    );
    for (k, name) in fit.names.iter().enumerate() {
        let se = fit.uncertainty.std_errors[k].map_or("-".to_string(), |e| format!("{e:.4e}"));
        let (lo, hi) = fit.bounds[k];
        let bound = |v: f64| {
            if v.is_finite() {
                v.to_string()
            } else {
                String::new()
            }
        };
        s += &format!(
            "{name:<width$}  {:>14.6e}  {se:>12}  {}..{}\n",
            fit.estimates[k],
            bound(lo),
            bound(hi)
        );
    }
    let c = &fit.uncertainty.correlation;
    let mut pairs = Vec::new();
    for i in 0..fit.names.len() {
        for j in i + 1..fit.names.len() {
            if c[(i, j)].abs() > 0.9 {
                pairs.push(format!(
                    "  {} ~ {}: {:.4}\n",
                    fit.names[i],
                    fit.names[j],
                    c[(i, j)]
                ));
            }
        }
    }
    if !pairs.is_empty() {
        s += "\ncorrelations above 0.9:\n";
        s += &pairs.concat();
    }
    s += "\nresidual RMS (weight sigma):\n";
    for (name, rms) in fit.rms_by_output() {
        s += &format!("  {name}: {rms:.4e} ({:.4e})\n", problem.sigmas[&name]);
    }
    if fit.rms.len() > 1 {
        for (data, rms) in problem.data().zip(&fit.rms) {
            let each: Vec<String> = rms
                .iter()
                .map(|(name, v, _)| format!("{name} {v:.4e}"))
                .collect();
            s += &format!("  {}: {}\n", data.path.display(), each.join(", "));
        }
    }
    s += &format!("\niterations: {}, stopped: {}\n", fit.iterations, fit.stop);
    for w in &fit.uncertainty.warnings {
        s += &format!("warning: {w}\n");
    }
    s
}

/// `--out DIR`'s files, made whole before any is written: an SVG per data
/// file of measured against fitted outputs, and the model with the
/// estimates written in.
fn outputs(
    dir: &Path,
    model: &Path,
    source: &str,
    problem: &Problem,
    fit: &Fit,
) -> Result<Vec<(PathBuf, Vec<u8>)>, String> {
    let simulated = problem
        .simulate(&fit.estimates)
        .map_err(|e| identify_message(&e))?;
    let mut files = Vec::new();
    for ((data, sim), measured) in problem.data().zip(&simulated).zip(&problem.measured()) {
        let stem = data
            .path
            .file_stem()
            .map_or("data".into(), |s| s.to_string_lossy().into_owned());
        let svg = plot(&stem, data.time(), measured, &sim.outputs)?;
        files.push((dir.join(format!("{stem}.svg")), svg.into_bytes()));
    }
    let values: BTreeMap<String, f64> = fit
        .names
        .iter()
        .zip(&fit.estimates)
        .filter(|(n, _)| !n.starts_with(INITIAL))
        .map(|(n, v)| (n.clone(), *v))
        .collect();
    let text = model_text::with_values(source, &values).map_err(|name| {
        format!("error: `--out`: `{name}` has no single place in the model text to write its estimate into; fit it without `--out`")
    })?;
    let stem = model
        .file_stem()
        .map_or("model".into(), |s| s.to_string_lossy().into_owned());
    files.push((
        dir.join(format!("{stem}.fitted.chassis")),
        text.into_bytes(),
    ));
    Ok(files)
}

/// Measured (thin) against fitted (thick) outputs over time, one colour per
/// output.
fn plot(
    title: &str,
    t: &[f64],
    measured: &[(String, &[f64])],
    fitted: &[(String, Vec<f64>)],
) -> Result<String, String> {
    let fail = |e: &dyn std::fmt::Display| format!("error: cannot plot `{title}`: {e}");
    let all = measured
        .iter()
        .flat_map(|(_, v)| v.iter())
        .chain(fitted.iter().flat_map(|(_, v)| v.iter()));
    let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
        (a.min(v), b.max(v))
    });
    let pad = if hi > lo { 0.05 * (hi - lo) } else { 1.0 };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 480)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail(&e))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(format!("{title}: measured and fitted"), ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(t[0]..t[t.len() - 1], (lo - pad)..(hi + pad))
            .map_err(|e| fail(&e))?;
        chart
            .configure_mesh()
            .x_desc("t [s]")
            .draw()
            .map_err(|e| fail(&e))?;
        for (i, ((name, m), (_, f))) in measured.iter().zip(fitted).enumerate() {
            let color = Palette99::pick(i).to_rgba();
            for (label, values, width) in [("measured", *m, 1), ("fitted", f.as_slice(), 3)] {
                chart
                    .draw_series(LineSeries::new(
                        t.iter().copied().zip(values.iter().copied()),
                        color.stroke_width(width),
                    ))
                    .map_err(|e| fail(&e))?
                    .label(format!("{name} {label}"))
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(width))
                    });
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| fail(&e))?;
        root.present().map_err(|e| fail(&e))?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use crate::args::Cli;
    use clap::Parser;
    use std::collections::BTreeMap;
    use std::path::PathBuf;

    const MODEL: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../models/paper_diff_drive.chassis"
    );

    fn chassis(args: &[&str]) -> Result<String, String> {
        let cli = Cli::try_parse_from(std::iter::once("chassis").chain(args.iter().copied()))
            .map_err(|e| e.to_string())?;
        let mut out = Vec::new();
        crate::run(cli, &mut out)?;
        Ok(String::from_utf8(out).unwrap())
    }

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("chassis-identify-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir.join(name)
    }

    /// A Parquet file from `chassis simulate` (every column of the run)
    /// gives back the value that made it, as one JSON object, and `--out`
    /// writes a plot and a model file that runs at the estimate.
    #[test]
    fn parquet_data_gives_the_json_report_and_the_fitted_model() {
        let data = scratch("push.parquet");
        let data = data.to_str().unwrap();
        chassis(&[
            "simulate",
            MODEL,
            "--duration",
            "1",
            "--dt",
            "0.02",
            "--rtol",
            "1e-10",
            "--force",
            "right=0:0,0.5:0.4",
            "--force",
            "left=0:0,0.5:0.4",
            "--at",
            "friction.mu_k=0.04",
            "--out",
            data,
        ])
        .unwrap();
        let out = scratch("out");
        let report = chassis(&[
            "identify",
            MODEL,
            "--data",
            data,
            "--fit",
            "friction.mu_k=0..0.05@0.03",
            "--outputs",
            "v_right",
            "--weights",
            "v_right=1e-3",
            "--step",
            "0.002",
            "--json",
            "--out",
            out.to_str().unwrap(),
        ])
        .unwrap();
        let json: serde_json::Value = serde_json::from_str(&report).unwrap();
        let estimate = &json["estimates"]["friction.mu_k"];
        let mu_k = estimate["value"].as_f64().unwrap();
        assert!((mu_k - 0.04).abs() < 1e-5, "{report}");
        assert_eq!(estimate["bounds"], serde_json::json!([0.0, 0.05]));
        assert!(estimate["std_error"].as_f64().unwrap() > 0.0);
        assert_eq!(json["converged"], serde_json::json!(true));
        let model = chassis_runtime::load(&out.join("paper_diff_drive.fitted.chassis")).unwrap();
        let runtime = chassis_runtime::prepare(&model, "fitted", &BTreeMap::new()).unwrap();
        assert_eq!(runtime.values["friction.mu_k"], mu_k);
        let svg = std::fs::read_to_string(out.join("push.svg")).unwrap();
        assert!(svg.contains("v_right fitted"));
    }

    /// Each bad value names its flag; bad data name the file, row and
    /// column.
    #[test]
    fn bad_input_names_the_flag_or_the_row() {
        let data = scratch("good.csv");
        std::fs::write(
            &data,
            "t,F_right,F_left,v_right\n0,0,0,0\n0.1,0.3,0.3,0.01\n",
        )
        .unwrap();
        let data = data.to_str().unwrap();
        let identify = |fit: &str, extra: &[&str]| {
            let mut args = vec!["identify", MODEL, "--data", data, "--fit", fit];
            args.extend(extra);
            chassis(&args).unwrap_err()
        };
        let e = identify("friction.mu_x", &[]);
        assert!(e.starts_with("error: `--fit friction.mu_x`: `friction.mu_x` is not a value of the model; it has `r`, `b`"), "{e}");
        let e = identify("friction.mu_k=0.1..0", &[]);
        assert_eq!(
            e,
            "error: `--fit friction.mu_k=0.1..0`: the lower bound is above the upper bound"
        );
        let e = identify("friction.mu_k=0..1@2", &[]);
        assert_eq!(
            e,
            "error: `--fit friction.mu_k=0..1@2`: the start is outside the bounds"
        );
        let e = identify("friction.mu_k=0.1", &[]);
        assert_eq!(
            e,
            "error: `--fit friction.mu_k=0.1`: expected bounds `LO..HI`, not `0.1`"
        );
        let e = identify("friction.mu_k", &["--weights", "omega=0.1"]);
        assert!(
            e.starts_with("error: `--weights omega=..`: `omega` is not an output"),
            "{e}"
        );
        let nan = scratch("nan.csv");
        std::fs::write(&nan, "t,F_right,v_right\n0,0,0\n0.1,0.3,nan\n").unwrap();
        let nan = nan.to_str().unwrap();
        let e = chassis(&["identify", MODEL, "--data", nan, "--fit", "friction.mu_k"]).unwrap_err();
        assert_eq!(
            e,
            format!("error: `{nan}` row 2, column `v_right`: NaN is not a finite number")
        );
    }
}
