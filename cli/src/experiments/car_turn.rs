//! `chassis experiment car-turn`: the car of `models/car.chassis` under its
//! PI loop at a cruising speed steers into a left turn, holds it and steers
//! out again, with and without friction. Its table sets the turning radius
//! against the geometry's, the speed the turn costs against what the energy
//! alone would, and the held turn's forces against the friction law; the
//! predictions come from the hand-written bicycle model
//! (`verify::reference::car`) and the model's friction laws.

use super::common::{path_series, run_one, save_csv, time_series, Report, SAMPLE_INTERVAL};
use crate::output::csv::write_atomically;
use crate::output::plot::{line_plot_with_legend, Series};
use crate::output::table::fixed;
use chassis_runtime::columns::body_velocity;
use chassis_runtime::{Input, Run};
use model_dsl::runtime::Runtime;
use model_dsl::sim::{Integrator, Sample, Trajectory};
use nalgebra::{Matrix3, Vector3};
use plotters::prelude::SeriesLabelPosition;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use verify::reference::car;

/// The loop's setpoint: the forward speed of the rear axle's midpoint [m/s].
const SPEED: f64 = 0.5;

/// The steered wheel, the car's independent one (the left follows it).
const WHEEL: &str = "front_right";

/// Its own steering angle in the held turn [rad], to the left: 17 degrees,
/// a turn of about 2.7 wheelbases' radius.
const TURN: f64 = 0.3;

/// Straight ahead until here [s]: 20 of the loop's time constants (its
/// double pole is at -10 1/s) to reach the setpoint from rest.
const STEER_IN: f64 = 2.0;

/// The end of the ramp into the turn [s]; the angle is held from here ...
const HOLD: f64 = 2.5;

/// ... to here [s], about 155 degrees of the circle at the setpoint.
const HOLD_END: f64 = 5.0;

/// Straight ahead again from here [s].
const STEER_OUT: f64 = 5.5;

/// Simulated seconds: 2.5 s after the turn for the speed to settle.
const DURATION: f64 = 8.0;

/// Runs both cases with `integrator`, writes their CSV files, the plots and
/// the table to `dir`, and returns the table.
pub fn run(runtime: &Runtime, dir: &Path, integrator: Integrator) -> Result<Report, String> {
    let p = car::Params::default();
    let beta = runtime
        .dynamics
        .angles
        .iter()
        .position(|b| *b == format!("beta_{WHEEL}"))
        .ok_or_else(|| format!("error: the car's model has no steered wheel `{WHEEL}`"))?;
    let simulate = |friction| run_one(runtime, &plan(friction, integrator));
    let free = simulate(false)?;
    let friction = simulate(true)?;
    let mut files = Vec::new();
    save_csv(runtime, dir, "car_turn_no_friction.csv", &free, &mut files)?;
    save_csv(runtime, dir, "car_turn_friction.csv", &friction, &mut files)?;

    let cases = [
        Case::of(runtime, &p, beta, &free)?,
        Case::of(runtime, &p, beta, &friction)?,
    ];
    plots(runtime, dir, [&free, &friction], &cases[1], &mut files)?;
    let table = table(runtime, &p, [&free, &friction], &cases)?;
    let path = dir.join("car_turn_table.txt");
    write_atomically(&path, &table)?;
    files.push(path);
    Ok(Report { table, files })
}

/// The run, as `chassis simulate models/car.chassis --setpoint v=0.5 --delta
/// front_right=0:0,2:0,2.5:0.3,5:0.3,5.5:0 --duration 8` (with
/// `--no-friction` for `friction = false`): the wheel's angle from straight
/// ahead (docs/experiments.md, "The car's turn", and a test check the two
/// agree).
fn plan(friction: bool, integrator: Integrator) -> Run {
    Run {
        duration: DURATION,
        dt: SAMPLE_INTERVAL,
        integrator,
        input: Input::Setpoint(BTreeMap::from([("v".to_string(), SPEED)])),
        initial: BTreeMap::new(),
        friction,
        steer: Vec::new(),
        delta: vec![(
            WHEEL.to_string(),
            vec![
                (0.0, 0.0),
                (STEER_IN, 0.0),
                (HOLD, TURN),
                (HOLD_END, TURN),
                (STEER_OUT, 0.0),
            ],
        )],
    }
}

/// A circle in the plane [m].
#[derive(Clone, Copy, Debug)]
struct Circle {
    centre: (f64, f64),
    radius: f64,
}

impl Circle {
    /// `n` points around it, the first repeated at the end.
    fn points(&self, n: usize) -> Vec<(f64, f64)> {
        (0..=n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                (
                    self.centre.0 + self.radius * a.cos(),
                    self.centre.1 + self.radius * a.sin(),
                )
            })
            .collect()
    }
}

