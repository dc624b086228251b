//! Checks a syntax tree's meaning and turns it into a [`Model`]: names
//! resolve, parameters have no cycles and come out in dependency order,
//! every required key is given, and the physical quantities have sensible
//! values at the model's own parameter values.
//!
//! The parser and the [`crate::builder`] both end here, so a model made in
//! Rust is held to the same rules as a model file.

use super::ast::{
    BlockAst, Entries, Kind, OverrideAst, Owner, ParamAst, RobotAst, Value, ValueType, WheelAst,
};
use super::ctxt::Ctxt;
use super::expr::ExprAst;
use super::suggest;
use crate::expr::EvalError;
use crate::model::{
    Body, Controller, Friction, FrictionOverride, LoopKind, Model, Param, Position, Wheel,
    WheelKind, FRICTION_KEYS,
};
use proc_macro2::Span;
use std::collections::{BTreeMap, BTreeSet, VecDeque};

/// The checked model, or `None` when `cx` holds at least one mistake.
pub(crate) fn validate(ast: &RobotAst, cx: &Ctxt) -> Option<Model> {
    let wheel_names: Vec<&str> = ast
        .wheels
        .iter()
        .flat_map(|w| w.wheels.iter().map(|w| w.name.as_str()))
        .collect();
    let (params, scope) = check_params(&ast.params, &wheel_names, cx);
    let wheels = check_wheels(ast, &scope, cx);
    let n_actuated = wheels
        .as_ref()
        .map(|w| w.iter().filter(|w| w.actuated).count());
    let body = ast.body.as_ref().map(|b| check_body(b, &scope, cx));
    let friction = ast
        .friction
        .as_ref()
        .map(|f| check_friction(f, &scope, &wheel_names, wheels.as_deref(), cx));
    let controller = ast
        .controller
        .as_ref()
        .map(|c| check_controller(c, n_actuated, &scope, cx));
    if cx.has_errors() {
        return None;
    }
    Some(Model {
        name: ast.name.clone(),
        name_span: ast.name_span,
        params,
        wheels: wheels?,
        body: present(body)?,
        friction: present(friction)?,
        controller: present(controller)?,
    })
}

/// An optional block that, when given, checked out: `Some(None)` for a
/// block left out, `None` for a block with a mistake.
fn present<T>(block: Option<Option<T>>) -> Option<Option<T>> {
    block.map_or(Some(None), |b| b.map(Some))
}

/// The names an expression may use, with their numbers where known.
struct Scope {
    /// Every parameter name (even a broken one), for "undefined" checks.
    names: BTreeSet<String>,
    /// The values of the parameters that evaluated.
    values: BTreeMap<String, f64>,
}

/// What a value must satisfy at the model's parameter values.
#[derive(Clone, Copy)]
enum Rule {
    Finite,
    NonNegative,
    Positive,
    /// A castor's offset `d`: either sign is a castor (`d < 0` puts the
    /// wheel ahead of its steering axis), `0` is a steered wheel.
    CastorOffset,
}

impl Scope {
    /// Reports every name of `e` that is no parameter; `true` if all are.
    fn resolve(&self, e: &ExprAst, cx: &Ctxt) -> bool {
        let mut ok = true;
        for (name, span) in &e.refs {
            if !self.names.contains(name) {
                ok = false;
                let candidates = self.names.iter().map(String::as_str).chain(["pi"]);
                cx.error(
                    *span,
                    format!(
                        "undefined parameter `{name}`{}",
                        suggest::closest(name, candidates).map_or_else(
                            || format!("; define it in `params {{ {name} = <expr> }}`"),
                            |c| format!("; did you mean `{c}`?"),
                        ),
                    ),
                );
            }
        }
        ok
    }

