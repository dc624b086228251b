//! The model file's `controller` block as the stepping algorithm's
//! [`Controller`]: gains checked and broadcast to the channels, the body
//! loop's allocation `pinv(force_map)`. The loop itself (conditional
//! integration, the slide along the force limit) is `chassis_sim::pi_loop`.

use super::SimError;
use crate::model::LoopKind;
use chassis_sim::{Controller, Measured};
use nalgebra::DMatrix;

/// The controller of the model file's `controller` block, numerically.
///
/// Gains per channel (one value is shared by every channel): for
/// `LoopKind::Body` the channels are the mobility velocities `eta` (for the
/// paper `v` then `omega`; `kp` in N/(m/s) and N m/(rad/s), `ki` in N/m and
/// N m/rad); for `LoopKind::Wheels` the rim speeds of the actuated wheels
/// (`kp` in N/(m/s), `ki` in N/m). `force_limit` (N, > 0, may be infinite)
/// bounds every wheel's traction force.
#[derive(Clone, Debug, PartialEq)]
pub struct PiConfig {
    pub loop_kind: LoopKind,
    pub kp: Vec<f64>,
    pub ki: Vec<f64>,
    pub force_limit: f64,
}

/// The numeric controller of `config` for a plant with the given
/// `force_map` (`k x wheels`).
pub(crate) fn controller<const NA: usize, const NC: usize>(
    config: &PiConfig,
    force_map: &DMatrix<f64>,
) -> Result<Controller<f64, NA, NC>, SimError> {
    let (k, n) = force_map.shape();
    let channels = match config.loop_kind {
        LoopKind::Body => k,
        LoopKind::Wheels => n,
    };
    let kp = broadcast("kp", &config.kp, channels)?;
    let ki = broadcast("ki", &config.ki, channels)?;
    if config.force_limit.is_nan() || config.force_limit <= 0.0 {
        return Err(SimError::new(format!(
            "`force_limit = {}` must be > 0",
            config.force_limit
        )));
    }
    let alloc = match config.loop_kind {
        LoopKind::Body => pseudo_inverse(force_map)?,
        LoopKind::Wheels => DMatrix::identity(n, n),
    };
    let mut c = Controller {
        measured: match config.loop_kind {
            LoopKind::Body => Measured::Body,
            LoopKind::Wheels => Measured::Wheels,
        },
        channels,
        kp: [0.0; NC],
        ki: [0.0; NC],
        limit: config.force_limit,
        alloc: [[0.0; NC]; NA],
    };
    c.kp[..channels].copy_from_slice(&kp);
    c.ki[..channels].copy_from_slice(&ki);
    for i in 0..n {
        for ch in 0..channels {
            c.alloc[i][ch] = alloc[(i, ch)];
        }
    }
    Ok(c)
}

/// Checks a setpoint for a loop of `channels` channels measuring `what`.
pub(crate) fn check_setpoint<const NC: usize>(
    setpoint: &[f64],
    channels: usize,
    what: &str,
) -> Result<[f64; NC], SimError> {
    if setpoint.len() != channels {
        return Err(SimError::new(format!(
            "the setpoint has {} values; the loop needs one per channel ({channels} {what})",
            setpoint.len()
        )));
    }
    if let Some(bad) = setpoint.iter().find(|s| !s.is_finite()) {
        return Err(SimError::new(format!(
            "setpoint value {bad} is not a finite number"
        )));
    }
    let mut w = [0.0; NC];
    w[..channels].copy_from_slice(setpoint);
    Ok(w)
}

/// What the channels of `loop_kind` measure, for messages.
pub(crate) fn channel_names(loop_kind: LoopKind) -> &'static str {
    match loop_kind {
        LoopKind::Body => "mobility velocities",
        LoopKind::Wheels => "actuated wheels",
    }
}

fn broadcast(name: &str, gains: &[f64], channels: usize) -> Result<Vec<f64>, SimError> {
    let gains = match gains.len() {
        1 => vec![gains[0]; channels],
        n if n == channels => gains.to_vec(),
        n => {
            return Err(SimError::new(format!(
                "`{name}` has {n} gains; give one, or one per channel ({channels})"
            )))
        }
    };
    if let Some(bad) = gains.iter().find(|g| !g.is_finite() || **g < 0.0) {
        return Err(SimError::new(format!(
            "`{name}` gain {bad} must be a finite number >= 0"
        )));
    }
    Ok(gains)
}

/// Moore-Penrose pseudo-inverse with a tolerance relative to the largest
/// singular value.
pub(crate) fn pseudo_inverse(a: &DMatrix<f64>) -> Result<DMatrix<f64>, SimError> {
    let (r, c) = a.shape();
    if r == 0 || c == 0 {
        return Ok(DMatrix::zeros(c, r));
    }
    let svd = a.clone().svd(true, true);
    let largest = svd.singular_values.max();
    let tol = largest * f64::EPSILON * r.max(c) as f64;
    svd.pseudo_inverse(tol)
        .map_err(|e| SimError::new(format!("pseudo-inverse failed: {e}")))
}
