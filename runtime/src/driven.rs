//! A run whose input is chosen as it goes: the model's internal loop at a
//! setpoint, or open-loop traction forces, each held for one control step.
//! `chassis.gym` (python.md) steps its environments through it; the
//! stepping is [`Stepper`]'s, the algorithm `chassis simulate` runs.

use crate::names::controller;
use crate::{Error, Input, Named, Run};
use model_dsl::model::LoopKind;
use model_dsl::runtime::Runtime;
use model_dsl::sim::{Integrator, Sample, Stepper};

/// What the chosen input is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Control {
    /// The internal PI loop's setpoint (Fig. 4): the mobility velocities
    /// for `loop = body`, the rim speeds for `loop = wheels`.
    Setpoint,
    /// Each actuated wheel's traction force in N (eq. 21), open loop.
    Forces,
}

impl Control {
    /// The names of the input values `runtime` takes, in their order: the
    /// loop's channels (mobility velocities or actuated wheels) for a
    /// setpoint, the actuated wheels for forces. A setpoint needs the
    /// model's `controller` block.
    pub fn inputs(self, runtime: &Runtime) -> Result<Vec<String>, Error> {
        Ok(match self {
            Control::Forces => runtime.wheels().to_vec(),
            Control::Setpoint => match controller(runtime)?.loop_kind {
                LoopKind::Body => runtime.eta().to_vec(),
                LoopKind::Wheels => runtime.wheels().to_vec(),
            },
        })
    }
}

/// One run of a model driven step by step.
#[derive(Clone)]
pub struct Driven<'a> {
    stepper: Stepper<'a>,
    sample: Sample,
    inputs: usize,
}

impl<'a> Driven<'a> {
    /// `runtime` from `initial` (named as [`Run::initial`]) at rest input: a
    /// zero setpoint or zero forces. `step` is RK4's step in s; friction
    /// is the model's unless `friction` is false.
    pub fn new(
        runtime: &'a Runtime,
        control: Control,
        step: f64,
        initial: &Named,
        friction: bool,
    ) -> Result<Driven<'a>, Error> {
        let inputs = control.inputs(runtime)?.len();
        let run = Run {
            duration: 0.0,
            dt: step,
            integrator: Integrator::Rk4 { step },
            input: match control {
                Control::Setpoint => Input::Setpoint(Named::new()),
                Control::Forces => Input::Forces(Vec::new()),
            },
            initial: initial.clone(),
            friction,
            steer: Vec::new(),
            delta: Vec::new(),
        };
        let (scenario, config) = run.plan(runtime)?;
        let stepper = Stepper::new(&runtime.plant, &scenario, &config)?;
        let sample = stepper.sample();
        Ok(Driven {
            stepper,
            sample,
            inputs,
        })
    }

    /// Holds `input` (one value per [`Control::inputs`] name) for `dt`
    /// seconds and returns the state then.
    pub fn step(&mut self, input: &[f64], dt: f64) -> Result<&Sample, Error> {
        if input.len() != self.inputs {
            return Err(Error::Simulation(model_dsl::sim::SimError::new(format!(
                "the run takes {} input values, not {}",
                self.inputs,
                input.len()
            ))));
        }
        self.stepper.hold(input)?;
        self.stepper.step(dt)?;
        self.stepper.sample_into(&mut self.sample);
        Ok(&self.sample)
    }

    /// The state now.
    pub fn sample(&self) -> &Sample {
        &self.sample
    }
}