/// The least-squares circle through `points` (Kasa's algebraic fit:
/// `x^2 + y^2 + D x + E y + F = 0` linear in `D, E, F`, exact for points on
/// a circle), about their mean for conditioning, and the rms distance of the
/// points from it; `None` for fewer than 3 points or collinear ones.
fn fit_circle(points: &[(f64, f64)]) -> Option<(Circle, f64)> {
    if points.len() < 3 {
        return None;
    }
    let n = points.len() as f64;
    let mean = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x / n, b + y / n));
    let (mut normal, mut rhs) = (Matrix3::zeros(), Vector3::zeros());
    for (x, y) in points {
        let row = Vector3::new(x - mean.0, y - mean.1, 1.0);
        normal += row * row.transpose();
        rhs -= row * (row[0] * row[0] + row[1] * row[1]);
    }
    let [d, e, f] = normal.lu().solve(&rhs)?.into();
    let squared = (d * d + e * e) / 4.0 - f;
    if !(squared.is_finite() && squared > 0.0) {
        return None;
    }
    let circle = Circle {
        centre: (mean.0 - d / 2.0, mean.1 - e / 2.0),
        radius: squared.sqrt(),
    };
    let residual = points
        .iter()
        .map(|(x, y)| {
            let off = (x - circle.centre.0).hypot(y - circle.centre.1) - circle.radius;
            off * off / n
        })
        .sum::<f64>()
        .sqrt();
    Some((circle, residual))
}

/// The samples of `t` from `from` to `to` [s], both included.
fn during(t: &Trajectory, from: f64, to: f64) -> impl Iterator<Item = &Sample> {
    let half = SAMPLE_INTERVAL / 2.0;
    t.samples
        .iter()
        .filter(move |s| s.t >= from - half && s.t <= to + half)
}

/// The sample of `t` at `time` [s].
fn sample_at(t: &Trajectory, time: f64) -> Result<&Sample, String> {
    during(t, time, time)
        .next()
        .ok_or_else(|| format!("error: the car's run has no sample at {time} s"))
}

/// The forward speed `v` of the rear axle's midpoint [m/s] (the CSV's `v`).
fn speed(runtime: &Runtime, s: &Sample) -> f64 {
    body_velocity(runtime, s)[0]
}

/// What one run shows.
struct Case {
    /// The steered wheel's angle `beta_front_right` in the held turn [rad].
    beta: f64,
    /// The radius the geometry predicts, signed (positive to the left) [m].
    predicted: f64,
    /// The circle of that radius the car enters at the start of the hold.
    predicted_circle: Circle,
    /// The circle fitted to the held turn's positions, and the rms residual.
    fitted: (Circle, f64),
    /// `(t, v)` at the lowest speed from the start of steering to the end of
    /// the hold [s, m/s].
    lowest_in: (f64, f64),
    /// `(t, v)` at the lowest speed from the end of the hold on.
    lowest_out: (f64, f64),
    /// `(t, v)` at the highest speed from the start of steering on.
    highest: (f64, f64),
}

impl Case {
    fn of(runtime: &Runtime, p: &car::Params, beta: usize, t: &Trajectory) -> Result<Case, String> {
        let start = sample_at(t, HOLD)?;
        let angle = start.angles[beta];
        let predicted = car::turning_radius(p, car::steering_angle(p, angle));
        let [x, y, phi] = start.pose;
        let predicted_circle = Circle {
            centre: (x - predicted * phi.sin(), y + predicted * phi.cos()),
            radius: predicted.abs(),
        };
        let held: Vec<(f64, f64)> = during(t, HOLD, HOLD_END)
            .map(|s| (s.pose[0], s.pose[1]))
            .collect();
        let fitted = fit_circle(&held)
            .ok_or("error: the car's held turn is not a circle: its positions do not fit one")?;
        let speeds = |from, to| during(t, from, to).map(|s| (s.t, speed(runtime, s)));
        let empty = || format!("error: the car's run ends before {STEER_IN} s");
        let lowest = |from, to| {
            speeds(from, to)
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .ok_or_else(empty)
        };
        Ok(Case {
            beta: angle,
            predicted,
            predicted_circle,
            fitted,
            lowest_in: lowest(STEER_IN, HOLD_END)?,
            lowest_out: lowest(HOLD_END, DURATION)?,
            highest: speeds(STEER_IN, DURATION)
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .ok_or_else(empty)?,
        })
    }
}

/// When the speed and force plots start [s]: after the launch, whose
/// saturated forces (1.5 N) and speed from 0 would dwarf the turn's.
const PLOTS_FROM: f64 = 1.0;

/// The samples of `t` the speed and force plots show.
fn plotted(t: &Trajectory) -> &[Sample] {
    &t.samples[t.samples.partition_point(|s| s.t < PLOTS_FROM)..]
}