    /// Resolves `e` and, when every parameter it uses has a value, checks
    /// `rule`; the number if it passed. `what` names the quantity (``
    /// `radius` of wheel `left` ``); the message points at `span`.
    fn check(&self, e: &ExprAst, span: Span, what: &str, rule: Rule, cx: &Ctxt) -> Option<f64> {
        if !self.resolve(e, cx) {
            return None;
        }
        let v = match e.expr.eval_checked(&|s| self.values.get(s).copied()) {
            Ok(v) => v,
            Err(err @ EvalError::Domain { .. }) => {
                cx.error(span, format!("{what} cannot be evaluated: {err}"));
                return None;
            }
            Err(EvalError::Unbound(_)) => return None,
        };
        if !v.is_finite() {
            cx.error(
                span,
                format!(
                    "{what} is not a finite number (it evaluates to {v}); check for a division by zero"
                ),
            );
            return None;
        }
        let bound = match rule {
            Rule::Finite => None,
            Rule::NonNegative => (v < 0.0).then_some(">= 0"),
            Rule::Positive => (v <= 0.0).then_some("> 0"),
            Rule::CastorOffset if v == 0.0 => {
                cx.error(
                    span,
                    format!(
                        "{what} is 0, but a castor with no offset is a steered wheel; make it \
                         `steered` or give `d` a non-zero value (negative puts the wheel ahead \
                         of its steering axis)"
                    ),
                );
                return None;
            }
            Rule::CastorOffset => None,
        };
        match bound {
            Some(bound) => {
                cx.error(span, format!("{what} must be {bound}, got {v}"));
                None
            }
            None => Some(v),
        }
    }
}

/// The coordinates of `conventions.md` a parameter may not shadow.
fn coordinate_names(wheel_names: &[&str]) -> BTreeSet<String> {
    let mut names: BTreeSet<String> = ["x", "y", "phi"].map(String::from).into();
    for w in wheel_names {
        names.insert(format!("theta_{w}"));
        names.insert(format!("beta_{w}"));
    }
    names
}

/// Checks the `params` block and sorts it so that a definition only uses
/// earlier entries (stable otherwise), as [`Model::values`] needs.
fn check_params(params: &[ParamAst], wheel_names: &[&str], cx: &Ctxt) -> (Vec<Param>, Scope) {
    let coordinates = coordinate_names(wheel_names);
    let mut unique: Vec<&ParamAst> = Vec::new();
    for p in params {
        if unique.iter().any(|q| q.name == p.name) {
            cx.error(
                p.span,
                format!(
                    "duplicate parameter `{}`; remove or rename one of them",
                    p.name
                ),
            );
            continue;
        }
        if p.name == "pi" {
            cx.error(
                p.span,
                "`pi` is a constant; give this parameter another name",
            );
        } else if coordinates.contains(&p.name) {
            cx.error(
                p.span,
                format!(
                    "parameter `{}` has the name of a robot coordinate; give it another name",
                    p.name
                ),
            );
        }
        unique.push(p);
    }
    let mut scope = Scope {
        names: unique.iter().map(|p| p.name.clone()).collect(),
        values: BTreeMap::new(),
    };
    let index: BTreeMap<&str, usize> = unique
        .iter()
        .enumerate()
        .map(|(i, p)| (p.name.as_str(), i))
        .collect();
    // A parameter is sound if its definition parsed and names only parameters.
    let mut sound: Vec<bool> = unique
        .iter()
        .map(|p| p.value.as_ref().is_some_and(|v| scope.resolve(v, cx)))
        .collect();
    let deps: Vec<BTreeSet<usize>> = unique
        .iter()
        .map(|p| {
            p.value
                .iter()
                .flat_map(|v| &v.refs)
                .filter_map(|(name, _)| index.get(name.as_str()).copied())
                .collect()
        })
        .collect();
    let (order, rest) = dependency_order(&deps);
    report_cycles(&unique, &deps, &rest, cx);
    for &i in &rest {
        sound[i] = false;
    }
    let mut ordered = Vec::new();
    for i in order {
        let p = unique[i];
        if !sound[i] || deps[i].iter().any(|&d| !sound[d]) {
            sound[i] = false;
            continue;
        }
        let Some(value) = &p.value else { continue };
        let what = format!("parameter `{}`", p.name);
        match scope.check(value, p.span, &what, Rule::Finite, cx) {
            Some(v) => {
                scope.values.insert(p.name.clone(), v);
                ordered.push(Param {
                    name: p.name.clone(),
                    value: value.expr.clone(),
                    span: p.span,
                });
            }
            None => sound[i] = false,
        }
    }
    (ordered, scope)
}

