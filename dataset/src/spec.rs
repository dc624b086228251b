//! The spec file (`dataset.md`): TOML read with its spans, so that every
//! mistake is reported at its line and column, all of them at once.

use crate::distribution::Distribution;
use crate::Error;
use serde_json::json;
use std::ops::Range;
use std::path::{Path, PathBuf};
use toml::de::{DeTable, DeValue};
use toml::Spanned;

/// Knots one trajectory's input may have per wheel or setpoint component.
const MAX_KNOTS: f64 = 100_000.0;

/// A checked spec, every default filled in.
#[derive(Clone, Debug, PartialEq)]
pub struct Spec {
    /// The model file as the spec names it, relative to the spec's folder.
    pub model: String,
    pub trajectories: u64,
    pub seed: u64,
    /// Simulated seconds per trajectory.
    pub duration: f64,
    /// Output sample interval in s.
    pub dt: f64,
    pub integrator: IntegratorSpec,
    /// Trajectories per output part.
    pub part_size: u64,
    /// The `[params]` entries in spec order.
    pub params: Vec<Entry>,
    /// The `[initial]` entries in spec order.
    pub initial: Vec<Entry>,
    pub input: Option<InputSpec>,
    /// `[input]`'s `steer`: per independent steered wheel (the entry's
    /// name), its angle in rad at every knot, linear between them.
    pub steer: Vec<Entry>,
    /// `[input]`'s `delta`: [`Spec::steer`] from straight ahead, each
    /// wheel's `delta_<wheel>` (conventions.md).
    pub delta: Vec<Entry>,
}

/// The integrator and its settings; defaults as `chassis simulate`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IntegratorSpec {
    Dopri { rtol: f64, atol: f64 },
    Rk4 { step: f64 },
}

/// One named value of `[params]` or `[initial]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    pub name: String,
    pub distribution: Distribution,
    /// Where the entry's name is in the spec, for errors that concern it.
    pub at: Position,
}

/// A line and column of the spec file, both from 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Position {
    pub line: usize,
    pub column: usize,
}

/// `[input]`: what drives every trajectory.
#[derive(Clone, Debug, PartialEq)]
pub enum InputSpec {
    /// Open loop: every actuated wheel's force through knots every
    /// `knot_interval` s, each uniform in `range` (N), linear between them.
    Forces {
        knot_interval: f64,
        range: (f64, f64),
    },
    /// Closed loop: a piecewise-constant setpoint changing every
    /// `knot_interval` s, each named component drawn from its distribution
    /// (unnamed ones 0).
    Setpoints {
        knot_interval: f64,
        setpoint: Vec<Entry>,
    },
}

impl InputSpec {
    /// The knot times for a run of `duration` s: piecewise-linear forces
    /// reach or pass the end; a piecewise-constant setpoint's last knot lies
    /// before it (or is the one knot at 0).
    pub fn knot_times(&self, duration: f64) -> Vec<f64> {
        let (interval, linear) = match self {
            InputSpec::Forces { knot_interval, .. } => (*knot_interval, true),
            InputSpec::Setpoints { knot_interval, .. } => (*knot_interval, false),
        };
        let spans = (duration / interval).ceil().max(0.0) as usize;
        let count = if linear { spans + 1 } else { spans.max(1) };
        (0..count).map(|i| i as f64 * interval).collect()
    }
}

