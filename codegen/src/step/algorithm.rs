//! The model-independent half of the emitted `step`: the hybrid stick/slip
//! RK4 of `model_dsl::sim` (`hybrid.rs`, `stepping.rs`, `pi_loop.rs`,
//! `friction.rs`) written once over fixed-size arrays.
//!
//! The tokens use the emitted module's constants (`K`, `NA`, `NC`) and its
//! model-specific functions (`mass_matrix_inverse`, `force_map`, `bias`,
//! `body_velocity`, `wheel_radii`, and with friction `normal_loads`,
//! `friction_coefficients`, with a controller `pi_gains`, `force_limit`,
//! `allocation`), so one copy serves every robot with dynamics. The steps
//! are the simulator's, in its order: a mode fixes the stuck wheels, the
//! slipping wheels' directions and the PI loop's saturation and hold state;
//! inside it the state is reduced to `eta = N_S z` with `N_S` an orthonormal
//! basis of the null space of the stuck rim-speed rows; each mode's event
//! functions are located inside the step by the Illinois method to `1e-13`
//! of the remaining step, and the next mode is resolved from the state
//! alone. Nothing allocates, nothing dispatches dynamically, and no index
//! depends on data, so no finite input panics.

use crate::target::{Float, Math, Target};
use proc_macro2::TokenStream;
use quote::quote;

/// What the fixed algorithm must handle for one robot.
#[derive(Clone, Copy, Debug)]
pub struct Features {
    /// The model has a `friction` block: wheels stick and slip.
    pub friction: bool,
    /// The model has a `controller` block; `Some(true)` when it closes the
    /// loop on the body velocities `eta`, `Some(false)` on the rim speeds.
    pub controller: Option<bool>,
}