/// Kahn's algorithm taking the earliest declared ready parameter first, so
/// an already ordered list stays as it is. Returns the order and the
/// parameters left over (on or behind a cycle), in declaration order.
fn dependency_order(deps: &[BTreeSet<usize>]) -> (Vec<usize>, Vec<usize>) {
    let mut placed = vec![false; deps.len()];
    let mut order = Vec::with_capacity(deps.len());
    while let Some(i) = (0..deps.len()).find(|&i| !placed[i] && deps[i].iter().all(|&d| placed[d]))
    {
        placed[i] = true;
        order.push(i);
    }
    let rest = (0..deps.len()).filter(|&i| !placed[i]).collect();
    (order, rest)
}

/// Reports each cycle once, at its earliest declared parameter, as
/// "parameter cycle: `a` -> `b` -> `a`" (`a` uses `b`, which uses `a`).
fn report_cycles(params: &[&ParamAst], deps: &[BTreeSet<usize>], rest: &[usize], cx: &Ctxt) {
    let mut reported = BTreeSet::new();
    for &start in rest {
        if reported.contains(&start) {
            continue;
        }
        let Some(cycle) = shortest_cycle(start, deps, rest) else {
            continue;
        };
        reported.extend(cycle.iter().copied());
        let path: Vec<String> = cycle
            .iter()
            .chain([&start])
            .map(|&i| format!("`{}`", params[i].name))
            .collect();
        cx.error(
            params[start].span,
            format!(
                "parameter cycle: {}; define one of them without the others",
                path.join(" -> ")
            ),
        );
    }
}

/// The shortest path `start -> .. -> start` among `allowed` nodes, without
/// the final return to `start`, if `start` lies on a cycle.
fn shortest_cycle(start: usize, deps: &[BTreeSet<usize>], allowed: &[usize]) -> Option<Vec<usize>> {
    let mut parent: BTreeMap<usize, usize> = BTreeMap::new();
    let mut queue = VecDeque::from([start]);
    while let Some(node) = queue.pop_front() {
        for &next in &deps[node] {
            if next == start {
                let mut path = vec![node];
                let mut at = node;
                while at != start {
                    at = parent[&at];
                    path.push(at);
                }
                path.reverse();
                return Some(path);
            }
            if allowed.contains(&next) && !parent.contains_key(&next) {
                parent.insert(next, node);
                queue.push_back(next);
            }
        }
    }
    None
}

/// Reports every required key of `entries` that is not given, at `span`
/// (the wheel's name or the block's keyword).
fn check_required(entries: &Entries, owner: Owner, span: Span, cx: &Ctxt) {
    check_required_except(entries, owner, span, &[], cx);
}

/// [`check_required`] with the keys in `except` not required.
fn check_required_except(entries: &Entries, owner: Owner, span: Span, except: &[&str], cx: &Ctxt) {
    for spec in entries
        .keys
        .iter()
        .filter(|k| k.required && !except.contains(&k.name))
    {
        if entries.get(spec.name).is_some() || entries.suggested.contains(&spec.name) {
            continue;
        }
        let key = spec.name;
        let fix = match spec.ty {
            ValueType::Expr => format!("`{key} = <expr>`"),
            ValueType::Gains => format!("`{key} = <expr>` or `{key} = [<expr>, ...]`"),
            ValueType::Bool => format!("`{key} = true` or `{key} = false`"),
            ValueType::Loop => format!("`{key} = body` or `{key} = wheels`"),
        };
        cx.error(span, format!("{} has no `{key}`; add {fix}", owner.place()));
    }
}

/// The expression given for `key`, with the key's span.
fn expr_entry<'a>(entries: &'a Entries, key: &str) -> Option<(&'a ExprAst, Span)> {
    entries.get(key).and_then(|e| match &e.value {
        Value::Expr(x) => Some((x, e.key_span)),
        _ => None,
    })
}

/// Checks the `key` of `entries` against `rule`; its expression if it passed.
fn checked(
    entries: &Entries,
    key: &str,
    place: &str,
    rule: Rule,
    scope: &Scope,
    cx: &Ctxt,
) -> Option<(crate::Expr, f64)> {
    let (e, span) = expr_entry(entries, key)?;
    let v = scope.check(e, span, &format!("`{key}` {place}"), rule, cx)?;
    Some((e.expr.clone(), v))
}