impl Spec {
    /// Reads the spec file at `path`.
    pub fn read(path: &Path) -> Result<Spec, Error> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::new(format!("error: cannot read `{}`: {e}", path.display())))?;
        Spec::parse(&text, &path.display().to_string())
    }

    /// Parses spec text; `origin` names it in errors (`origin:line:column`).
    pub fn parse(text: &str, origin: &str) -> Result<Spec, Error> {
        let mut cx = Ctxt {
            text,
            origin,
            errors: Vec::new(),
        };
        let spec = match DeTable::parse(text) {
            Ok(root) => cx.spec(root.get_ref()),
            Err(e) => {
                let at = e.span().map_or(0, |s| s.start);
                cx.error(at, format!("malformed TOML: {}", e.message()));
                None
            }
        };
        cx.finish()?;
        Ok(spec.expect("a spec without errors"))
    }

    /// The model file, resolved against the folder of the spec at `spec_path`.
    pub fn model_path(&self, spec_path: &Path) -> PathBuf {
        spec_path
            .parent()
            .unwrap_or(Path::new(""))
            .join(&self.model)
    }

    /// The number of output parts.
    pub fn parts(&self) -> u64 {
        self.trajectories.div_ceil(self.part_size)
    }

    /// The trajectories of part `p`.
    pub fn part_range(&self, p: u64) -> Range<u64> {
        let first = p * self.part_size;
        first..(first + self.part_size).min(self.trajectories)
    }

    /// The spec as run, for `dataset.json`: every key with its default
    /// filled in, entries in spec order.
    pub fn to_json(&self) -> serde_json::Value {
        let entries = |list: &[Entry]| {
            serde_json::Value::Object(
                list.iter()
                    .map(|e| (e.name.clone(), e.distribution.to_json()))
                    .collect(),
            )
        };
        let mut spec = json!({
            "model": self.model,
            "trajectories": self.trajectories,
            "seed": self.seed,
            "duration": self.duration,
            "dt": self.dt,
        });
        let map = spec.as_object_mut().expect("an object");
        match self.integrator {
            IntegratorSpec::Dopri { rtol, atol } => {
                map.insert("integrator".into(), json!("dopri"));
                map.insert("rtol".into(), json!(rtol));
                map.insert("atol".into(), json!(atol));
            }
            IntegratorSpec::Rk4 { step } => {
                map.insert("integrator".into(), json!("rk4"));
                map.insert("step".into(), json!(step));
            }
        }
        map.insert("part_size".into(), json!(self.part_size));
        map.insert("params".into(), entries(&self.params));
        map.insert("initial".into(), entries(&self.initial));
        if let Some(input) = &self.input {
            let input = match input {
                InputSpec::Forces {
                    knot_interval,
                    range,
                } => {
                    json!({"kind": "forces", "knot_interval": knot_interval, "range": [range.0, range.1]})
                }
                InputSpec::Setpoints {
                    knot_interval,
                    setpoint,
                } => {
                    json!({"kind": "setpoints", "knot_interval": knot_interval, "setpoint": entries(setpoint)})
                }
            };
            map.insert("input".into(), input);
            if !self.steer.is_empty() {
                map["input"]["steer"] = entries(&self.steer);
            }
            if !self.delta.is_empty() {
                map["input"]["delta"] = entries(&self.delta);
            }
        }
        spec
    }
}

/// The parser's context: the text for positions, and the errors so far.
struct Ctxt<'a> {
    text: &'a str,
    origin: &'a str,
    errors: Vec<(usize, String)>,
}

type Table<'i> = DeTable<'i>;
type Value<'i> = Spanned<DeValue<'i>>;

const TOP_KEYS: &[&str] = &[
    "model",
    "trajectories",
    "seed",
    "duration",
    "dt",
    "integrator",
    "rtol",
    "atol",
    "step",
    "part_size",
    "params",
    "initial",
    "input",
];

const BLOCKS: &[&str] = &["body", "friction", "controller"];
const DISTRIBUTIONS: &[&str] = &["uniform", "normal", "choice"];

impl<'a> Ctxt<'a> {
    fn position(&self, offset: usize) -> Position {
        let before = &self.text[..offset.min(self.text.len())];
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        Position { line, column }
    }

    fn error(&mut self, offset: usize, message: String) {
        self.errors.push((offset, message));
    }

    fn finish(mut self) -> Result<(), Error> {
        if self.errors.is_empty() {
            return Ok(());
        }
        self.errors.sort_by_key(|(offset, _)| *offset);
        let lines: Vec<String> = self
            .errors
            .iter()
            .map(|(offset, message)| {
                let p = self.position(*offset);
                format!("{}:{}:{}: error: {message}", self.origin, p.line, p.column)
            })
            .collect();
        Err(Error::new(lines.join("\n")))
    }

