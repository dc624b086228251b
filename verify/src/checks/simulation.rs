//! Checks along simulated trajectories: the motion the simulator reports
//! satisfies the constraints, and friction only removes energy.

use super::kinematics::show;
use super::{CheckResult, Worst};
use crate::reference::frame::rotation;
use model_dsl::runtime::Runtime;
use model_dsl::sim::{
    simulate, Drive, EvaluatedPlant, InitialState, InitialVelocity, Scenario, SimConfig, Trajectory,
};
use model_dsl::SymMatrix;
use nalgebra::{DMatrix, DVector, Vector3};
use std::collections::BTreeMap;

/// Tolerance of the constraint residual along a trajectory, relative to the
/// largest term of the row: rounding level, since the simulator integrates
/// on the admissible motions (`eta`) and reports rim speeds from them.
pub const RESIDUAL_TOLERANCE: f64 = 1e-9;

/// Tolerance of an energy increase between two samples, relative to the
/// initial kinetic energy: the integrator's error control (`rtol = 1e-9`).
pub const ENERGY_TOLERANCE: f64 = 1e-7;

/// `A(q) q_dot = 0` at every sample of `trajectory` (simulated with
/// `runtime.plant`): `q` from the sample's pose and wheel angles, `q_dot`
/// from `R(phi) Sigma eta` and the rim speeds over the radii.
///
/// The samples carry the actuated wheels' angles only, so the rows checked
/// are those that mention no other coordinate (a passive castor's rows
/// involve its own angles and are left out, named in the detail).
/// `label` names the scenario in the check's name.
pub fn residual_along_trajectory(
    runtime: &Runtime,
    trajectory: &Trajectory,
    label: &str,
) -> CheckResult {
    let check = format!("trajectory-residual/{label}");
    let derivation = &runtime.derivation;
    let model = &derivation.robot;
    let a = &derivation.constraint_matrix;
    let wheels = runtime.wheels();
    let mut known: Vec<String> = ["x", "y", "phi"].map(String::from).to_vec();
    known.extend(wheels.iter().map(|w| format!("theta_{w}")));
    let unknown: Vec<usize> = (0..a.cols.len())
        .filter(|&j| !known.contains(&a.cols[j]))
        .collect();
    let (rows, skipped): (Vec<usize>, Vec<usize>) = (0..a.rows.len()).partition(|&i| {
        let row = a.matrix.row(i);
        unknown.iter().all(|&j| row.get(0, j).is_zero_literal())
            && unknown.iter().all(|&j| !mentions(&row, &a.cols[j]))
    });
    let coordinate = |name: &String| known.iter().position(|k| k == name);
    let mut worst = Worst::new(RESIDUAL_TOLERANCE);
    for sample in &trajectory.samples {
        let mut env: BTreeMap<String, f64> = runtime.values.clone();
        let mut q_dot = vec![0.0; known.len()];
        let body = runtime.plant.body_velocity(&sample.eta);
        let xi = rotation(sample.pose[2]) * Vector3::from(body);
        for (k, name) in ["x", "y", "phi"].iter().enumerate() {
            env.insert(name.to_string(), sample.pose[k]);
            q_dot[k] = xi[k];
        }
        for (i, w) in wheels.iter().enumerate() {
            env.insert(format!("theta_{w}"), sample.wheel_angle[i]);
            q_dot[3 + i] = sample.rim_speed[i] / runtime.plant.wheel_radius(i);
        }
        for &i in &rows {
            let row = match a.matrix.row(i).eval(&|s| env.get(s).copied()) {
                Ok(r) => r,
                Err(e) => {
                    return CheckResult::failed(
                        &check,
                        model,
                        RESIDUAL_TOLERANCE,
                        format!("row `{}` does not evaluate: {e}", a.rows[i]),
                    )
                }
            };
            let terms: Vec<f64> = (0..a.cols.len())
                .filter_map(|j| coordinate(&a.cols[j]).map(|k| row[(0, j)] * q_dot[k]))
                .collect();
            let scale = terms.iter().fold(f64::MIN_POSITIVE, |m, t| m.max(t.abs()));
            worst.compare(terms.iter().sum(), 0.0, scale, || {
                format!(
                    "row `{}` at t = {}, pose = {}",
                    a.rows[i],
                    sample.t,
                    show(&sample.pose)
                )
            });
        }
    }
    let mut detail = format!(
        "A(q) q_dot = 0 on {} rows at {} samples",
        rows.len(),
        trajectory.samples.len()
    );
    if !skipped.is_empty() {
        let names: Vec<&str> = skipped.iter().map(|&i| a.rows[i].as_str()).collect();
        detail.push_str(&format!(" (rows {names:?} involve unsampled coordinates)"));
    }
    worst.result(&check, model, &detail)
}