/// The paths with the circle predicted for the friction run's entry into
/// the turn (the other run's differs by millimetres), the speed, and the
/// forces on the rear wheels with friction.
fn plots(
    runtime: &Runtime,
    dir: &Path,
    [free, friction]: [&Trajectory; 2],
    case: &Case,
    files: &mut Vec<PathBuf>,
) -> Result<(), String> {
    let path = dir.join("car_turn_path.svg");
    line_plot_with_legend(
        &path,
        "Car turn: the path of the rear axle's midpoint",
        ("x [m]", "y [m]"),
        &[
            path_series("without friction", free),
            path_series("with friction", friction),
            Series {
                label: format!(
                    "predicted circle, R = L / tan(delta) = {} m",
                    fixed(case.predicted.abs(), 4)
                ),
                points: case.predicted_circle.points(360),
            },
        ],
        true,
        SeriesLabelPosition::UpperLeft,
    )?;
    files.push(path);

    let path = dir.join("car_turn_speed.svg");
    let (free_shown, friction_shown) = (plotted(free), plotted(friction));
    line_plot_with_legend(
        &path,
        &format!(
            "Car turn: forward speed from {PLOTS_FROM} s, setpoint {SPEED} m/s, steering {STEER_IN}-{STEER_OUT} s"
        ),
        ("t [s]", "v [m/s]"),
        &[
            time_series("without friction", free_shown, |s| speed(runtime, s)),
            time_series("with friction", friction_shown, |s| speed(runtime, s)),
        ],
        false,
        SeriesLabelPosition::LowerRight,
    )?;
    files.push(path);

    let path = dir.join("car_turn_forces.svg");
    let mut series = Vec::new();
    for (i, w) in runtime.wheels().iter().enumerate() {
        series.push(time_series(
            &format!("traction F_{w}"),
            friction_shown,
            |s| s.force[i],
        ));
        series.push(time_series(
            &format!("friction Ffr_{w}"),
            friction_shown,
            |s| s.friction[i],
        ));
    }
    line_plot_with_legend(
        &path,
        &format!("Car turn: forces on the rear wheels from {PLOTS_FROM} s, with friction"),
        ("t [s]", "force [N]"),
        &series,
        false,
        SeriesLabelPosition::UpperRight,
    )?;
    files.push(path);
    Ok(())
}