/// The private float helpers of the target (`std` methods or `libm`).
fn math(target: Target) -> TokenStream {
    let f = target.float_type();
    let (exp, sqrt, sin, cos, fabs) = match (target.math, target.float) {
        (Math::Std, _) => {
            return quote! {
                fn exp(x: #f) -> #f { x.exp() }
                fn sqrt(x: #f) -> #f { x.sqrt() }
                fn sin_cos(x: #f) -> (#f, #f) { x.sin_cos() }
                fn abs(x: #f) -> #f { x.abs() }
            }
        }
        (Math::Libm, Float::F64) => (
            quote!(exp),
            quote!(sqrt),
            quote!(sin),
            quote!(cos),
            quote!(fabs),
        ),
        (Math::Libm, Float::F32) => (
            quote!(expf),
            quote!(sqrtf),
            quote!(sinf),
            quote!(cosf),
            quote!(fabsf),
        ),
    };
    quote! {
        fn exp(x: #f) -> #f { libm::#exp(x) }
        fn sqrt(x: #f) -> #f { libm::#sqrt(x) }
        fn sin_cos(x: #f) -> (#f, #f) { (libm::#sin(x), libm::#cos(x)) }
        fn abs(x: #f) -> #f { libm::#fabs(x) }
    }
}

/// The emitted `State`, `Input`, `initial_state`, `step` and their private
/// helpers.
pub fn tokens(target: Target, features: Features) -> TokenStream {
    let f = target.float_type();
    let math = math(target);
    let friction = features.friction;
    let controller = features.controller.is_some();

    // --- Sizes of the integrated vector and of the event list.
    let integral_len = if controller { quote!(NC) } else { quote!(0) };
    let friction_events = if friction { quote!(NA) } else { quote!(0) };
    let events = if controller {
        quote!(FRICTION_EVENTS + NA + NC + NA)
    } else {
        quote!(FRICTION_EVENTS)
    };

    // --- The state's controller fields.
    let state_pi_fields = controller.then(|| {
        quote! {
            /// The integrals of the controller channels' errors (`ETA_NAMES`
            /// order for `loop = body`, wheel order for `loop = wheels`).
            pub integral: [#f; NC],
            /// Per wheel: `+1`/`-1` while its command exceeds `+-force_limit`,
            /// `0` while linear (closed loop only).
            pub saturated: [i8; NA],
            /// Per channel: its integrator holds (conditional-integration
            /// anti-windup).
            pub hold: [bool; NC],
            /// Per channel: the sign of its error when the mode began, `0`
            /// when no saturated wheel depends on it.
            pub error_sign: [#f; NC],
            /// Per wheel: saturated and sliding along its limit, the channels
            /// it holds integrating the part of their errors that keeps its
            /// command on the limit.
            pub slide: [bool; NA],
            /// Per wheel: its saturation event's value when the mode began,
            /// if negative; the event counts from there.
            pub saturation_offset: [#f; NA],
            /// Per sliding wheel: the value of its slide's end event when the
            /// slide began, if negative.
            pub slide_offset: [#f; NA],
        }
    });
    let input_setpoint = controller.then(|| {
        quote! {
            /// Closed loop: the PI loop tracks this constant setpoint (the
            /// mobility velocities `eta` for `loop = body`, the rim speeds in
            /// m/s for `loop = wheels`).
            Setpoint([#f; NC]),
        }
    });

    // --- Constants of the step.
    let consts_friction_fields = friction.then(|| {
        quote! {
            f_k: [#f; NA],
            f_s: [#f; NA],
            mu_v: #f,
            c_s: #f,
        }
    });
    let consts_pi_fields = controller.then(|| {
        quote! {
            kp: [#f; NC],
            ki: [#f; NC],
            limit: #f,
            alloc: [[#f; NC]; NA],
        }
    });
    let consts_friction_init = friction.then(|| {
        quote! {
            let normal = normal_loads(p);
            let [mu_k, mu_s, mu_v, c_s] = friction_coefficients(p);
            let mut f_k = [0.0; NA];
            let mut f_s = [0.0; NA];
            for i in 0..NA {
                f_k[i] = mu_k * normal[i];
                f_s[i] = mu_s * normal[i];
            }
        }
    });
    let consts_friction_names = friction.then(|| quote!(f_k, f_s, mu_v, c_s,));
    let consts_pi_init = controller.then(|| {
        quote! {
            let [kp, ki] = pi_gains(p);
            let limit = force_limit(p);
            let alloc = allocation(p);
        }
    });
    let consts_pi_names = controller.then(|| quote!(kp, ki, limit, alloc,));

    // --- The PI mode carried by a mode.
    let pi_struct = if controller {
        quote! {
            #[derive(Clone, Copy, PartialEq)]
            struct Pi {
                sat: [i8; NA],
                hold: [bool; NC],
                err_sign: [#f; NC],
                slide: [bool; NA],
                sat_offset: [#f; NA],
                slide_offset: [#f; NA],
            }

            impl Pi {
                const LINEAR: Pi = Pi {
                    sat: [0; NA],
                    hold: [false; NC],
                    err_sign: [0.0; NC],
                    slide: [false; NA],
                    sat_offset: [0.0; NA],
                    slide_offset: [0.0; NA],
                };

                /// Whether some wheel slides along its force limit.
                fn slides(&self) -> bool {
                    self.slide.iter().any(|&s| s)
                }
            }
        }
    } else {
        quote! {
            #[derive(Clone, Copy, PartialEq)]
            struct Pi;

            impl Pi {
                const LINEAR: Pi = Pi;

                fn slides(&self) -> bool {
                    false
                }
            }
        }
    };
    let pi_of_state = if controller {
        quote!(Pi {
            sat: s.saturated,
            hold: s.hold,
            err_sign: s.error_sign,
            slide: s.slide,
            sat_offset: s.saturation_offset,
            slide_offset: s.slide_offset
        })
    } else {
        quote!(Pi)
    };
    let store_pi = controller.then(|| {
        quote! {
            integral: full.integral,
            saturated: mode.pi.sat,
            hold: mode.pi.hold,
            error_sign: mode.pi.err_sign,
            slide: mode.pi.slide,
            saturation_offset: mode.pi.sat_offset,
            slide_offset: mode.pi.slide_offset,
        }
    });
    let integral_of_state = if controller {
        quote!(s.integral)
    } else {
        quote!([])
    };

    // --- Forces: open loop interpolated, closed loop from the PI loop.
    let measured = match features.controller {
        Some(true) => quote!(eta),
        _ => quote!(rim),
    };
    let measured_rate = match features.controller {
        Some(true) => quote!(let measured_rate = eta_dot;),
        _ => quote!(let measured_rate = self.rim_speeds(&eta_dot, &mode.stuck);),
    };
    let measured_now = match features.controller {
        Some(true) => quote!(let eta = full.eta;),
        _ => quote!(let rim = self.rim_speeds(&full.eta, stuck);),
    };
    let pi_field_allow = (!controller).then(|| quote!(#[allow(dead_code)]));
    let setpoint_arm = controller.then(|| {
        quote! {
            Input::Setpoint(w) => {
                let c = &self.c;
                for ch in 0..NC {
                    err[ch] = w[ch] - #measured[ch];
                }
                let mut out = [0.0; NC];
                for ch in 0..NC {
                    out[ch] = c.kp[ch] * err[ch] + c.ki[ch] * y[INTEGRAL + ch];
                }
                for i in 0..NA {
                    let mut u = 0.0;
                    for ch in 0..NC {
                        u += c.alloc[i][ch] * out[ch];
                    }
                    commands[i] = u;
                    force[i] = if mode.pi.sat[i] == 0 { u } else { #f::from(mode.pi.sat[i]) * c.limit };
                }
            }
        }
    });
    let sliding_friction = friction.then(|| {
        quote! {
            for i in 0..NA {
                if !stuck[i] {
                    let c = &self.c;
                    let v = rim[i];
                    let dir = mode.dir[i];
                    // Eq. (28); with mu_s = mu_k the Stribeck term is an
                    // exponential times exactly 0, so it is skipped.
                    let drop = c.f_s[i] - c.f_k[i];
                    let level = if drop == 0.0 {
                        c.f_k[i]
                    } else {
                        c.f_k[i] + drop * exp(-c.c_s * abs(dir * v))
                    };
                    friction[i] = dir * level + c.mu_v * v;
                }
            }
        }
    });
    let integral_rates = controller.then(|| {
        quote! {
            if let Input::Setpoint(_) = self.input {
                for ch in 0..NC {
                    rate[INTEGRAL + ch] = if mode.pi.hold[ch] { 0.0 } else { point.err[ch] };
                }
                if !FREE {
                    let (_, lambda) = self.sliding(mode, &point);
                    for i in 0..NA {
                        if mode.pi.slide[i] {
                            for ch in 0..NC {
                                if self.pushes(i, mode.pi.sat[i], ch, &point.err) {
                                    rate[INTEGRAL + ch] = lambda[i] * point.err[ch];
                                }
                            }
                        }
                    }
                }
            }
        }
    });
    let friction_event_values = friction.then(|| {
        quote! {
            for i in 0..NA {
                out[i] = if !FREE && mode.stuck[i] {
                    let f_s = self.c.f_s[i];
                    f_s * f_s - point.friction[i] * point.friction[i]
                } else {
                    mode.dir[i] * point.rim[i] - mode.rim_offset[i]
                };
            }
        }
    });
    let pi_event_values = controller.then(|| {
        quote! {
            if let Input::Setpoint(_) = self.input {
                let slide = if FREE { [(0.0, 0.0); NA] } else { self.sliding(mode, &point).0 };
                let values = self.saturation_values(&mode.pi, &point.commands, &slide);
                for i in 0..NA {
                    out[FRICTION_EVENTS + i] = values[i] - mode.pi.sat_offset[i];
                }
                for ch in 0..NC {
                    out[FRICTION_EVENTS + NA + ch] = mode.pi.err_sign[ch] * point.err[ch];
                }
                for i in 0..NA {
                    if !FREE && mode.pi.slide[i] {
                        out[FRICTION_EVENTS + NA + NC + i] = slide[i].1 - mode.pi.slide_offset[i];
                    }
                }
            }
        }
    });
    let pi_mode_fn = controller.then(|| {
        quote! {
            /// The loop's saturation and hold state at `err`, `commands`
            /// (`pi_loop.rs`, `PiLoop::mode`).
            fn pi_mode(&self, err: &[#f; NC], commands: &[#f; NA]) -> Pi {
                let c = &self.c;
                let mut sat = [0; NA];
                for i in 0..NA {
                    let u = commands[i];
                    sat[i] = if u > c.limit { 1 } else if u < -c.limit { -1 } else { 0 };
                }
                self.pi_mode_with(err, sat, [false; NA])
            }

            /// The loop's mode with the saturation `sat` and the sliding
            /// wheels `slide` given (`pi_loop.rs`, `PiLoop::mode_with`).
            fn pi_mode_with(&self, err: &[#f; NC], sat: [i8; NA], slide: [bool; NA]) -> Pi {
                let c = &self.c;
                let mut pi = Pi::LINEAR;
                pi.sat = sat;
                pi.slide = slide;
                for ch in 0..NC {
                    for i in 0..NA {
                        let push = #f::from(pi.sat[i]) * c.alloc[i][ch] * c.ki[ch];
                        if push != 0.0 {
                            pi.err_sign[ch] = if err[ch] == 0.0 { -sign(push) } else { sign(err[ch]) };
                            if push * err[ch] > 0.0 {
                                pi.hold[ch] = true;
                            }
                        }
                    }
                }
                pi
            }

            /// Whether integrating channel `ch`'s error pushes wheel `i`,
            /// saturated at `s`, further into saturation (`PiLoop::pushes`).
            fn pushes(&self, i: usize, s: i8, ch: usize, err: &[#f; NC]) -> bool {
                #f::from(s) * self.c.alloc[i][ch] * self.c.ki[ch] * err[ch] > 0.0
            }

            /// Per sliding wheel of `mode` at `point`: the rates `(d_hold,
            /// d_int)` of `s u` with its channels held and integrating, and
            /// the fraction of their errors they integrate
            /// (`hybrid.rs`, `sliding_into`; `PiLoop::slide_rates`).
            fn sliding(&self, mode: &Mode, point: &Point) -> ([(#f, #f); NA], [#f; NA]) {
                let mut rates = [(0.0, 0.0); NA];
                let mut lambda = [0.0; NA];
                if !mode.pi.slide.iter().any(|&s| s) {
                    return (rates, lambda);
                }
                let c = &self.c;
                let m = if mode.ns == 0 { K } else { mode.m };
                let mut z_dot = [0.0; K];
                for j in 0..m {
                    let mut s = 0.0;
                    for r in 0..K {
                        s += mode.reduced[j][r] * point.general[r];
                    }
                    z_dot[j] = s;
                }
                let mut eta_dot = [0.0; K];
                for r in 0..K {
                    let mut s = 0.0;
                    for j in 0..m {
                        s += mode.basis[r][j] * z_dot[j];
                    }
                    eta_dot[r] = s;
                }
                #measured_rate
                let mut err_rate = [0.0; NC];
                for ch in 0..NC {
                    err_rate[ch] = -measured_rate[ch];
                }
                for i in 0..NA {
                    if mode.pi.slide[i] {
                        let s = mode.pi.sat[i];
                        let mut d_hold = 0.0;
                        let mut gain = 0.0;
                        for ch in 0..NC {
                            let a = c.alloc[i][ch];
                            let rate = if mode.pi.hold[ch] { 0.0 } else { point.err[ch] };
                            d_hold += a * (c.kp[ch] * err_rate[ch] + c.ki[ch] * rate);
                            if self.pushes(i, s, ch, &point.err) {
                                gain += a * c.ki[ch] * point.err[ch];
                            }
                        }
                        let s = #f::from(s);
                        let (d_hold, d_int) = (s * d_hold, s * (d_hold + gain));
                        rates[i] = (d_hold, d_int);
                        lambda[i] = if d_int > d_hold {
                            (-d_hold / (d_int - d_hold)).clamp(0.0, 1.0)
                        } else {
                            0.0
                        };
                    }
                }
                (rates, lambda)
            }

            /// Each wheel's saturation event value without its offset:
            /// `limit^2 - u^2` linear, `s u - limit` saturated, `-d_hold`
            /// sliding (`PiLoop::event_values`).
            #[inline(always)]
            fn saturation_values(&self, pi: &Pi, commands: &[#f; NA], slide: &[(#f, #f); NA]) -> [#f; NA] {
                let limit = self.c.limit;
                let mut out = [0.0; NA];
                for i in 0..NA {
                    let u = commands[i];
                    let s = pi.sat[i];
                    out[i] = if pi.slide[i] {
                        -slide[i].0
                    } else if s == 0 {
                        limit * limit - u * u
                    } else {
                        #f::from(s) * u - limit
                    };
                }
                out
            }

            /// `current` with wheel `i` on its limit at `s` decided by its
            /// rates: saturated, linear or sliding (`hybrid.rs`,
            /// `limit_decision`).
            fn limit_decision(&self, err: &[#f; NC], current: &Pi, i: usize, s: i8, rates: (#f, #f)) -> Pi {
                let (d_hold, d_int) = rates;
                let mut sat = current.sat;
                let mut slide = current.slide;
                sat[i] = if d_hold < 0.0 && d_int <= 0.0 { 0 } else { s };
                slide[i] = d_hold < 0.0 && d_int > 0.0;
                self.pi_mode_with(err, sat, slide)
            }

            /// The controller part of `resolve` for the wheels on their
            /// force limit, decided by their rates, then the offsets of the
            /// controller's wheel events on `y` (`hybrid.rs`,
            /// `settle_limits`).
            fn settle_limits(&self, t: #f, mode: &mut Mode, y: &[#f; NY], prev: &Pi) {
                let Input::Setpoint(_) = self.input else { return };
                let mut current = mode.pi;
                mode.pi = *prev;
                let before = self.evaluate::<false>(mode, t, y);
                let err = before.err;
                let (before_rates, _) = self.sliding(mode, &before);
                for i in 0..NA {
                    if prev.slide[i] {
                        current = self.limit_decision(&err, &current, i, prev.sat[i], before_rates[i]);
                    }
                }
                for i in 0..NA {
                    if prev.slide[i] || prev.sat[i] == current.sat[i] {
                        continue;
                    }
                    let s = if current.sat[i] != 0 { current.sat[i] } else { prev.sat[i] };
                    let mut held = false;
                    let mut shared = false;
                    for ch in 0..NC {
                        if self.pushes(i, s, ch, &err) {
                            held = true;
                            for j in 0..NA {
                                if j != i && current.sat[j] != 0 && self.pushes(j, current.sat[j], ch, &err) {
                                    shared = true;
                                }
                            }
                        }
                    }
                    if !held || shared {
                        continue;
                    }
                    let mut sat = current.sat;
                    let mut slide = current.slide;
                    sat[i] = s;
                    slide[i] = true;
                    mode.pi = self.pi_mode_with(&err, sat, slide);
                    let p = self.evaluate::<false>(mode, t, y);
                    let rates = self.sliding(mode, &p).0[i];
                    current = self.limit_decision(&err, &current, i, s, rates);
                }
                mode.pi = current;
                let p = self.evaluate::<false>(mode, t, y);
                let (rates, _) = self.sliding(mode, &p);
                let values = self.saturation_values(&current, &p.commands, &rates);
                for i in 0..NA {
                    current.sat_offset[i] = values[i].min(0.0);
                    current.slide_offset[i] = if current.slide[i] { rates[i].1.min(0.0) } else { 0.0 };
                }
                mode.pi = current;
            }
        }
    });
    let resolve_initial_pi = if controller {
        quote! {
            let mut pi = Pi::LINEAR;
            if let Input::Setpoint(w) = self.input {
                #measured_now
                let mut err = [0.0; NC];
                for ch in 0..NC {
                    err[ch] = w[ch] - #measured[ch];
                }
                let mut commands = [0.0; NA];
                for i in 0..NA {
                    let mut u = 0.0;
                    for ch in 0..NC {
                        u += self.c.alloc[i][ch] * (self.c.kp[ch] * err[ch] + self.c.ki[ch] * full.integral[ch]);
                    }
                    commands[i] = u;
                }
                pi = self.pi_mode(&err, &commands);
            }
        }
    } else {
        quote!(let pi = Pi::LINEAR;)
    };
    // A closed loop settles the wheels on their force limit last.
    let settle_limits = if controller {
        quote! {
            let mut mode = mode;
            if let Some(prev) = prev {
                self.settle_limits(t, &mut mode, &y, &prev);
            }
            (mode, y)
        }
    } else {
        quote! {
            let _ = prev;
            (mode, y)
        }
    };
    let resolve_body = if friction {
        let passes = controller.then(|| {
            quote! {
                if let Input::Setpoint(_) = self.input {
                    for _pass in 0..2 {
                        let next = self.pi_mode(&settled.2.err, &settled.2.commands);
                        if next == pi {
                            break;
                        }
                        pi = next;
                        settled = self.settle(t, full, stuck, dir, pi, current);
                    }
                }
            }
        });
        let binding = if controller {
            quote!(let mut settled)
        } else {
            quote!(let settled)
        };
        quote! {
            #binding = self.settle(t, full, stuck, dir, pi, current);
            #passes
            let (mode, y) = (settled.0, settled.1);
            #settle_limits
        }
    } else {
        quote! {
            let _ = (t, stuck, dir);
            let mode = self.build_mode([false; NA], [0.0; NA], pi);
            let y = match current {
                Some(y) => *y,
                None => reduce(&mode, full),
            };
            #settle_limits
        }
    };
    let settle_fn = friction.then(|| {
        quote! {
            /// The friction part of `resolve` for the controller mode `pi`:
            /// the candidates stick unless they need more than `F_s`; the one
            /// exceeding it most breaks away in the direction of its required
            /// force, and the rest are solved again (`hybrid.rs`,
            /// `settle_friction`).
            fn settle(
                &self,
                t: #f,
                full: &Full,
                stuck: &[bool; NA],
                dir: &[#f; NA],
                pi: Pi,
                current: Option<&[#f; NY]>,
            ) -> (Mode, [#f; NY], Point) {
                // The same stuck set has the same basis: the state an event
                // was found on is kept as it is, so that the decisions here
                // agree with that event's sign.
                let reduce_from = |mode: &Mode| match current {
                    Some(y) if mode.stuck == *stuck => *y,
                    _ => reduce(mode, full),
                };
                let rim = self.rim_speeds(&full.eta, stuck);
                let mut set = [false; NA];
                let mut dirs = [0.0; NA];
                for i in 0..NA {
                    set[i] = stuck[i] || dir[i] * rim[i] <= 0.0;
                    dirs[i] = if set[i] { 0.0 } else { dir[i] };
                }
                let mut mode = self.build_mode(set, dirs, pi);
                let mut y = reduce_from(&mode);
                let mut point = self.evaluate::<false>(&mode, t, &y);
                // Each pass frees one wheel, so `NA` passes settle every set.
                for _pass in 0..NA {
                    let mut worst: Option<(usize, #f)> = None;
                    for i in 0..NA {
                        let excess = abs(point.friction[i]) - self.c.f_s[i];
                        let beyond = match worst {
                            None => true,
                            Some((_, w)) => excess >= w,
                        };
                        if set[i] && excess > 0.0 && beyond {
                            worst = Some((i, excess));
                        }
                    }
                    let Some((i, _)) = worst else { break };
                    set[i] = false;
                    dirs[i] = if point.friction[i].is_sign_negative() { -1.0 } else { 1.0 };
                    mode = self.build_mode(set, dirs, pi);
                    y = reduce_from(&mode);
                    point = self.evaluate::<false>(&mode, t, &y);
                }
                for i in 0..NA {
                    if !set[i] {
                        mode.rim_offset[i] = (dirs[i] * point.rim[i]).min(0.0);
                    }
                }
                (mode, y, point)
            }
        }
    });

    quote! {
        /// Mode switches one `step` resolves at most; should the modes still
        /// switch after that many (they chatter), the rest of the step is
        /// integrated in the last mode. The simulator reports an error there
        /// instead.
        pub const MAX_SWITCHES: usize = 64;

        /// The state of the robot between steps: the pose, the mobility
        /// velocities, the wheels' rolling angles, and the hybrid mode the
        /// simulator carries from step to step (stuck flags, sliding
        /// directions and, with a controller, its integrators and its
        /// saturation and hold state). Make the first one with
        /// `initial_state`, which resolves the mode.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct State {
            /// `[x, y, phi]` in m, m, rad.
            pub pose: [#f; 3],
            /// The mobility velocities, in `ETA_NAMES` order.
            pub eta: [#f; K],
            /// The actuated wheels' rolling angles in rad (integrated rim
            /// speed over radius), in `ACTUATED_WHEELS` order.
            pub wheel_angle: [#f; NA],
            /// Whether static friction holds the wheel's rim speed at exactly 0.
            pub stuck: [bool; NA],
            /// A slipping wheel's sliding direction `+-1` (friction acts
            /// against it), `0` when stuck or without friction.
            pub slip_direction: [#f; NA],
            /// A slipping wheel's rim speed times its direction when its mode
            /// began, if negative (a wheel that just broke away sits at a
            /// rim speed of rounding size): its stick event counts from there.
            pub rim_offset: [#f; NA],
            #state_pi_fields
        }

        /// What drives the robot during one step.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub enum Input {
            /// Open loop: each actuated wheel's traction force in N at the
            /// step's start and at its end, linear in between (a
            /// piecewise-linear force whose knots fall on step boundaries is
            /// reproduced exactly). The integrators hold.
            Forces {
                /// Forces at the start of the step.
                start: [#f; NA],
                /// Forces at the end of the step.
                end: [#f; NA],
            },
            #input_setpoint
        }

        /// The state at `pose` moving with the mobility velocities `eta`, the
        /// wheels' angles and the integrators at 0, in the mode the simulator
        /// starts in under `input` (`model_dsl::sim::simulate` at `t = 0`): a
        /// wheel at rest sticks unless holding it needs more than static
        /// friction.
        #[must_use]
        pub fn initial_state(p: &Params, pose: [#f; 3], eta: [#f; K], input: &Input) -> State {
            let run = Run { p, c: Consts::new(p), input, dt: 1.0 };
            let full = Full { pose, eta, theta: [0.0; NA], integral: [0.0; NI] };
            let rim = run.rim_speeds(&eta, &[false; NA]);
            let mut dir = [0.0; NA];
            for i in 0..NA {
                dir[i] = sign(rim[i]);
            }
            let (mode, y) = run.resolve(0.0, &full, &[false; NA], &dir, None, None);
            store(&mode, &expand(&mode, &y))
        }

        /// Advances `s` by `dt` seconds under `input`: one classical RK4 step
        /// of the hybrid stick/slip dynamics, the mode switches inside it
        /// located in time, the same algorithm `chassis simulate`'s RK4 runs
        /// (`model_dsl::sim`, step `dt`). A `dt` that is not positive and
        /// finite leaves `s` unchanged.
        pub fn step(p: &Params, s: &mut State, input: &Input, dt: #f) {
            if !(dt > 0.0 && dt.is_finite()) {
                return;
            }
            let run = Run { p, c: Consts::new(p), input, dt };
            let mut mode = run.build_mode(s.stuck, s.slip_direction, #pi_of_state);
            mode.rim_offset = s.rim_offset;
            let full = Full { pose: s.pose, eta: s.eta, theta: s.wheel_angle, integral: #integral_of_state };
            let mut y = reduce(&mode, &full);
            let mut t = 0.0;
            let mut switches = 0;
            while t < dt {
                let can_switch = switches < MAX_SWITCHES;
                // A mode without stuck wheels and without a wheel sliding
                // along its force limit (the common one) runs code
                // specialised for it: constant loop bounds, no stuck or
                // sliding branches.
                let switch = if mode.ns == 0 && !mode.pi.slides() {
                    run.advance::<true>(&mode, &mut t, &mut y, can_switch)
                } else {
                    run.advance::<false>(&mode, &mut t, &mut y, can_switch)
                };
                if switch {
                    run.switch(&mut mode, &mut y, t);
                    switches += 1;
                }
            }
            *s = store(&mode, &expand(&mode, &y));
        }

        #math

        /// `-1`, `0` or `1` (zero maps to zero).
        fn sign(x: #f) -> #f {
            if x > 0.0 {
                1.0
            } else if x < 0.0 {
                -1.0
            } else {
                0.0
            }
        }

        /// Entries of the integrated vector `[z, pose, wheel angles,
        /// integrals]` (`z` has `K` slots, the last `K - m` unused). `z`
        /// comes first so that the RK4 updates, stored in pairs from entry
        /// 0, hand `eta` on whole: a load straddling two stores would stall
        /// (no store-to-load forwarding), and it is the hottest load.
        const NY: usize = K + 3 + NA + NI;
        const Z: usize = 0;
        const POSE: usize = K;
        const THETA: usize = K + 3;
        #[allow(dead_code)]
        const INTEGRAL: usize = K + 3 + NA;
        /// The integrators the state carries.
        const NI: usize = #integral_len;
        /// Event functions: one per wheel with friction, then with a
        /// controller one per wheel (saturation, or a slide's `d_hold`),
        /// one per channel (hold) and one per wheel (a slide's `d_int`).
        const FRICTION_EVENTS: usize = #friction_events;
        const NE: usize = #events;

        /// The parameters' numbers one step uses.
        struct Consts {
            mass: [[#f; K]; K],
            mass_inv: [[#f; K]; K],
            map: [[#f; NA]; K],
            radius: [#f; NA],
            #consts_friction_fields
            #consts_pi_fields
        }

        impl Consts {
            fn new(p: &Params) -> Consts {
                #consts_friction_init
                #consts_pi_init
                Consts {
                    mass: mass_matrix(p),
                    mass_inv: mass_matrix_inverse(p),
                    map: force_map(p),
                    radius: wheel_radii(p),
                    #consts_friction_names
                    #consts_pi_names
                }
            }
        }

        #pi_struct

        /// One mode and the matrices of its reduced dynamics (`hybrid.rs`).
        #[derive(Clone, Copy)]
        struct Mode {
            stuck: [bool; NA],
            dir: [#f; NA],
            rim_offset: [#f; NA],
            #pi_field_allow
            pi: Pi,
            /// The stuck wheels, `ns` of them.
            stuck_idx: [usize; NA],
            ns: usize,
            /// `N_S` (`K x m`, the first `m` columns), orthonormal.
            basis: [[#f; K]; K],
            m: usize,
            /// `(N^T M N)^-1 N^T` (`m x K`).
            reduced: [[#f; K]; K],
            /// `pinv(C_S M^-1 C_S^T) C_S M^-1` (`ns x K`).
            hold_map: [[#f; K]; NA],
        }

        /// The state in full coordinates.
        #[derive(Clone, Copy)]
        struct Full {
            pose: [#f; 3],
            eta: [#f; K],
            theta: [#f; NA],
            integral: [#f; NI],
        }

        /// Everything known at one instant of a mode.
        struct Point {
            eta: [#f; K],
            rim: [#f; NA],
            #[allow(dead_code)]
            force: [#f; NA],
            friction: [#f; NA],
            #[allow(dead_code)]
            err: [#f; NI],
            #[allow(dead_code)]
            commands: [#f; NA],
            /// `B_free (F - F_fr)_free - bias`, `K` entries.
            general: [#f; K],
        }

        fn store(mode: &Mode, full: &Full) -> State {
            State {
                pose: full.pose,
                eta: full.eta,
                wheel_angle: full.theta,
                stuck: mode.stuck,
                slip_direction: mode.dir,
                rim_offset: mode.rim_offset,
                #store_pi
            }
        }

        /// The reduced state of `full` in `mode` (`z = N^T eta`).
        fn reduce(mode: &Mode, full: &Full) -> [#f; NY] {
            let mut y = [0.0; NY];
            y[POSE..POSE + 3].copy_from_slice(&full.pose);
            if mode.ns == 0 {
                y[Z..Z + K].copy_from_slice(&full.eta);
            } else {
                for c in 0..mode.m {
                    let mut z = 0.0;
                    for r in 0..K {
                        z += mode.basis[r][c] * full.eta[r];
                    }
                    y[Z + c] = z;
                }
            }
            y[THETA..THETA + NA].copy_from_slice(&full.theta);
            y[THETA + NA..].copy_from_slice(&full.integral);
            y
        }

        /// The full state of the reduced `y` in `mode`.
        fn expand(mode: &Mode, y: &[#f; NY]) -> Full {
            let mut full = Full { pose: [y[POSE], y[POSE + 1], y[POSE + 2]], eta: eta_of::<false>(mode, y), theta: [0.0; NA], integral: [0.0; NI] };
            full.theta.copy_from_slice(&y[THETA..THETA + NA]);
            full.integral.copy_from_slice(&y[THETA + NA..]);
            full
        }

        /// `eta = N_S z`; `+ 0.0` turns the `-0.0` of an empty sum into 0.
        /// `FREE` promises a mode without stuck wheels (`N_S = I`).
        #[inline(always)]
        fn eta_of<const FREE: bool>(mode: &Mode, y: &[#f; NY]) -> [#f; K] {
            let mut eta = [0.0; K];
            if FREE || mode.ns == 0 {
                eta.copy_from_slice(&y[Z..Z + K]);
            } else {
                for r in 0..K {
                    let mut e = 0.0;
                    for c in 0..mode.m {
                        e += mode.basis[r][c] * y[Z + c];
                    }
                    eta[r] = e + 0.0;
                }
            }
            eta
        }

        fn dot(a: &[#f; K], b: &[#f; K]) -> #f {
            let mut s = 0.0;
            for i in 0..K {
                s += a[i] * b[i];
            }
            s
        }

        /// `v` minus its components along the orthonormal `q[..count]`, twice
        /// (classical Gram-Schmidt with reorthogonalisation).
        fn project_out(v: &mut [#f; K], q: &[[#f; K]; K], count: usize) {
            for _pass in 0..2 {
                for j in 0..count {
                    let d = dot(v, &q[j]);
                    for i in 0..K {
                        v[i] -= d * q[j][i];
                    }
                }
            }
        }

        /// An orthonormal basis of the span of `rows[..count]` (its rank
        /// first), completed to one of the whole space: the rows that are
        /// independent to a relative tolerance, then the unit vectors that
        /// stay largest once projected off the basis so far. Returns the
        /// basis and the rank.
        fn orthonormal_basis(rows: &[[#f; K]; NA], count: usize) -> ([[#f; K]; K], usize) {
            let mut q = [[0.0; K]; K];
            let mut largest: #f = 0.0;
            for s in 0..count {
                largest = largest.max(sqrt(dot(&rows[s], &rows[s])));
            }
            let tol = 16.0 * (if K > NA { K } else { NA }) as #f * #f::EPSILON * largest;
            let mut rank = 0;
            for s in 0..count {
                if rank == K {
                    break;
                }
                let mut v = rows[s];
                project_out(&mut v, &q, rank);
                let norm = sqrt(dot(&v, &v));
                if norm > tol {
                    for i in 0..K {
                        q[rank][i] = v[i] / norm;
                    }
                    rank += 1;
                }
            }
            for n in rank..K {
                let mut best = [0.0; K];
                let mut best_norm = -1.0;
                for e in 0..K {
                    let mut v = [0.0; K];
                    v[e] = 1.0;
                    project_out(&mut v, &q, n);
                    let norm = sqrt(dot(&v, &v));
                    if norm > best_norm {
                        best = v;
                        best_norm = norm;
                    }
                }
                for i in 0..K {
                    q[n][i] = best[i] / best_norm;
                }
            }
            (q, rank)
        }

        /// The inverse of the leading `n x n` block of the symmetric positive
        /// definite `a` (Gauss-Jordan with partial pivoting).
        fn invert(a: &[[#f; K]; K], n: usize) -> [[#f; K]; K] {
            let mut w = *a;
            let mut inv = [[0.0; K]; K];
            for i in 0..n {
                inv[i][i] = 1.0;
            }
            for col in 0..n {
                let mut pivot = col;
                for r in col + 1..n {
                    if abs(w[r][col]) > abs(w[pivot][col]) {
                        pivot = r;
                    }
                }
                w.swap(col, pivot);
                inv.swap(col, pivot);
                let d = w[col][col];
                for c in 0..n {
                    w[col][c] /= d;
                    inv[col][c] /= d;
                }
                for r in 0..n {
                    if r != col {
                        let factor = w[r][col];
                        for c in 0..n {
                            w[r][c] -= factor * w[col][c];
                            inv[r][c] -= factor * inv[col][c];
                        }
                    }
                }
            }
            inv
        }

        /// The constants, the input and the step size of one step.
        struct Run<'a> {
            p: &'a Params,
            c: Consts,
            input: &'a Input,
            dt: #f,
        }

        impl Run<'_> {
            /// The rim speeds `force_map^T eta`, exactly 0 for stuck wheels.
            fn rim_speeds(&self, eta: &[#f; K], stuck: &[bool; NA]) -> [#f; NA] {
                let mut rim = [0.0; NA];
                for i in 0..NA {
                    if !stuck[i] {
                        let mut v = 0.0;
                        for r in 0..K {
                            v += self.c.map[r][i] * eta[r];
                        }
                        rim[i] = v;
                    }
                }
                rim
            }

            /// The mode's matrices for the stuck set and directions.
            fn build_mode(&self, stuck: [bool; NA], dir: [#f; NA], pi: Pi) -> Mode {
                let c = &self.c;
                let mut mode = Mode {
                    stuck,
                    dir,
                    rim_offset: [0.0; NA],
                    pi,
                    stuck_idx: [0; NA],
                    ns: 0,
                    basis: [[0.0; K]; K],
                    m: K,
                    reduced: c.mass_inv,
                    hold_map: [[0.0; K]; NA],
                };
                let mut rows = [[0.0; K]; NA];
                for i in 0..NA {
                    if stuck[i] {
                        mode.stuck_idx[mode.ns] = i;
                        for r in 0..K {
                            rows[mode.ns][r] = c.map[r][i];
                        }
                        mode.ns += 1;
                    }
                }
                if mode.ns == 0 {
                    for r in 0..K {
                        mode.basis[r][r] = 1.0;
                    }
                    return mode;
                }
                // `q[..rank]` spans the stuck rows, `q[rank..]` their null space.
                let (q, rank) = orthonormal_basis(&rows, mode.ns);
                let m = K - rank;
                mode.m = m;
                mode.reduced = [[0.0; K]; K];
                for j in 0..m {
                    for r in 0..K {
                        mode.basis[r][j] = q[rank + j][r];
                    }
                }
                if m > 0 {
                    let mut projected = [[0.0; K]; K];
                    for i in 0..m {
                        for j in 0..m {
                            let mut s = 0.0;
                            for r in 0..K {
                                let mut mb = 0.0;
                                for cc in 0..K {
                                    mb += c.mass[r][cc] * q[rank + j][cc];
                                }
                                s += q[rank + i][r] * mb;
                            }
                            projected[i][j] = s;
                        }
                    }
                    let inv = invert(&projected, m);
                    for i in 0..m {
                        for r in 0..K {
                            let mut s = 0.0;
                            for j in 0..m {
                                s += inv[i][j] * q[rank + j][r];
                            }
                            mode.reduced[i][r] = s;
                        }
                    }
                }
                // With `C_S = L Q` (`L = C_S Q^T` of full column rank) and
                // `W = M^-1`: `pinv(C W C^T) C W = L (L^T L)^-1 (Q W Q^T)^-1 Q W`.
                let mut l = [[0.0; K]; NA];
                for s in 0..mode.ns {
                    for j in 0..rank {
                        l[s][j] = dot(&rows[s], &q[j]);
                    }
                }
                let mut ltl = [[0.0; K]; K];
                let mut qw = [[0.0; K]; K];
                for i in 0..rank {
                    for j in 0..rank {
                        let mut s = 0.0;
                        for r in 0..mode.ns {
                            s += l[r][i] * l[r][j];
                        }
                        ltl[i][j] = s;
                    }
                    for col in 0..K {
                        let mut s = 0.0;
                        for r in 0..K {
                            s += q[i][r] * c.mass_inv[r][col];
                        }
                        qw[i][col] = s;
                    }
                }
                let mut gram = [[0.0; K]; K];
                for i in 0..rank {
                    for j in 0..rank {
                        gram[i][j] = dot(&qw[i], &q[j]);
                    }
                }
                let ltl_inv = invert(&ltl, rank);
                let gram_inv = invert(&gram, rank);
                let mut right = [[0.0; K]; K];
                for i in 0..rank {
                    for col in 0..K {
                        let mut s = 0.0;
                        for j in 0..rank {
                            let mut gq = 0.0;
                            for jj in 0..rank {
                                gq += gram_inv[j][jj] * qw[jj][col];
                            }
                            s += ltl_inv[i][j] * gq;
                        }
                        right[i][col] = s;
                    }
                }
                for s in 0..mode.ns {
                    for col in 0..K {
                        let mut v = 0.0;
                        for j in 0..rank {
                            v += l[s][j] * right[j][col];
                        }
                        mode.hold_map[s][col] = v;
                    }
                }
                mode
            }

            /// The mode at sub-step time `t` and reduced state `y`
            /// (`hybrid.rs`, `System::evaluate`). `FREE` promises a mode
            /// without stuck wheels and without a wheel sliding along its
            /// force limit, and the code for it drops their branches.
            #[inline(always)]
            fn evaluate<const FREE: bool>(&self, mode: &Mode, t: #f, y: &[#f; NY]) -> Point {
                self.evaluate_with::<FREE>(mode, t, y, true)
            }

            /// `evaluate`; without `forces` the friction and the generalised
            /// force are left at 0 (the event functions of a mode without
            /// stuck wheels read neither).
            #[inline(always)]
            fn evaluate_with<const FREE: bool>(&self, mode: &Mode, t: #f, y: &[#f; NY], forces: bool) -> Point {
                let stuck = if FREE { [false; NA] } else { mode.stuck };
                let eta = eta_of::<FREE>(mode, y);
                let rim = self.rim_speeds(&eta, &stuck);
                let mut force = [0.0; NA];
                #[allow(unused_mut)]
                let mut err = [0.0; NI];
                #[allow(unused_mut)]
                let mut commands = [0.0; NA];
                match self.input {
                    Input::Forces { start, end } => {
                        for i in 0..NA {
                            force[i] = start[i] + (end[i] - start[i]) * t / self.dt;
                        }
                    }
                    #setpoint_arm
                }
                let mut friction = [0.0; NA];
                let mut general = [0.0; K];
                if !forces {
                    return Point { eta, rim, force, friction, err, commands, general };
                }
                #sliding_friction
                let b = bias(self.p, &eta);
                for r in 0..K {
                    general[r] = -b[r];
                }
                for i in 0..NA {
                    if !stuck[i] {
                        for r in 0..K {
                            general[r] += self.c.map[r][i] * (force[i] - friction[i]);
                        }
                    }
                }
                if !FREE && mode.ns > 0 {
                    let mut with_stuck = general;
                    for s in 0..mode.ns {
                        let i = mode.stuck_idx[s];
                        for r in 0..K {
                            with_stuck[r] += self.c.map[r][i] * force[i];
                        }
                    }
                    for s in 0..mode.ns {
                        let mut v = 0.0;
                        for r in 0..K {
                            v += mode.hold_map[s][r] * with_stuck[r];
                        }
                        friction[mode.stuck_idx[s]] = v;
                    }
                }
                Point { eta, rim, force, friction, err, commands, general }
            }

            /// `y'` in `mode`: the pose rate from `Sigma eta`, the reduced
            /// dynamics, the rolling rates and the integrators.
            #[inline(always)]
            fn derivative<const FREE: bool>(&self, mode: &Mode, t: #f, y: &[#f; NY]) -> [#f; NY] {
                let point = self.evaluate::<FREE>(mode, t, y);
                let mut rate = [0.0; NY];
                let [vx, vy, w] = body_velocity(self.p, &point.eta);
                let (sin, cos) = sin_cos(y[POSE + 2]);
                rate[POSE] = cos * vx - sin * vy;
                rate[POSE + 1] = sin * vx + cos * vy;
                rate[POSE + 2] = w;
                // Without stuck wheels `m = K`: a constant bound the compiler unrolls.
                let m = if FREE || mode.ns == 0 { K } else { mode.m };
                for j in 0..m {
                    let mut s = 0.0;
                    for r in 0..K {
                        s += mode.reduced[j][r] * point.general[r];
                    }
                    rate[Z + j] = s;
                }
                for i in 0..NA {
                    rate[THETA + i] = point.rim[i] / self.c.radius[i];
                }
                #integral_rates
                rate
            }

            /// One classical RK4 step of size `h` from `(t, y)` (`rk4.rs`).
            fn rk4<const FREE: bool>(&self, mode: &Mode, t: #f, y: &[#f; NY], h: #f) -> [#f; NY] {
                let k1 = self.derivative::<FREE>(mode, t, y);
                let mut tmp = [0.0; NY];
                for i in 0..NY {
                    tmp[i] = y[i] + 0.5 * h * k1[i];
                }
                let k2 = self.derivative::<FREE>(mode, t + 0.5 * h, &tmp);
                for i in 0..NY {
                    tmp[i] = y[i] + 0.5 * h * k2[i];
                }
                let k3 = self.derivative::<FREE>(mode, t + 0.5 * h, &tmp);
                for i in 0..NY {
                    tmp[i] = y[i] + h * k3[i];
                }
                let k4 = self.derivative::<FREE>(mode, t + h, &tmp);
                let mut out = [0.0; NY];
                for i in 0..NY {
                    out[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
                out
            }

            /// The mode's event functions, each `>= 0` inside it; the
            /// controller's are `+inf` in open loop.
            #[inline(always)]
            fn event_values<const FREE: bool>(&self, mode: &Mode, t: #f, y: &[#f; NY]) -> [#f; NE] {
                let point = self.evaluate_with::<FREE>(mode, t, y, !FREE && (mode.ns > 0 || mode.pi.slides()));
                let mut out = [#f::INFINITY; NE];
                #friction_event_values
                #pi_event_values
                let _ = (&point, &mode.rim_offset);
                out
            }

            /// The earliest `tau` in `(0, h]` where a `triggered` event
            /// function is negative, to within `1e-13 h`: the far end of an
            /// Illinois bracket on their minimum (`stepping.rs`, `locate`).
            fn locate<const FREE: bool>(&self, mode: &Mode, t: #f, y: &[#f; NY], h: #f, triggered: &[bool; NE]) -> #f {
                let g = |tau: #f| {
                    let values = self.event_values::<FREE>(mode, t + tau, &self.rk4::<FREE>(mode, t, y, tau));
                    let mut least = #f::INFINITY;
                    for j in 0..NE {
                        if triggered[j] {
                            least = least.min(values[j]);
                        }
                    }
                    least
                };
                let (mut a, mut fa) = (0.0, g(0.0));
                let (mut b, mut fb) = (h, g(h));
                if fa < 0.0 {
                    return 0.0;
                }
                if fb >= 0.0 {
                    return h;
                }
                let tol = 1e-13 * h;
                let mut side = 0;
                for _ in 0..200 {
                    if b - a <= tol {
                        break;
                    }
                    let mut c = if fa - fb > 0.0 { a + fa * (b - a) / (fa - fb) } else { 0.5 * (a + b) };
                    c = c.clamp(a + 0.25 * tol, b - 0.25 * tol);
                    let fc = g(c);
                    if !fc.is_finite() {
                        return b;
                    }
                    if fc < 0.0 {
                        b = c;
                        fb = fc;
                        if side == -1 {
                            fa *= 0.5;
                        }
                        side = -1;
                    } else {
                        a = c;
                        fa = fc;
                        if side == 1 {
                            fb *= 0.5;
                        }
                        side = 1;
                    }
                }
                b
            }

            /// Steps from `(t, y)` in `mode` towards the step's end: `true`
            /// when the mode must switch at the new `t` first (an event
            /// function is negative there, or one was located inside the
            /// step, which then ends at the event); `false` once `t` reached
            /// the end. With `!can_switch` the events are ignored. One
            /// iteration of the simulator's stepping loop (`stepping.rs`,
            /// `run`).
            fn advance<const FREE: bool>(&self, mode: &Mode, t: &mut #f, y: &mut [#f; NY], can_switch: bool) -> bool {
                if can_switch && self.event_values::<FREE>(mode, *t, y).iter().any(|&g| g < 0.0) {
                    return true;
                }
                let h = self.dt - *t;
                let y_end = self.rk4::<FREE>(mode, *t, y, h);
                let g = self.event_values::<FREE>(mode, self.dt, &y_end);
                let mut triggered = [false; NE];
                for j in 0..NE {
                    triggered[j] = g[j] < 0.0;
                }
                if !can_switch || !triggered.iter().any(|&x| x) {
                    *t = self.dt;
                    *y = y_end;
                    return false;
                }
                let tau = self.locate::<FREE>(mode, *t, y, h, &triggered);
                if tau >= h {
                    *y = y_end;
                    *t = self.dt;
                } else {
                    *y = self.rk4::<FREE>(mode, *t, y, tau);
                    *t = (*t + tau).min(self.dt);
                }
                true
            }

            /// Re-resolves the mode at `t` and projects `y` on it.
            fn switch(&self, mode: &mut Mode, y: &mut [#f; NY], t: #f) {
                let full = expand(mode, y);
                let (next, reduced) = self.resolve(t, &full, &mode.stuck, &mode.dir, Some(y), Some(mode.pi));
                *y = reduced;
                *mode = next;
            }

            /// The mode the state `full` is in at `t`, coming from a mode with
            /// stuck set `stuck` and directions `dir`, and the state
            /// projected on it in the mode's coordinates, where its event
            /// offsets were measured (`hybrid.rs`, `System::resolve`).
            fn resolve(
                &self,
                t: #f,
                full: &Full,
                stuck: &[bool; NA],
                dir: &[#f; NA],
                current: Option<&[#f; NY]>,
                prev: Option<Pi>,
            ) -> (Mode, [#f; NY]) {
                #resolve_initial_pi
                #resolve_body
            }

            #settle_fn
            #pi_mode_fn
        }
    }
}