/// Whether any entry of `row` depends on `name`.
fn mentions(row: &SymMatrix, name: &str) -> bool {
    row.entries().iter().any(|e| e.mentions(name))
}

/// The kinetic energy `eta^T M eta / 2` with `M = Sigma^T M Sigma` the
/// plant's mass matrix (the energy of eq. 20's Lagrangian).
pub fn kinetic_energy(plant: &EvaluatedPlant, eta: &[f64]) -> f64 {
    let m: DMatrix<f64> = plant.mass_matrix();
    let v = DVector::from_column_slice(eta);
    0.5 * v.dot(&(&m * &v))
}

/// With zero traction force and the model's friction, the robot coasts from
/// `initial_eta` for `duration` s: the kinetic energy never increases from
/// one sample to the next (friction only removes energy, eq. 25-29) and
/// ends below where it started. The deviation is the largest increase
/// relative to the initial energy.
pub fn friction_dissipates(runtime: &Runtime, initial_eta: &[f64], duration: f64) -> CheckResult {
    const CHECK: &str = "friction-dissipates";
    let model = &runtime.derivation.robot;
    let fail = |detail: String| CheckResult::failed(CHECK, model, ENERGY_TOLERANCE, detail);
    let Some(friction) = runtime.friction.clone() else {
        return fail("the model has no friction block".to_string());
    };
    let scenario = Scenario {
        drive: Drive::OpenLoop(vec![Vec::new(); runtime.wheels().len()]),
        friction: Some(friction),
        initial: InitialState {
            pose: [0.0; 3],
            velocity: InitialVelocity::Eta(initial_eta.to_vec()),
        },
        angles: Default::default(),
    };
    let config = SimConfig {
        duration,
        dt: duration / 1000.0,
        ..SimConfig::default()
    };
    let trajectory = match simulate(&runtime.plant, &scenario, &config) {
        Ok(t) => t,
        Err(e) => return fail(format!("the simulation failed: {}", e.message)),
    };
    let energies: Vec<f64> = trajectory
        .samples
        .iter()
        .map(|s| kinetic_energy(&runtime.plant, &s.eta))
        .collect();
    let (Some(&first), Some(&last)) = (energies.first(), energies.last()) else {
        return fail("the simulation returned no samples".to_string());
    };
    if first <= 0.0 {
        return fail(format!(
            "the initial velocity {} has no kinetic energy",
            show(initial_eta)
        ));
    }
    if last >= first {
        return fail(format!(
            "the kinetic energy went from {first:e} J to {last:e} J in {duration} s of coasting"
        ));
    }
    let mut worst = Worst::new(ENERGY_TOLERANCE);
    for (k, pair) in energies.windows(2).enumerate() {
        let increase = (pair[1] - pair[0]).max(0.0);
        worst.compare(increase, 0.0, first, || {
            format!("t = {}", trajectory.samples[k + 1].t)
        });
    }
    worst.result(
        CHECK,
        model,
        &format!(
            "coasting from eta = {} for {duration} s, kinetic energy {first:.3e} J -> {last:.3e} J",
            show(initial_eta)
        ),
    )
}