/// The `wheels` block: present, not empty, unique names, each wheel complete.
fn check_wheels(ast: &RobotAst, scope: &Scope, cx: &Ctxt) -> Option<Vec<Wheel>> {
    let Some(block) = &ast.wheels else {
        cx.error(
            ast.name_span,
            format!(
                "robot `{}` has no `wheels` block; add `wheels {{ NAME: KIND {{ .. }} }}`",
                ast.name
            ),
        );
        return None;
    };
    if block.wheels.is_empty() {
        cx.error(
            block.span,
            "the `wheels` block is empty; add a wheel such as \
             `left: fixed { alpha = pi/2, beta = 0, l = 0.05, radius = 0.02 }`",
        );
        return None;
    }
    let mut seen: BTreeSet<&str> = BTreeSet::new();
    let mut wheels = Vec::new();
    for w in &block.wheels {
        if !seen.insert(&w.name) {
            cx.error(
                w.span,
                format!(
                    "duplicate wheel name `{}`; rename one of the wheels",
                    w.name
                ),
            );
            continue;
        }
        if let Some(wheel) = check_wheel(w, scope, cx) {
            wheels.push(wheel);
        }
    }
    (wheels.len() == block.wheels.len()).then_some(wheels)
}

/// The keys of the polar placement, which `x, y` replace.
const POLAR_KEYS: [&str; 3] = ["alpha", "l", "beta"];

/// Whether the wheel is placed by `x, y` (or gives `yaw`), after checking
/// that it uses one form only: both forms, `x` without `y` or `y` without
/// `x`, and `yaw` without `x, y` are errors naming the wheel.
fn cartesian_form(w: &WheelAst, cx: &Ctxt) -> Option<bool> {
    let e = &w.entries;
    let (x, y, yaw) = (e.get("x"), e.get("y"), e.get("yaw"));
    let cartesian = x.is_some() || y.is_some() || yaw.is_some();
    if !cartesian {
        return Some(false);
    }
    let mut ok = true;
    if let Some(polar) = POLAR_KEYS.iter().find_map(|k| e.get(k)) {
        cx.error(
            polar.key_span,
            format!(
                "wheel `{}` is placed both by `alpha, l` and by `x, y`; give one of the two \
                 forms (`alpha = atan2(y, x)`, `l = hypot(x, y)`)",
                w.name
            ),
        );
        ok = false;
    }
    let missing = |given: &str, absent: &str| {
        cx.error(
            w.span,
            format!(
                "wheel `{}` has `{given}` but no `{absent}`; add `{absent} = <expr>`",
                w.name
            ),
        );
    };
    match (x, y) {
        (Some(_), None) => {
            missing("x", "y");
            ok = false;
        }
        (None, Some(_)) => {
            missing("y", "x");
            ok = false;
        }
        (None, None) => {
            missing("yaw", "x");
            ok = false;
        }
        (Some(_), Some(_)) => {}
    }
    ok.then_some(true)
}