    /// The source text of a value, for quoting it in a message.
    fn quote(&self, span: Range<usize>) -> &'a str {
        self.text.get(span).unwrap_or("").trim()
    }

    fn spec(&mut self, root: &Table) -> Option<Spec> {
        for (key, _) in root.iter() {
            if !TOP_KEYS.contains(&key.get_ref().as_ref()) {
                let message = format!(
                    "unknown key `{}`; a spec has {}",
                    key.get_ref(),
                    list(TOP_KEYS)
                );
                self.error(key.span().start, message);
            }
        }
        let model = self.required(root, "model", |cx, v| cx.string(v));
        let trajectories = self.required(root, "trajectories", |cx, v| cx.count(v, 1));
        let seed = self
            .optional(root, "seed", |cx, v| cx.count(v, 0))
            .unwrap_or(0);
        let duration = self
            .optional(root, "duration", |cx, v| cx.seconds(v, true))
            .unwrap_or(5.0);
        let dt = self
            .optional(root, "dt", |cx, v| cx.seconds(v, false))
            .unwrap_or(1e-3);
        let part_size = self
            .optional(root, "part_size", |cx, v| cx.count(v, 1))
            .unwrap_or(100);
        let integrator = self.integrator(root, dt);
        let params = self.entries(root, "params", true);
        let initial = self.entries(root, "initial", false);
        let (mut steer, mut delta) = (Some(Vec::new()), Some(Vec::new()));
        let input = match root.get("input") {
            None => None,
            Some(v) => match v.get_ref().as_table() {
                Some(t) => {
                    if let Some(angles) = t.get("steer") {
                        steer = self.components(angles, "{ front = [lo, hi] }");
                    }
                    if let Some(angles) = t.get("delta") {
                        delta = self.components(angles, "{ front = [lo, hi] }");
                    }
                    self.input(t, v.span(), duration)
                }
                None => {
                    self.expected(v, "a table `[input]`");
                    None
                }
            },
        };
        let (params, initial) = (params?, initial?);
        let mut names: Vec<&str> = Vec::new();
        for e in params.iter().chain(&initial) {
            if names.contains(&e.name.as_str()) {
                self.errors.push((
                    self.offset_of(e.at),
                    format!(
                        "`{}` is both a parameter and an initial value; the trajectories table names its columns by them, so they must differ",
                        e.name
                    ),
                ));
            }
            names.push(&e.name);
        }
        Some(Spec {
            model: model?,
            trajectories: trajectories?,
            seed,
            duration,
            dt,
            integrator: integrator?,
            part_size,
            params,
            initial,
            input,
            steer: steer?,
            delta: delta?,
        })
    }

    fn offset_of(&self, at: Position) -> usize {
        let line_start: usize = self
            .text
            .split_inclusive('\n')
            .take(at.line - 1)
            .map(str::len)
            .sum();
        let column: usize = self.text[line_start..]
            .chars()
            .take(at.column - 1)
            .map(char::len_utf8)
            .sum();
        line_start + column
    }

    fn required<T>(
        &mut self,
        table: &Table,
        key: &str,
        read: impl FnOnce(&mut Self, &Value) -> Option<T>,
    ) -> Option<T> {
        match table.get(key) {
            Some(v) => read(self, v),
            None => {
                self.error(0, format!("the spec has no `{key}`; add `{key} = ...`"));
                None
            }
        }
    }

    fn optional<T>(
        &mut self,
        table: &Table,
        key: &str,
        read: impl FnOnce(&mut Self, &Value) -> Option<T>,
    ) -> Option<T> {
        table.get(key).and_then(|v| read(self, v))
    }

    fn expected(&mut self, v: &Value, what: &str) {
        let message = format!("`{}` is not {what}", self.quote(v.span()));
        self.error(v.span().start, message);
    }

    fn string(&mut self, v: &Value) -> Option<String> {
        match v.get_ref().as_str() {
            Some(s) => Some(s.to_string()),
            None => {
                self.expected(v, "a string in quotes");
                None
            }
        }
    }

    /// A finite number: a TOML integer or float.
    fn number(&mut self, v: &Value) -> Option<f64> {
        let parsed = match v.get_ref() {
            DeValue::Integer(i) => i64::from_str_radix(i.as_str(), i.radix())
                .ok()
                .map(|i| i as f64),
            DeValue::Float(f) => f.as_str().replace('_', "").parse::<f64>().ok(),
            _ => None,
        };
        match parsed {
            Some(x) if x.is_finite() => Some(x),
            _ => {
                self.expected(v, "a finite number");
                None
            }
        }
    }

    /// A whole number `>= min`.
    fn count(&mut self, v: &Value, min: u64) -> Option<u64> {
        let parsed = match v.get_ref() {
            DeValue::Integer(i) => u64::from_str_radix(i.as_str(), i.radix()).ok(),
            _ => None,
        };
        match parsed {
            Some(n) if n >= min => Some(n),
            _ => {
                self.expected(v, &format!("a whole number >= {min}"));
                None
            }
        }
    }

    /// Seconds: `> 0`, or `>= 0` where zero is allowed.
    fn seconds(&mut self, v: &Value, zero: bool) -> Option<f64> {
        let x = self.number(v)?;
        if x > 0.0 || (zero && x == 0.0) {
            Some(x)
        } else {
            let bound = if zero { ">= 0" } else { "> 0" };
            self.expected(v, &format!("a number of seconds {bound}"));
            None
        }
    }

    fn integrator(&mut self, root: &Table, dt: f64) -> Option<IntegratorSpec> {
        let name = match root.get("integrator") {
            None => "dopri".to_string(),
            Some(v) => self.string(v)?,
        };
        let misplaced = |cx: &mut Self, key: &str, other: &str| {
            if let Some(v) = root.get(key) {
                let message = format!(
                    "`{key}` is a setting of `integrator = \"{other}\"`, not of `\"{name}\"`"
                );
                cx.error(v.span().start, message);
            }
        };
        match name.as_str() {
            "dopri" => {
                misplaced(self, "step", "rk4");
                let tolerance = |cx: &mut Self, key: &str, default: f64| match root.get(key) {
                    None => Some(default),
                    Some(v) => {
                        let x = cx.number(v)?;
                        if x >= 0.0 {
                            Some(x)
                        } else {
                            cx.expected(v, "a tolerance >= 0");
                            None
                        }
                    }
                };
                let rtol = tolerance(self, "rtol", 1e-9);
                let atol = tolerance(self, "atol", 1e-12);
                Some(IntegratorSpec::Dopri {
                    rtol: rtol?,
                    atol: atol?,
                })
            }
            "rk4" => {
                misplaced(self, "rtol", "dopri");
                misplaced(self, "atol", "dopri");
                let step = self
                    .optional(root, "step", |cx, v| cx.seconds(v, false))
                    .unwrap_or(dt);
                Some(IntegratorSpec::Rk4 { step })
            }
            _ => {
                let v = root.get("integrator").expect("a named integrator");
                let message = format!(
                    "unknown integrator `{}`; use `\"dopri\"` (adaptive) or `\"rk4\"` (fixed step)",
                    self.quote(v.span())
                );
                self.error(v.span().start, message);
                None
            }
        }
    }

    /// `[params]` or `[initial]`: names to numbers or distributions. In
    /// `[params]`, a block written as a table (`friction.mu_k = ..` without
    /// quotes) reads as its dotted names.
    fn entries(&mut self, root: &Table, key: &str, blocks: bool) -> Option<Vec<Entry>> {
        let Some(v) = root.get(key) else {
            return Some(Vec::new());
        };
        let Some(table) = v.get_ref().as_table() else {
            self.expected(v, &format!("a table `[{key}]`"));
            return None;
        };
        let mut entries = Vec::new();
        let ok = self.collect_entries(table, "", blocks, &mut entries);
        ok.then_some(entries)
    }

    fn collect_entries(
        &mut self,
        table: &Table,
        prefix: &str,
        blocks: bool,
        out: &mut Vec<Entry>,
    ) -> bool {
        let mut ok = true;
        for (key, value) in table.iter() {
            let name = format!("{prefix}{}", key.get_ref());
            let nested = blocks
                && value.get_ref().as_table().is_some_and(|t| {
                    !t.iter()
                        .any(|(k, _)| DISTRIBUTIONS.contains(&k.get_ref().as_ref()))
                })
                && BLOCKS.contains(&name.split('.').next().unwrap_or(""));
            if nested {
                let inner = value.get_ref().as_table().expect("a table");
                ok &= self.collect_entries(inner, &format!("{name}."), blocks, out);
                continue;
            }
            match self.distribution(value) {
                Some(distribution) => out.push(Entry {
                    name,
                    distribution,
                    at: self.position(key.span().start),
                }),
                None => ok = false,
            }
        }
        ok
    }

    /// A number, `{ uniform = [lo, hi] }`, `{ normal = [mean, sd] }` or
    /// `{ choice = [a, b, ...] }`.
    fn distribution(&mut self, v: &Value) -> Option<Distribution> {
        let table = match v.get_ref() {
            DeValue::Integer(_) | DeValue::Float(_) => {
                return self.number(v).map(Distribution::Fixed)
            }
            DeValue::Table(t) => t,
            _ => {
                self.expected(
                    v,
                    "a number or a distribution (`{ uniform = [lo, hi] }`, `{ normal = [mean, sd] }`, `{ choice = [a, b] }`)",
                );
                return None;
            }
        };
        let mut iter = table.iter();
        let (Some((kind, args)), None) = (iter.next(), iter.next()) else {
            self.expected(
                v,
                "one distribution (`{ uniform = [lo, hi] }`, `{ normal = [mean, sd] }` or `{ choice = [a, b] }`)",
            );
            return None;
        };
        let numbers = self.numbers(args)?;
        let quoted = self.quote(v.span()).to_string();
        match kind.get_ref().as_ref() {
            "uniform" => {
                let (lo, hi) = self.pair(args, &numbers, "[lo, hi]")?;
                if lo < hi {
                    return Some(Distribution::Uniform(lo, hi));
                }
                let message = if lo == hi {
                    format!("`{quoted}` is an empty range; for a fixed value write the number `{lo}` instead")
                } else {
                    format!(
                        "`{quoted}` is an inverted range; write it low to high: `{{ uniform = [{hi}, {lo}] }}`"
                    )
                };
                self.error(args.span().start, message);
                None
            }
            "normal" => {
                let (mean, sd) = self.pair(args, &numbers, "[mean, sd]")?;
                if sd > 0.0 {
                    return Some(Distribution::Normal(mean, sd));
                }
                let message = format!(
                    "`{quoted}`: the standard deviation must be > 0; for a fixed value write the number `{mean}` instead"
                );
                self.error(args.span().start, message);
                None
            }
            "choice" => {
                if numbers.is_empty() {
                    let message = format!("`{quoted}` has nothing to choose from; list the values");
                    self.error(args.span().start, message);
                    return None;
                }
                Some(Distribution::Choice(numbers))
            }
            other => {
                let message = format!(
                    "unknown distribution `{other}`; use {}",
                    list(DISTRIBUTIONS)
                );
                self.error(kind.span().start, message);
                None
            }
        }
    }

    fn numbers(&mut self, v: &Value) -> Option<Vec<f64>> {
        let Some(items) = v.get_ref().as_array() else {
            self.expected(v, "a list of numbers `[..]`");
            return None;
        };
        let mut out = Vec::with_capacity(items.len());
        let mut ok = true;
        for item in items.iter() {
            match self.number(item) {
                Some(x) => out.push(x),
                None => ok = false,
            }
        }
        ok.then_some(out)
    }

    fn pair(&mut self, v: &Value, numbers: &[f64], form: &str) -> Option<(f64, f64)> {
        match numbers {
            [a, b] => Some((*a, *b)),
            _ => {
                self.expected(v, &format!("two numbers `{form}`"));
                None
            }
        }
    }

    /// A `[lo, hi]` range with `lo < hi`.
    fn range(&mut self, v: &Value) -> Option<(f64, f64)> {
        let numbers = self.numbers(v)?;
        let (lo, hi) = self.pair(v, &numbers, "[lo, hi]")?;
        if lo < hi {
            return Some((lo, hi));
        }
        let quoted = self.quote(v.span()).to_string();
        let message = if lo == hi {
            format!("`{quoted}` is an empty range; give `[lo, hi]` with lo < hi")
        } else {
            format!("`{quoted}` is an inverted range; write it low to high: `[{hi}, {lo}]`")
        };
        self.error(v.span().start, message);
        None
    }

    fn input(&mut self, table: &Table, span: Range<usize>, duration: f64) -> Option<InputSpec> {
        let kind = match table.get("kind") {
            Some(v) => self.string(v).map(|k| (k, v.span())),
            None => {
                self.error(
                    span.start,
                    "`[input]` has no `kind`; add `kind = \"forces\"` or `kind = \"setpoints\"`"
                        .into(),
                );
                None
            }
        };
        let knot_interval = match table.get("knot_interval") {
            Some(v) => self.seconds(v, false),
            None => {
                self.error(
                    span.start,
                    "`[input]` has no `knot_interval`; add the seconds between knots, `knot_interval = 0.5`".into(),
                );
                None
            }
        };
        if let Some(ki) = knot_interval {
            if duration / ki > MAX_KNOTS {
                let v = table.get("knot_interval").expect("a knot interval");
                let message = format!(
                    "`knot_interval = {}` gives more than {MAX_KNOTS} knots in {duration} s; make it longer",
                    self.quote(v.span())
                );
                self.error(v.span().start, message);
            }
        }
        let (kind, kind_span) = kind?;
        let allowed: &[&str] = match kind.as_str() {
            "forces" => &["kind", "knot_interval", "range", "steer", "delta"],
            "setpoints" => &["kind", "knot_interval", "setpoint", "steer", "delta"],
            _ => {
                let message = format!(
                    "unknown input kind `\"{kind}\"`; use `\"forces\"` (open loop) or `\"setpoints\"` (the model's controller)"
                );
                self.error(kind_span.start, message);
                return None;
            }
        };
        for (key, _) in table.iter() {
            if !allowed.contains(&key.get_ref().as_ref()) {
                let message = format!(
                    "`{}` is not a key of `kind = \"{kind}\"`; it takes {}",
                    key.get_ref(),
                    list(&allowed[1..])
                );
                self.error(key.span().start, message);
            }
        }
        match kind.as_str() {
            "forces" => {
                let range = match table.get("range") {
                    Some(v) => self.range(v),
                    None => {
                        self.error(
                            span.start,
                            "`kind = \"forces\"` needs `range = [lo, hi]`, each knot's force in N"
                                .into(),
                        );
                        None
                    }
                };
                Some(InputSpec::Forces {
                    knot_interval: knot_interval?,
                    range: range?,
                })
            }
            _ => {
                let setpoint = match table.get("setpoint") {
                    Some(v) => self.components(v, "{ v = [lo, hi], omega = [lo, hi] }"),
                    None => {
                        self.error(
                            span.start,
                            "`kind = \"setpoints\"` needs `setpoint = { v = [lo, hi], omega = [lo, hi] }`".into(),
                        );
                        None
                    }
                };
                Some(InputSpec::Setpoints {
                    knot_interval: knot_interval?,
                    setpoint: setpoint?,
                })
            }
        }
    }

    /// `setpoint` or `steer`: `{ NAME = [lo, hi] or a distribution, ... }`.
    fn components(&mut self, v: &Value, example: &str) -> Option<Vec<Entry>> {
        let Some(table) = v.get_ref().as_table() else {
            self.expected(v, &format!("a table `{example}`"));
            return None;
        };
        let mut out = Vec::new();
        let mut ok = true;
        for (key, value) in table.iter() {
            let distribution = if value.get_ref().is_array() {
                self.range(value)
                    .map(|(lo, hi)| Distribution::Uniform(lo, hi))
            } else {
                self.distribution(value)
            };
            match distribution {
                Some(distribution) => out.push(Entry {
                    name: key.get_ref().to_string(),
                    distribution,
                    at: self.position(key.span().start),
                }),
                None => ok = false,
            }
        }
        ok.then_some(out)
    }
}

/// `` `a`, `b` and `c` ``.
fn list(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    match quoted.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
        _ => quoted.join(""),
    }
}
