//! The internal PI loop's plan (Fig. 1, 4): the model file's `controller`
//! block resolved once against the robot's dynamics, so that a model that
//! reads is one every consumer runs. The evaluator, the Jacobians and the
//! emitted step all take their channels, gains and allocation from here;
//! the loop itself (conditional integration, the slide along the force
//! limit) is `chassis_sim::pi_loop`.

use crate::expr::Expr;
use crate::model::{Controller, LoopKind};
use crate::sym::SymMatrix;
use proc_macro2::Span;

/// The controller of a robot: per channel its name and gains, the force
/// limit, and how the channels' outputs become wheel forces.
#[derive(Clone, Debug)]
pub struct ControllerPlan {
    pub loop_kind: LoopKind,
    /// The channels: the mobility velocities `eta` for `loop = body` (for
    /// the paper `v`, then `omega`), the actuated wheels for `loop =
    /// wheels`.
    pub channels: Vec<String>,
    /// One gain per channel: `kp` in N/(m/s) (N m/(rad/s) for a turn rate).
    pub kp: Vec<Expr>,
    /// One gain per channel: `ki` in N/m (N m/rad for a turn rate).
    pub ki: Vec<Expr>,
    /// The bound on every wheel's traction force, N.
    pub force_limit: Expr,
    pub allocation: Allocation,
    /// The `controller` block, for errors found later at a point.
    pub span: Span,
}

/// How the channels' outputs become the actuated wheels' forces.
#[derive(Clone, Debug)]
pub enum Allocation {
    /// A constant `wheels x channels` matrix: the identity for the wheel
    /// loop, the pseudo-inverse of the force map `Sigma^T [d_1 .. d_n]` for
    /// a body loop (the least-squares split of the generalised force).
    Constant(SymMatrix),
    /// A steered robot's body loop: the least squares of its force map at
    /// its angles, which move, so the stepping algorithm works it out.
    AtAngles,
}

impl ControllerPlan {
    /// The channel names of `loop_kind`'s loop.
    pub fn channels_of(loop_kind: LoopKind, eta: &[String], wheels: &[String]) -> Vec<String> {
        match loop_kind {
            LoopKind::Body => eta.to_vec(),
            LoopKind::Wheels => wheels.to_vec(),
        }
    }

    /// Resolves `controller` for a robot with the mobility velocities `eta`,
    /// the actuated `wheels` and the `force_map` (`k x wheels`), which moves
    /// with the angles when `steered`. The errors point at the block: gains
    /// that are neither one nor one per channel, and a body loop whose force
    /// map cannot be split among the wheels.
    pub fn resolve(
        controller: &Controller,
        eta: &[String],
        wheels: &[String],
        force_map: &SymMatrix,
        steered: bool,
    ) -> syn::Result<ControllerPlan> {
        let channels = Self::channels_of(controller.loop_kind, eta, wheels);
        let kp = per_channel("kp", &controller.kp, &channels, controller.span)?;
        let ki = per_channel("ki", &controller.ki, &channels, controller.span)?;
        let allocation = match controller.loop_kind {
            LoopKind::Wheels => Allocation::Constant(SymMatrix::identity(wheels.len())),
            LoopKind::Body if steered => Allocation::AtAngles,
            LoopKind::Body => Allocation::Constant(force_map.pinv().ok_or_else(|| {
                syn::Error::new(
                    controller.span,
                    "`loop = body` needs a force map of full rank to allocate the body forces \
                     to the wheels; this robot's actuated wheels cannot produce every mobility \
                     velocity's force (use `loop = wheels`, or actuate more wheels)",
                )
            })?),
        };
        Ok(ControllerPlan {
            loop_kind: controller.loop_kind,
            channels,
            kp,
            ki,
            force_limit: controller.force_limit.clone(),
            allocation,
            span: controller.span,
        })
    }

    /// The signal each channel measures: the mobility velocity itself, or
    /// the wheel's rim speed `v_<wheel>`; the setpoint of channel `c` is
    /// `<signal>_w` and its integral `int_<signal>`.
    pub fn signals(&self) -> Vec<String> {
        match self.loop_kind {
            LoopKind::Body => self.channels.clone(),
            LoopKind::Wheels => self.channels.iter().map(|w| format!("v_{w}")).collect(),
        }
    }
}

/// One gain for every channel becomes one per channel, so that each can be
/// set on its own; any other count is an error naming the channels.
fn per_channel(
    key: &str,
    gains: &[Expr],
    channels: &[String],
    span: Span,
) -> syn::Result<Vec<Expr>> {
    match gains.len() {
        1 => Ok(vec![gains[0].clone(); channels.len()]),
        n if n == channels.len() => Ok(gains.to_vec()),
        n => Err(syn::Error::new(
            span,
            format!(
                "`{key}` has {n} gains but this robot's loop has {} channels ({}); give one gain, or one per channel",
                channels.len(),
                channels
                    .iter()
                    .map(|c| format!("`{c}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )),
    }
}