/// One wheel: its kind's keys, angles finite, `l >= 0`, `d != 0`, `radius > 0`.
fn check_wheel(w: &WheelAst, scope: &Scope, cx: &Ctxt) -> Option<Wheel> {
    let kind = w.kind?;
    let e = &w.entries;
    let cartesian = cartesian_form(w, cx);
    let except: &[&str] = if cartesian == Some(false) {
        &[]
    } else {
        &POLAR_KEYS
    };
    check_required_except(
        e,
        Owner::Wheel {
            name: &w.name,
            kind,
        },
        w.span,
        except,
        cx,
    );
    let place = format!("of wheel `{}`", w.name);
    let get = |key, rule| checked(e, key, &place, rule, scope, cx).map(|(x, _)| x);
    let (alpha, l, position) = match cartesian? {
        false => (
            get("alpha", Rule::Finite),
            get("l", Rule::NonNegative),
            None,
        ),
        true => {
            let (x, y) = (get("x", Rule::Finite), get("y", Rule::Finite));
            let yaw = match kind {
                Kind::Fixed | Kind::Swedish => match e.get("yaw") {
                    Some(_) => get("yaw", Rule::Finite),
                    None => Some(crate::Expr::zero()),
                }
                .map(Some),
                _ => Some(None),
            };
            let position = x
                .zip(y)
                .zip(yaw)
                .map(|((x, y), yaw)| Position { x, y, yaw });
            let (alpha, l) = position.as_ref().map(Position::polar).unzip();
            (alpha, l, Some(position))
        }
    };
    let radius = get("radius", Rule::Positive);
    let beta = || match &position {
        Some(p) => p
            .as_ref()
            .and_then(|p| p.yaw.as_ref().map(|yaw| p.beta(yaw))),
        None => get("beta", Rule::Finite),
    };
    let kind = match kind {
        Kind::Fixed => beta().map(|beta| WheelKind::Fixed { beta }),
        Kind::Steered => Some(WheelKind::Steered),
        Kind::Castor => get("d", Rule::CastorOffset).map(|d| WheelKind::Castor { d }),
        Kind::Swedish => {
            let beta = beta();
            let gamma = get("gamma", Rule::Finite);
            beta.zip(gamma)
                .map(|(beta, gamma)| WheelKind::Swedish { beta, gamma })
        }
        Kind::Spherical => Some(WheelKind::Spherical),
    };
    let actuated = match e.get("actuated").map(|a| &a.value) {
        Some(Value::Bool(b)) => *b,
        _ => w.kind.is_some_and(Kind::default_actuated),
    };
    let position = match position {
        Some(p) => Some(p?),
        None => None,
    };
    Some(Wheel {
        name: w.name.clone(),
        kind: kind?,
        alpha: alpha?,
        l: l?,
        position,
        radius: radius?,
        actuated,
        span: w.span,
    })
}

/// `body { mass > 0, inertia > 0, com = [X, Y] }`: the mass matrix must be
/// invertible.
fn check_body(b: &BlockAst, scope: &Scope, cx: &Ctxt) -> Option<Body> {
    let e = &b.entries;
    check_required(e, Owner::Block("body"), b.span, cx);
    let get = |key| checked(e, key, "in `body`", Rule::Positive, scope, cx).map(|(x, _)| x);
    let mass = get("mass");
    let inertia = get("inertia");
    let com = match e.get("com") {
        None => Some(None),
        Some(entry) => match &entry.value {
            Value::Gains(point) if point.len() == 2 => {
                let coordinate = |i: usize, what: &str| {
                    scope
                        .check(&point[i], point[i].span, what, Rule::Finite, cx)
                        .map(|_| point[i].expr.clone())
                };
                let x = coordinate(0, "`com` x in `body`");
                let y = coordinate(1, "`com` y in `body`");
                x.zip(y).map(|(x, y)| Some([x, y]))
            }
            Value::Gains(point) => {
                cx.error(
                    entry.key_span,
                    format!(
                        "`com` in `body` has {} values; give the centre of mass as `com = [X, Y]` \
                         (metres, robot frame)",
                        point.len()
                    ),
                );
                None
            }
            _ => None,
        },
    };
    Some(Body {
        mass: mass?,
        inertia: inertia?,
        com: com?,
        span: b.span,
    })
}

/// What each key of a friction law must be: coefficients `>= 0`, a given
/// `normal` force `> 0` ([`FRICTION_KEYS`]' order).
const FRICTION_RULES: [Rule; 5] = [
    Rule::NonNegative,
    Rule::NonNegative,
    Rule::NonNegative,
    Rule::NonNegative,
    Rule::Positive,
];

