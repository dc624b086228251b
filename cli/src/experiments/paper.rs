//! The seed paper's two experiments (section 3): the open loop of Fig. 7, 8
//! (a trapezoid force, with and without friction) and the closed loop of
//! Fig. 9, 10 (the PI loop on the unit circle, kinematic against dynamic
//! models).

use super::common::{
    path_series, run_one, save_csv, time_series, wheel_index, Report, SAMPLE_INTERVAL,
};
use crate::output::csv::write_atomically;
use crate::output::plot::{line_plot, line_plot_with_legend, path_plot_with_inset, Inset, Series};
use crate::output::table::fixed;
use chassis_runtime::{Input, Named, Run};
use model_dsl::runtime::Runtime;
use model_dsl::sim::{Integrator, Trajectory};
use plotters::prelude::SeriesLabelPosition;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The paper's experiment definitions (section 3), shared with `verify`'s
/// checks along them.
pub use verify::paper::{
    trapezoid_knots, CLOSED_LOOP_DURATION, LEFT_SHARE, OPEN_LOOP_DURATION, SETPOINT, TRAPEZOID,
};

/// A run of the paper's robot over `duration` at the experiments' sample
/// interval, at rest at the origin, friction on, open loop with no force.
fn run(duration: f64, integrator: Integrator) -> Run {
    Run {
        duration,
        dt: SAMPLE_INTERVAL,
        integrator,
        input: Input::Forces(Vec::new()),
        initial: Named::new(),
        friction: true,
        steer: Vec::new(),
        delta: Vec::new(),
    }
}

/// The forces on wheel `right` over time (paper Fig. 8, 10): traction,
/// friction and the net force, as `dir/name`.
fn forces_plot(
    dir: &Path,
    name: &str,
    figure: &str,
    friction: &Trajectory,
    right: usize,
    files: &mut Vec<PathBuf>,
) -> Result<(), String> {
    let path = dir.join(name);
    line_plot(
        &path,
        &format!("{figure}: forces on the right wheel, with friction"),
        "t [s]",
        "force [N]",
        &[
            time_series("traction F_R", &friction.samples, |s| s.force[right]),
            time_series("friction Ffr_R", &friction.samples, |s| s.friction[right]),
            time_series("net F_R - Ffr_R", &friction.samples, |s| {
                s.force[right] - s.friction[right]
            }),
        ],
        false,
    )?;
    files.push(path);
    Ok(())
}

/// The first time after which every later sample is at rest with every
/// wheel stuck, if the run ends that way.
fn stop_time(t: &Trajectory) -> Option<f64> {
    let last = t.samples.last()?;
    if !last.stuck.iter().all(|&s| s) {
        return None;
    }
    let moving = t
        .samples
        .iter()
        .rposition(|s| !s.stuck.iter().all(|&x| x))?;
    t.samples.get(moving + 1).map(|s| s.t)
}

fn stop_label(t: &Trajectory) -> String {
    stop_time(t).map_or_else(|| "never".to_string(), |t| format!("{t:.4}"))
}

fn final_pose(t: &Trajectory) -> [f64; 3] {
    t.samples.last().map_or([0.0; 3], |s| s.pose)
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// How long before the end the inset of Fig. 9 shows each path: at the
/// paper's 0.5 m/s, 0.25 m of path, more than the window holds.
const INSET_TAIL: f64 = 0.5;

/// The inset of Fig. 9: the end points of `runs` magnified, a square window
/// around them with a quarter of their spread as margin, and the last
/// [`INSET_TAIL`] seconds of each path (the start, which passes the same
/// place, left out).
fn end_inset(runs: &[&Trajectory]) -> Inset {
    let ends: Vec<[f64; 3]> = runs.iter().map(|t| final_pose(t)).collect();
    let fold = |i: usize| {
        ends.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p[i]), hi.max(p[i]))
            })
    };
    let ((x0, x1), (y0, y1)) = (fold(0), fold(1));
    let spread = (x1 - x0).max(y1 - y0).max(1e-3);
    let half = 0.75 * spread;
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let window = (cx - half, cx + half, cy - half, cy + half);
    let end = runs
        .iter()
        .filter_map(|t| t.samples.last())
        .fold(0.0, |e: f64, s| e.max(s.t));
    let series = runs
        .iter()
        .map(|t| Series {
            label: String::new(),
            points: t
                .samples
                .iter()
                .filter(|s| s.t >= end - INSET_TAIL)
                .map(|s| (s.pose[0], s.pose[1]))
                .collect(),
        })
        .collect();
    Inset {
        title: format!("the end points, {:.0} mm across", 2000.0 * half),
        window,
        series,
    }
}