/// The table: radius, speed and forces.
fn table(
    runtime: &Runtime,
    p: &car::Params,
    [free, friction]: [&Trajectory; 2],
    cases: &[Case; 2],
) -> Result<String, String> {
    let straight = car::front_wheel_angles(p, 0.0)[0];
    let own = cases[1].beta - straight;
    let delta = car::steering_angle(p, cases[1].beta);
    let mut out = format!(
        "car turn (models/car.chassis): the PI loop at v = {SPEED} m/s; the front right wheel \
         steered {TURN} rad left over {STEER_IN}-{HOLD} s, held to {HOLD_END} s, straight \
         again by {STEER_OUT} s\n"
    );
    let _ = writeln!(
        out,
        "  {:<58} {:>10}",
        "front right wheel's own angle delta_R [rad]",
        fixed(own, 6)
    );
    let _ = writeln!(
        out,
        "  {:<58} {:>10}",
        "L / tan(delta_R), the wheel's angle taken as the car's [m]",
        fixed(car::turning_radius(p, own), 6)
    );
    let _ = writeln!(
        out,
        "  {:<58} {:>10}",
        "bicycle angle delta, tan(delta) = L / (L/tan(delta_R) - w)",
        fixed(delta, 6)
    );
    let _ = writeln!(
        out,
        "  {:<58} {:>10}",
        "predicted radius L / tan(delta) [m]",
        fixed(cases[1].predicted, 6)
    );
    let _ = writeln!(out, "  {:<58} {:>12} {:>12}", "", "no friction", "friction");
    let row = |out: &mut String, label: &str, [a, b]: [String; 2]| {
        let _ = writeln!(out, "  {label:<58} {a:>12} {b:>12}");
    };
    let both = |f: &dyn Fn(&Case) -> String| [f(&cases[0]), f(&cases[1])];
    row(
        &mut out,
        &format!("measured radius, circle fit over {HOLD}-{HOLD_END} s [m]"),
        both(&|c| fixed(c.fitted.0.radius, 6)),
    );
    row(
        &mut out,
        "  the fit's rms residual [m]",
        both(&|c| format!("{:.1e}", c.fitted.1)),
    );
    row(
        &mut out,
        "  measured - predicted [m]",
        both(&|c| format!("{:.1e}", c.fitted.0.radius - c.predicted.abs())),
    );
    row(
        &mut out,
        &format!("speed lost in the turn, {SPEED} - lowest v over {STEER_IN}-{HOLD_END} s [m/s]"),
        both(&|c| fixed(SPEED - c.lowest_in.1, 6)),
    );
    row(&mut out, "  at t [s]", both(&|c| fixed(c.lowest_in.0, 3)));
    // With no force and no friction v^2 (m + J tan^2(delta)/L^2) is constant
    // (conventions.md): what the turn would cost without the loop.
    let coasting = SPEED * (car::effective_mass(p, 0.0) / car::effective_mass(p, delta)).sqrt();
    row(
        &mut out,
        "  a coasting car would lose (its energy kept) [m/s]",
        [fixed(SPEED - coasting, 6), "-".into()],
    );
    row(
        &mut out,
        &format!("highest v from {STEER_IN} s on [m/s]"),
        both(&|c| fixed(c.highest.1, 6)),
    );
    row(&mut out, "  at t [s]", both(&|c| fixed(c.highest.0, 3)));
    row(
        &mut out,
        &format!("lowest v from {HOLD_END} s on, steering out [m/s]"),
        both(&|c| fixed(c.lowest_out.1, 6)),
    );
    row(&mut out, "  at t [s]", both(&|c| fixed(c.lowest_out.0, 3)));
    let ends = [free, friction].map(|t| t.samples.last().map(|s| speed(runtime, s)));
    let [Some(free_end), Some(friction_end)] = ends else {
        return Err("error: the car's run has no samples".into());
    };
    row(
        &mut out,
        &format!("|v - {SPEED}| at the end, {DURATION} s [m/s]"),
        [free_end, friction_end].map(|v| format!("{:.1e}", (v - SPEED).abs())),
    );
    let held_free = sample_at(free, HOLD_END)?;
    row(
        &mut out,
        &format!("largest traction in the held turn at {HOLD_END} s [N]"),
        [
            format!(
                "{:.1e}",
                held_free.force.iter().fold(0.0, |m: f64, f| m.max(f.abs()))
            ),
            "-".into(),
        ],
    );
    let _ = writeln!(
        out,
        "  {:<34} {:>12} {:>12} {:>12} {:>12} {:>12}",
        "forces with friction [N]", "rim v [m/s]", "F", "Ffr", "law(v)", "split"
    );
    let end = friction
        .samples
        .last()
        .ok_or("error: the car's run has no samples")?;
    forces(
        &mut out,
        runtime,
        sample_at(friction, HOLD_END)?,
        "held turn",
    )?;
    forces(&mut out, runtime, end, "straight")?;
    out.push_str(
        "  law(v): the friction law at the rim speed; split: the loop's least-squares split \
         of its one generalised force,\n  F_i = v_i sum_j v_j law(v_j) / sum_j v_j^2\n",
    );
    Ok(out)
}

/// The friction run's forces at `s`: per actuated wheel its rim speed,
/// traction and friction, the friction law at that rim speed, and the
/// traction the loop's split predicts in steady state; then the wheels' net
/// power.
///
/// The loop has one channel, the generalised force along `eta_1`, and
/// splits it by least squares, so each wheel's traction is proportional to
/// its force map entry, which is its rim speed per unit `eta_1`: `F_i = v_i
/// sum_j v_j F_j / sum_j v_j^2`. In steady state the kinetic energy is
/// constant, so the net power `sum_j v_j (F_j - Ffr_j)` is 0 and `sum_j v_j
/// F_j = sum_j v_j Ffr_j`. Straight ahead the rim speeds are equal and each
/// wheel's traction is its friction; in a turn the outer wheel pushes more
/// than its friction and the inner one less.
fn forces(out: &mut String, runtime: &Runtime, s: &Sample, when: &str) -> Result<(), String> {
    let laws = runtime
        .friction
        .as_ref()
        .ok_or("error: the car's model has no `friction` block")?;
    let law: Vec<f64> = s
        .rim_speed
        .iter()
        .zip(laws)
        .map(|(v, l)| l.sliding(*v))
        .collect();
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let v = &s.rim_speed;
    let scale = dot(v, &law) / dot(v, v);
    for (i, w) in runtime.wheels().iter().enumerate() {
        let _ = writeln!(
            out,
            "    {:<32} {:>12} {:>12} {:>12} {:>12} {:>12}",
            format!("{when}, {} s, {w}", fixed(s.t, 1)),
            fixed(v[i], 6),
            fixed(s.force[i], 6),
            fixed(s.friction[i], 6),
            fixed(law[i], 6),
            fixed(v[i] * scale, 6)
        );
    }
    let net: Vec<f64> = s
        .force
        .iter()
        .zip(&s.friction)
        .map(|(f, r)| f - r)
        .collect();
    let _ = writeln!(
        out,
        "      {:<30} {:>12.1e}",
        "net power sum v (F - Ffr) [W]",
        dot(v, &net)
    );
    Ok(())
}