/// `friction { .. }` (paper eq. 25-29): coefficients `>= 0`, `mu_s >= mu_k`,
/// a given `normal` force `> 0`, for the block and for each wheel's entry,
/// which must name an actuated wheel (`wheel_names` are every wheel's,
/// `wheels` the checked ones, `None` when they did not check out).
fn check_friction(
    f: &BlockAst,
    scope: &Scope,
    wheel_names: &[&str],
    wheels: Option<&[Wheel]>,
    cx: &Ctxt,
) -> Option<Friction> {
    let e = &f.entries;
    check_required(e, Owner::Block("friction"), f.span, cx);
    let values: [_; 5] = std::array::from_fn(|i| {
        let key = FRICTION_KEYS[i];
        e.get(key)
            .map(|_| checked(e, key, "in `friction`", FRICTION_RULES[i], scope, cx))
    });
    let number = |i: usize| values[i].as_ref().and_then(|v| v.as_ref().map(|(_, x)| *x));
    let (shared_k, shared_s) = (number(0), number(1));
    if let (Some(k), Some(s)) = (shared_k, shared_s) {
        if s < k {
            let span = e.get("mu_s").map_or(f.span, |m| m.key_span);
            mu_s_below_mu_k(span, s, k, "", cx);
            return None;
        }
    }
    let mut overrides: Option<Vec<FrictionOverride>> = Some(Vec::new());
    for (i, o) in f.overrides.iter().enumerate() {
        let checked = check_override(o, scope, wheel_names, wheels, (shared_k, shared_s), cx);
        if f.overrides[..i].iter().any(|p| p.wheel == o.wheel) {
            cx.error(
                o.span,
                format!(
                    "`friction` has two entries for wheel `{}`; merge them into one",
                    o.wheel
                ),
            );
            overrides = None;
        }
        match (checked, &mut overrides) {
            (Some(c), Some(all)) => all.push(c),
            _ => overrides = None,
        }
    }
    let [mu_k, mu_s, mu_v, c_s, normal] = values;
    let required = |v: Option<Option<(crate::Expr, f64)>>| v.flatten().map(|(x, _)| x);
    Some(Friction {
        mu_k: required(mu_k)?,
        mu_s: required(mu_s)?,
        mu_v: required(mu_v)?,
        c_s: required(c_s)?,
        normal: normal.map_or(Some(None), |n| n.map(|(x, _)| Some(x)))?,
        overrides: overrides?,
        span: f.span,
    })
}

/// One wheel's entry of `friction`: an actuated wheel of the model, its
/// values by the block's rules, and `mu_s >= mu_k` with the block's
/// `shared` values `(mu_k, mu_s)` where the entry gives only one of them.
fn check_override(
    o: &OverrideAst,
    scope: &Scope,
    wheel_names: &[&str],
    wheels: Option<&[Wheel]>,
    shared: (Option<f64>, Option<f64>),
    cx: &Ctxt,
) -> Option<FrictionOverride> {
    let actuated: Option<Vec<&str>> = wheels.map(|ws| {
        ws.iter()
            .filter(|w| w.actuated)
            .map(|w| w.name.as_str())
            .collect()
    });
    if !wheel_names.contains(&o.wheel.as_str()) {
        cx.error(
            o.span,
            format!(
                "`friction` has an entry for `{}`, which is no wheel of this robot; its wheels are {}{}",
                o.wheel,
                suggest::quoted_list(wheel_names.iter().copied()),
                suggest::hint(&o.wheel, wheel_names.iter().copied()),
            ),
        );
        return None;
    }
    if let Some(actuated) = actuated.as_ref().filter(|a| !a.contains(&o.wheel.as_str())) {
        cx.error(
            o.span,
            format!(
                "wheel `{}` is not actuated, and friction acts on the actuated wheels ({}); remove its entry from `friction`",
                o.wheel,
                suggest::quoted_list(actuated.iter().copied()),
            ),
        );
        return None;
    }
    let e = &o.entries;
    let place = format!("in {}", Owner::WheelFriction { wheel: &o.wheel }.place());
    let mut ok = true;
    let mut numbers = [None; 5];
    let values: [_; 5] = std::array::from_fn(|i| {
        let key = FRICTION_KEYS[i];
        e.get(key)?;
        let value = checked(e, key, &place, FRICTION_RULES[i], scope, cx);
        ok &= value.is_some();
        value.map(|(x, v)| {
            numbers[i] = Some(v);
            x
        })
    });
    let k = numbers[0].or(shared.0);
    let s = numbers[1].or(shared.1);
    if let (Some(k), Some(s)) = (k, s) {
        if s < k && (numbers[0].is_some() || numbers[1].is_some()) {
            let key = if numbers[1].is_some() { "mu_s" } else { "mu_k" };
            let span = e.get(key).map_or(o.span, |m| m.key_span);
            mu_s_below_mu_k(span, s, k, &format!(" for wheel `{}`", o.wheel), cx);
            ok = false;
        }
    }
    ok.then(|| FrictionOverride {
        wheel: o.wheel.clone(),
        values,
        span: o.span,
    })
}