/// Each of `others`' distance from `reference` in the plane at every sample
/// time, `(t, [d_1, ..])` [s, m]: the runs share the output schedule.
fn deviations<const N: usize>(
    reference: &Trajectory,
    others: &[&Trajectory; N],
) -> Result<Vec<(f64, [f64; N])>, String> {
    if others
        .iter()
        .any(|o| o.samples.len() != reference.samples.len())
    {
        return Err("error: the closed-loop runs have different sample times".to_string());
    }
    reference
        .samples
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let mut d = [0.0; N];
            for (d, o) in d.iter_mut().zip(others) {
                let s = &o.samples[i];
                if s.t != r.t {
                    return Err(format!(
                        "error: the closed-loop runs sample at {} s and {} s",
                        r.t, s.t
                    ));
                }
                *d = distance(r.pose, s.pose);
            }
            Ok((r.t, d))
        })
        .collect()
}

/// The data of `closed_loop_deviation.svg`: `t`, then the no-friction and
/// the friction path's distance from the kinematic one [m].
fn deviation_csv(rows: &[(f64, [f64; 2])]) -> String {
    let mut out = String::from("t,d_no_friction,d_friction\n");
    for (t, [a, b]) in rows {
        let _ = writeln!(out, "{t},{a},{b}");
    }
    out
}

pub fn open_loop(runtime: &Runtime, dir: &Path, integrator: Integrator) -> Result<Report, String> {
    let right = wheel_index(runtime, "right")?;
    let with = Run {
        input: Input::Forces(vec![
            ("right".to_string(), TRAPEZOID.to_vec()),
            ("left".to_string(), trapezoid_knots(LEFT_SHARE)),
        ]),
        friction: true,
        ..run(OPEN_LOOP_DURATION, integrator)
    };
    let without = Run {
        friction: false,
        ..with.clone()
    };
    let friction = run_one(runtime, &with)?;
    let free = run_one(runtime, &without)?;
    let mut files = Vec::new();
    save_csv(
        runtime,
        dir,
        "open_loop_friction.csv",
        &friction,
        &mut files,
    )?;
    save_csv(runtime, dir, "open_loop_no_friction.csv", &free, &mut files)?;
    let path = dir.join("open_loop_trajectory.svg");
    line_plot(
        &path,
        "Open loop (paper Fig. 7): trapezoid force, with and without friction",
        "x [m]",
        "y [m]",
        &[
            path_series("without friction", &free),
            path_series("with friction", &friction),
        ],
        true,
    )?;
    files.push(path);
    forces_plot(
        dir,
        "open_loop_forces.svg",
        "Open loop (paper Fig. 8)",
        &friction,
        right,
        &mut files,
    )?;

    let mut table = String::from("open loop (paper Fig. 7, 8)\n");
    let (pf, pn) = (final_pose(&friction), final_pose(&free));
    let after = |t: &Trajectory| {
        let end = t.samples.last().expect("a trajectory has samples");
        let later = t
            .samples
            .iter()
            .find(|s| s.t >= TRAPEZOID[3].0)
            .unwrap_or(end);
        (later.eta.clone(), end.eta.clone())
    };
    let (free_at_end_of_force, free_end) = after(&free);
    let _ = writeln!(
        table,
        "  {:<38} {:>12} {:>12}",
        "", "no friction", "friction"
    );
    let _ = writeln!(
        table,
        "  {:<38} {:>12.4} {:>12.4}",
        "final x [m]", pn[0], pf[0]
    );
    let _ = writeln!(
        table,
        "  {:<38} {:>12.4} {:>12.4}",
        "final y [m]", pn[1], pf[1]
    );
    let _ = writeln!(
        table,
        "  {:<38} {:>12.4} {:>12.4}",
        "final phi [rad]", pn[2], pf[2]
    );
    let (v_end_f, w_end_f) = end_velocity(&friction);
    let _ = writeln!(
        table,
        "  {:<38} {:>12.4} {:>12.4}",
        "final v [m/s]", free_end[0], v_end_f
    );
    let _ = writeln!(
        table,
        "  {:<38} {:>12.4} {:>12.4}",
        "final omega [rad/s]",
        free_end.get(1).copied().unwrap_or(0.0),
        w_end_f
    );
    let radius = free_at_end_of_force[0] / free_at_end_of_force.get(1).copied().unwrap_or(0.0);
    let _ = writeln!(
        table,
        "  {:<38} {:>12.4} {:>12}",
        "circle radius v/omega after 1.5 s [m]", radius, "-"
    );
    let _ = writeln!(
        table,
        "  {:<38} {:>12} {:>12}",
        "stop time [s]",
        stop_label(&free),
        stop_label(&friction)
    );
    let _ = writeln!(
        table,
        "  {:<38} {:>12.4}",
        "distance between final positions [m]",
        distance(pf, pn)
    );
    Ok(Report { table, files })
}

fn end_velocity(t: &Trajectory) -> (f64, f64) {
    let end = t.samples.last().expect("a trajectory has samples");
    (end.eta[0], end.eta.get(1).copied().unwrap_or(0.0))
}

