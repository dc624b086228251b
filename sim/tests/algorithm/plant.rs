//! The smallest robot the algorithm steps: one actuated wheel of radius `r`
//! carrying a body of mass `m` along the robot's x axis, so that its one
//! mobility velocity is the body's speed, the wheel's rim speed is that
//! speed, and a traction force `F` against friction `F_fr` gives
//! `m v_dot = F - F_fr` (eq. 21 with one velocity, no bias).

use chassis_sim::{
    AngleKind, Angles, Config, Control, Controller, Drive, Event, EventKind, FrictionLaw, Initial,
    Inputs, Integrator, Plant, Robot, Stepper,
};

/// One wheel and the body it carries.
#[derive(Clone, Copy, Debug)]
pub struct Cart {
    /// Mass in kg.
    pub m: f64,
    /// Wheel radius in m.
    pub r: f64,
}

impl Plant<f64, 1, 1, 0> for Cart {
    fn angle_kinds(&self) -> [AngleKind; 0] {
        []
    }
    fn mass_matrix(&self, _: &Angles<f64, 0>) -> [[f64; 1]; 1] {
        [[self.m]]
    }
    fn mass_matrix_inverse(&self, _: &Angles<f64, 0>) -> [[f64; 1]; 1] {
        [[1.0 / self.m]]
    }
    fn force_map(&self, _: &Angles<f64, 0>) -> [[f64; 1]; 1] {
        [[1.0]]
    }
    fn wheel_radii(&self) -> [f64; 1] {
        [self.r]
    }
    fn bias(&self, _: &[f64; 1], _: &Angles<f64, 0>, _: &[f64; 0]) -> [f64; 1] {
        [0.0]
    }
    fn body_velocity(&self, eta: &[f64; 1], _: &Angles<f64, 0>) -> [f64; 3] {
        [eta[0], 0.0, 0.0]
    }
    fn rim_speeds(&self, eta: &[f64; 1], _: &Angles<f64, 0>) -> [f64; 1] {
        [eta[0]]
    }
    fn acceleration(
        &self,
        _: &[f64; 1],
        net: &[f64; 1],
        _: &Angles<f64, 0>,
        _: &[f64; 0],
    ) -> [f64; 1] {
        [net[0] / self.m]
    }
}

/// A law without a Stribeck drop (`mu_s = mu_k`): a sliding wheel's
/// friction is `dir F_k + mu_v v` exactly, which the closed forms need.
pub fn coulomb_viscous(mu: f64, mu_v: f64, normal: f64) -> FrictionLaw {
    FrictionLaw {
        mu_k: mu,
        mu_s: mu,
        mu_v,
        c_s: 0.0,
        normal,
    }
}

/// The classical RK4 of step `h`, every switch located.
pub fn rk4(h: f64) -> Config {
    Config {
        integrator: Integrator::Rk4 { step: h },
        first_step: h,
        locate_events: true,
    }
}

/// The cart of mass `m` (wheel radius 5 cm) with `law` on its wheel and no
/// controller.
pub fn cart(m: f64, law: FrictionLaw) -> Robot<Cart, f64, 1, 1> {
    Robot {
        plant: Cart { m, r: 0.05 },
        friction: Some([law]),
        controller: None::<Controller<f64, 1, 1>>,
    }
}

/// Open loop under `inputs`.
pub fn open<S>(inputs: S) -> Drive<S, f64, 1, 1> {
    Drive {
        inputs,
        control: Control::Open,
    }
}

/// At the origin, moving at `v0`.
pub fn moving(v0: f64) -> Initial<f64, 1, 0> {
    Initial {
        pose: [0.0; 3],
        eta: [v0],
        angles: [],
    }
}

/// [`cart`] under [`open`] `inputs` from [`moving`] `v0`, stepped by
/// `config`.
pub fn open_loop<S: Inputs<f64, 1, 0>>(
    m: f64,
    law: FrictionLaw,
    inputs: S,
    v0: f64,
    config: Config,
) -> Stepper<f64, Cart, S, 1, 1, 1, 0> {
    Stepper::new(cart(m, law), open(inputs), moving(v0), config)
}

/// The time of the one event in `events`, which must be `kind` on the
/// wheel.
pub fn only_event(events: &[Event], kind: EventKind) -> f64 {
    assert_eq!(events.len(), 1, "{events:?}");
    assert_eq!((events[0].kind, events[0].index), (kind, 0));
    events[0].t
}

/// Advances `run` to `t`, collecting its events.
pub fn advance<S: Inputs<f64, 1, 0>>(
    run: &mut Stepper<f64, Cart, S, 1, 1, 1, 0>,
    t: f64,
    events: &mut Vec<Event>,
) {
    run.advance_to(t, &mut |e| events.push(e))
        .expect("the cart steps");
}