/// The error of a static coefficient below the kinetic one, at `span`;
/// `whose` says for which wheel (empty for the block).
fn mu_s_below_mu_k(span: Span, s: f64, k: f64, whose: &str, cx: &Ctxt) {
    cx.error(
        span,
        format!(
            "`mu_s` ({s}) is less than `mu_k` ({k}){whose}; static friction is at least \
             kinetic friction, so raise `mu_s` or lower `mu_k`"
        ),
    );
}

/// `controller { .. }` (paper Fig. 1, 4): gains `>= 0` in a valid number
/// for the loop, `force_limit > 0`. `n_actuated` is `None` when the wheels
/// did not check out (the gain count is then not checked).
fn check_controller(
    c: &BlockAst,
    n_actuated: Option<usize>,
    scope: &Scope,
    cx: &Ctxt,
) -> Option<Controller> {
    let e = &c.entries;
    check_required(e, Owner::Block("controller"), c.span, cx);
    let loop_kind = match e.get("loop").map(|l| &l.value) {
        Some(Value::Loop(kind)) => Some(*kind),
        _ => None,
    };
    if let (Some(LoopKind::Wheels), Some(0)) = (loop_kind, n_actuated) {
        let span = e.get("loop").map_or(c.span, |l| l.key_span);
        cx.error(
            span,
            "`loop = wheels` needs an actuated wheel; set `actuated = true` on one or use \
             `loop = body`",
        );
    }
    let kp = check_gains(e, "kp", loop_kind, n_actuated, scope, cx);
    let ki = check_gains(e, "ki", loop_kind, n_actuated, scope, cx);
    let force_limit = checked(
        e,
        "force_limit",
        "in `controller`",
        Rule::Positive,
        scope,
        cx,
    );
    Some(Controller {
        loop_kind: loop_kind?,
        kp: kp?,
        ki: ki?,
        force_limit: force_limit?.0,
        span: c.span,
    })
}

/// One gain for every channel, or one per channel: each mobility velocity
/// for `loop = body` (`v`, `v_y` where the robot moves sideways, `omega`: at
/// most three; the derivation knows how many and `Runtime` checks it), each
/// actuated wheel for `loop = wheels`.
fn check_gains(
    e: &Entries,
    key: &str,
    loop_kind: Option<LoopKind>,
    n_actuated: Option<usize>,
    scope: &Scope,
    cx: &Ctxt,
) -> Option<Vec<crate::Expr>> {
    let entry = e.get(key)?;
    let Value::Gains(gains) = &entry.value else {
        return None;
    };
    let channels = match loop_kind {
        Some(LoopKind::Body) if gains.len() > 3 => Some((
            3,
            "`loop = body` takes 1, or one per mobility velocity (at most 3: `v`, `v_y`, `omega`)"
                .to_string(),
        )),
        Some(LoopKind::Body) => None,
        Some(LoopKind::Wheels) => match n_actuated {
            None | Some(0) => None,
            Some(1) => Some((
                1,
                "`loop = wheels` takes 1 (the one actuated wheel)".to_string(),
            )),
            Some(n) => Some((
                n,
                format!("`loop = wheels` takes 1 or {n} (one per actuated wheel)"),
            )),
        },
        None => None,
    };
    let mut ok = true;
    if let Some((n, expected)) = channels {
        if gains.len() != 1 && gains.len() != n {
            cx.error(
                entry.key_span,
                format!("`{key}` has {} gains but {expected}", gains.len()),
            );
            ok = false;
        }
    }
    let mut out = Vec::new();
    for (i, g) in gains.iter().enumerate() {
        let what = if gains.len() == 1 {
            format!("`{key}` in `controller`")
        } else {
            format!("gain {} of `{key}` in `controller`", i + 1)
        };
        match scope.check(g, g.span, &what, Rule::NonNegative, cx) {
            Some(_) => out.push(g.expr.clone()),
            None => ok = false,
        }
    }
    ok.then_some(out)
}