pub fn closed_loop(
    runtime: &Runtime,
    dir: &Path,
    integrator: Integrator,
) -> Result<Report, String> {
    let right = wheel_index(runtime, "right")?;
    let setpoint: Named = runtime.eta().iter().cloned().zip(SETPOINT).collect();
    let closed = |friction| Run {
        input: Input::Setpoint(setpoint.clone()),
        friction,
        ..run(CLOSED_LOOP_DURATION, integrator)
    };
    let kinematic = Run {
        input: Input::Kinematic(setpoint.clone()),
        ..run(CLOSED_LOOP_DURATION, integrator)
    };
    let ideal = run_one(runtime, &kinematic)?;
    let free = run_one(runtime, &closed(false))?;
    let friction = run_one(runtime, &closed(true))?;
    let mut files = Vec::new();
    save_csv(
        runtime,
        dir,
        "closed_loop_kinematic.csv",
        &ideal,
        &mut files,
    )?;
    save_csv(
        runtime,
        dir,
        "closed_loop_no_friction.csv",
        &free,
        &mut files,
    )?;
    save_csv(
        runtime,
        dir,
        "closed_loop_friction.csv",
        &friction,
        &mut files,
    )?;
    let runs = [&ideal, &free, &friction];
    let path = dir.join("closed_loop_trajectory.svg");
    path_plot_with_inset(
        &path,
        "Closed loop (paper Fig. 9): unit circle, kinematic and dynamic models",
        &[
            path_series("kinematic (ideal)", &ideal),
            path_series("dynamics, no friction", &free),
            path_series("dynamics with friction", &friction),
        ],
        &end_inset(&runs),
    )?;
    files.push(path);
    let deviation = deviations(&ideal, &[&free, &friction])?;
    let path = dir.join("closed_loop_deviation.csv");
    write_atomically(&path, &deviation_csv(&deviation))?;
    files.push(path);
    let path = dir.join("closed_loop_deviation.svg");
    // The lower right holds only the kinematic path's own distance, 0.
    line_plot_with_legend(
        &path,
        "Closed loop (paper Fig. 9): each path's distance from the kinematic one",
        ("t [s]", "distance from the kinematic path [m]"),
        &[
            Series {
                label: "kinematic (ideal)".to_string(),
                points: deviation.iter().map(|&(t, _)| (t, 0.0)).collect(),
            },
            Series {
                label: "dynamics, no friction".to_string(),
                points: deviation.iter().map(|&(t, d)| (t, d[0])).collect(),
            },
            Series {
                label: "dynamics with friction".to_string(),
                points: deviation.iter().map(|&(t, d)| (t, d[1])).collect(),
            },
        ],
        false,
        SeriesLabelPosition::LowerRight,
    )?;
    files.push(path);
    forces_plot(
        dir,
        "closed_loop_forces.svg",
        "Closed loop (paper Fig. 10)",
        &friction,
        right,
        &mut files,
    )?;

    let mut table = String::from("closed loop (paper Fig. 9, 10), one lap of the unit circle\n");
    let _ = writeln!(
        table,
        "  {:<26} {:>10} {:>10} {:>10} {:>12} {:>12}",
        "model", "x [m]", "y [m]", "phi [rad]", "|e_v| [m/s]", "|e_w| [rad/s]"
    );
    for (name, t) in [
        ("kinematic", &ideal),
        ("dynamics, no friction", &free),
        ("dynamics with friction", &friction),
    ] {
        let p = final_pose(t);
        let (v, w) = end_velocity(t);
        let _ = writeln!(
            table,
            "  {:<26} {:>10} {:>10} {:>10} {:>12.2e} {:>12.2e}",
            name,
            fixed(p[0], 4),
            fixed(p[1], 4),
            fixed(p[2], 4),
            (SETPOINT[0] - v).abs(),
            (SETPOINT[1] - w).abs()
        );
    }
    let (pi, pn, pf) = (final_pose(&ideal), final_pose(&free), final_pose(&friction));
    let _ = writeln!(
        table,
        "  final distance kinematic - no friction:   {:.4} m",
        distance(pi, pn)
    );
    let _ = writeln!(
        table,
        "  final distance kinematic - friction:      {:.4} m",
        distance(pi, pf)
    );
    let _ = writeln!(
        table,
        "  final distance no friction - friction:    {:.4} m",
        distance(pn, pf)
    );
    let end = friction.samples.last().expect("a trajectory has samples");
    for (i, w) in runtime.wheels().iter().enumerate() {
        let _ = writeln!(
            table,
            "  steady state, wheel {w}: traction {} N, friction {} N at {} m/s",
            fixed(end.force[i], 6),
            fixed(end.friction[i], 6),
            fixed(end.rim_speed[i], 6)
        );
    }
    Ok(Report { table, files })
}
