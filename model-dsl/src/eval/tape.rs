//! A flat instruction tape over a register file: the derived equations of a
//! model, compiled once and then evaluated every simulation step without a
//! tree walk and without allocating.
//!
//! Compilation hash-conses the expression DAG (structurally equal subtrees,
//! such as `sin(phi)` built twice, become one instruction), folds constant
//! subtrees to `f64`, and lowers the operations the simulator pays for most:
//! `x^n` becomes repeated squaring, `x / c` a multiplication by `1/c`.

use crate::expr::{rational_to_f64, EvalError, Expr, ExprKind, Func, Func2};
use std::collections::{BTreeMap, HashMap};

/// A register index into the scratch file.
type Reg = u32;

/// One instruction; it writes the register that follows every earlier one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Instr {
    Add(Reg, Reg),
    Sub(Reg, Reg),
    Mul(Reg, Reg),
    Div(Reg, Reg),
    Neg(Reg),
    Func(Func, Reg),
    Func2(Func2, Reg, Reg),
}

/// A value during compilation: known at compile time, or held in a register.
#[derive(Clone, Copy, Debug)]
enum Value {
    Const(f64),
    Reg(Reg),
}

/// How many instructions of each kind a tape runs per evaluation: the cost
/// of one step, after sharing and folding.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCounts {
    /// Additions and subtractions.
    pub add: usize,
    pub mul: usize,
    pub div: usize,
    pub neg: usize,
    pub sin: usize,
    pub cos: usize,
    pub tan: usize,
    pub sqrt: usize,
    pub exp: usize,
    pub abs: usize,
    pub atan: usize,
    pub asin: usize,
    pub acos: usize,
    pub atan2: usize,
    pub hypot: usize,
}

impl OpCounts {
    /// Every instruction, of any kind.
    pub fn total(&self) -> usize {
        self.add
            + self.mul
            + self.div
            + self.neg
            + self.sin
            + self.cos
            + self.tan
            + self.sqrt
            + self.exp
            + self.abs
            + self.atan
            + self.asin
            + self.acos
            + self.atan2
            + self.hypot
    }

    /// Counts one call of `f`.
    pub fn count_func(&mut self, f: Func) {
        match f {
            Func::Sin => self.sin += 1,
            Func::Cos => self.cos += 1,
            Func::Tan => self.tan += 1,
            Func::Sqrt => self.sqrt += 1,
            Func::Exp => self.exp += 1,
            Func::Abs => self.abs += 1,
            Func::Atan => self.atan += 1,
            Func::Asin => self.asin += 1,
            Func::Acos => self.acos += 1,
        }
    }

    /// Counts one call of the two-argument `f`.
    pub fn count_func2(&mut self, f: Func2) {
        match f {
            Func2::Atan2 => self.atan2 += 1,
            Func2::Hypot => self.hypot += 1,
        }
    }
}

impl std::ops::AddAssign for OpCounts {
    fn add_assign(&mut self, o: OpCounts) {
        self.add += o.add;
        self.mul += o.mul;
        self.div += o.div;
        self.neg += o.neg;
        self.sin += o.sin;
        self.cos += o.cos;
        self.tan += o.tan;
        self.sqrt += o.sqrt;
        self.exp += o.exp;
        self.abs += o.abs;
        self.atan += o.atan;
        self.asin += o.asin;
        self.acos += o.acos;
        self.atan2 += o.atan2;
        self.hypot += o.hypot;
    }
}

/// `3 add, 4 mul, 0 div, 1 neg, 1 sin, 1 cos` (transcendentals only when used).
impl std::fmt::Display for OpCounts {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} add, {} mul, {} div, {} neg",
            self.add, self.mul, self.div, self.neg
        )?;
        for (n, name) in [
            (self.sin, "sin"),
            (self.cos, "cos"),
            (self.tan, "tan"),
            (self.sqrt, "sqrt"),
            (self.exp, "exp"),
            (self.abs, "abs"),
            (self.atan, "atan"),
            (self.asin, "asin"),
            (self.acos, "acos"),
            (self.atan2, "atan2"),
            (self.hypot, "hypot"),
        ] {
            if n > 0 {
                write!(f, ", {n} {name}")?;
            }
        }
        Ok(())
    }
}

/// Compiled outputs over an ordered list of inputs.
///
/// The register file is laid out as `[inputs | constants | instruction
/// results]`; instruction `i` writes register `inputs + constants + i`.
#[derive(Clone, Debug)]
pub struct Tape {
    inputs: usize,
    constants: Vec<f64>,
    instrs: Vec<Instr>,
    outputs: Vec<Value>,
}

impl Tape {
    /// Compiles `outputs` over the symbols `inputs` (in that order, the order
    /// of the slice given to [`Tape::eval`]). A symbol not among the inputs
    /// is [`EvalError::Unbound`].
    pub fn compile(outputs: &[Expr], inputs: &[String]) -> Result<Tape, EvalError> {
        Tape::compile_with_constants(outputs, inputs, &BTreeMap::new())
    }

    /// Like [`Tape::compile`], with the symbols in `constants` replaced by
    /// their values at compile time (model parameters, say), so that
    /// everything depending only on them is folded away. An input shadows a
    /// constant of the same name.
    pub fn compile_with_constants(
        outputs: &[Expr],
        inputs: &[String],
        constants: &BTreeMap<String, f64>,
    ) -> Result<Tape, EvalError> {
        let mut builder = Builder::new(inputs, constants);
        let outputs = outputs
            .iter()
            .map(|e| builder.lower(e))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(builder.finish(outputs))
    }

    /// The number of inputs [`Tape::eval`] expects.
    pub fn input_count(&self) -> usize {
        self.inputs
    }

    /// The outputs when none depends on the inputs: what every evaluation
    /// gives, read once instead.
    pub fn constant(&self) -> Option<Vec<f64>> {
        self.outputs
            .iter()
            .map(|v| match *v {
                Value::Const(c) => Some(c),
                Value::Reg(_) => None,
            })
            .collect()
    }

    /// The number of outputs [`Tape::eval`] writes.
    pub fn output_count(&self) -> usize {
        self.outputs.len()
    }

    /// Evaluates every output at `inputs` into `out`, using `scratch` as the
    /// register file; `scratch` only grows on the first call, so a simulator
    /// that keeps it between steps allocates nothing.
    ///
    /// # Panics
    ///
    /// If `inputs` or `out` do not have the lengths the tape was compiled
    /// for (a programming error, not a property of the model).
    pub fn eval(&self, inputs: &[f64], scratch: &mut Vec<f64>, out: &mut [f64]) {
        assert_eq!(inputs.len(), self.inputs, "tape input count");
        assert_eq!(out.len(), self.outputs.len(), "tape output count");
        let base = self.inputs + self.constants.len();
        scratch.resize(base + self.instrs.len(), 0.0);
        scratch[..self.inputs].copy_from_slice(inputs);
        scratch[self.inputs..base].copy_from_slice(&self.constants);
        for (i, instr) in self.instrs.iter().enumerate() {
            let r = |reg: Reg| scratch[reg as usize];
            let v = match *instr {
                Instr::Add(a, b) => r(a) + r(b),
                Instr::Sub(a, b) => r(a) - r(b),
                Instr::Mul(a, b) => r(a) * r(b),
                Instr::Div(a, b) => r(a) / r(b),
                Instr::Neg(a) => -r(a),
                Instr::Func(f, a) => f.apply(r(a)),
                Instr::Func2(f, a, b) => f.apply(r(a), r(b)),
            };
            scratch[base + i] = v;
        }
        for (o, value) in out.iter_mut().zip(&self.outputs) {
            *o = match *value {
                Value::Const(c) => c,
                Value::Reg(reg) => scratch[reg as usize],
            };
        }
    }

    /// Evaluates into a fresh vector (allocates; for tests and one-off uses).
    pub fn eval_vec(&self, inputs: &[f64]) -> Vec<f64> {
        let mut scratch = Vec::new();
        let mut out = vec![0.0; self.outputs.len()];
        self.eval(inputs, &mut scratch, &mut out);
        out
    }

    /// The instructions one evaluation runs, by kind.
    pub fn op_counts(&self) -> OpCounts {
        let mut c = OpCounts::default();
        for instr in &self.instrs {
            match instr {
                Instr::Add(..) | Instr::Sub(..) => c.add += 1,
                Instr::Mul(..) => c.mul += 1,
                Instr::Div(..) => c.div += 1,
                Instr::Neg(_) => c.neg += 1,
                Instr::Func(f, _) => c.count_func(*f),
                Instr::Func2(f, ..) => c.count_func2(*f),
            }
        }
        c
    }
}

/// The compiler's state: the instructions so far and the tables that share
/// them.
struct Builder<'a> {
    inputs: &'a [String],
    bound: &'a BTreeMap<String, f64>,
    /// Constants that some instruction reads, by bit pattern.
    constants: Vec<f64>,
    constant_index: HashMap<u64, usize>,
    instrs: Vec<Instr>,
    /// Structural sharing: an instruction already emitted is reused.
    emitted: HashMap<Instr, usize>,
    /// Pointer sharing: a node of the input DAG is lowered once, so trees
    /// that share subtrees by `Rc` do not blow up exponentially.
    lowered: HashMap<*const ExprKind, Value>,
}

/// Constant registers are numbered after the inputs, instruction results
/// after the constants; until the constant count is final, a register is
/// recorded with a tag and renumbered in [`Builder::finish`].
const CONST_TAG: Reg = 1 << 30;
const INSTR_TAG: Reg = 1 << 31;

impl<'a> Builder<'a> {
    fn new(inputs: &'a [String], bound: &'a BTreeMap<String, f64>) -> Builder<'a> {
        Builder {
            inputs,
            bound,
            constants: Vec::new(),
            constant_index: HashMap::new(),
            instrs: Vec::new(),
            emitted: HashMap::new(),
            lowered: HashMap::new(),
        }
    }

    /// Lowers one expression, children before parents, with an explicit
    /// stack so that deep trees cannot overflow the call stack.
    fn lower(&mut self, root: &Expr) -> Result<Value, EvalError> {
        let mut stack: Vec<(&Expr, bool)> = vec![(root, false)];
        while let Some((e, children_done)) = stack.pop() {
            let key = e.kind() as *const ExprKind;
            if self.lowered.contains_key(&key) {
                continue;
            }
            let children = children_of(e);
            if !children_done && !children.is_empty() {
                stack.push((e, true));
                stack.extend(children.into_iter().map(|c| (c, false)));
                continue;
            }
            let value = self.node(e)?;
            self.lowered.insert(key, value);
        }
        Ok(self.lowered[&(root.kind() as *const ExprKind)])
    }

    /// The value of a node whose children are lowered already.
    fn node(&mut self, e: &Expr) -> Result<Value, EvalError> {
        let child = |c: &Expr| self.lowered[&(c.kind() as *const ExprKind)];
        Ok(match e.kind() {
            ExprKind::Num(r) => Value::Const(rational_to_f64(r)),
            ExprKind::Pi => Value::Const(std::f64::consts::PI),
            ExprKind::Sym(s) => match self.inputs.iter().position(|i| i == s) {
                Some(i) => Value::Reg(i as Reg),
                None => match self.bound.get(s) {
                    Some(&v) => Value::Const(v),
                    None => return Err(EvalError::Unbound(s.clone())),
                },
            },
            ExprKind::Neg(a) => {
                let a = child(a);
                self.neg(a)
            }
            ExprKind::Add(a, b) => {
                let (a, b) = (child(a), child(b));
                self.add(a, b)
            }
            ExprKind::Sub(a, b) => {
                let (a, b) = (child(a), child(b));
                self.sub(a, b)
            }
            ExprKind::Mul(a, b) => {
                let (a, b) = (child(a), child(b));
                self.mul(a, b)
            }
            ExprKind::Div(a, b) => {
                let (a, b) = (child(a), child(b));
                self.div(a, b)
            }
            ExprKind::Pow(a, n) => {
                let a = child(a);
                self.pow(a, *n)
            }
            ExprKind::Func(f, a) => match child(a) {
                Value::Const(c) => Value::Const(f.apply(c)),
                Value::Reg(r) => self.emit(Instr::Func(*f, r)),
            },
            ExprKind::Func2(f, a, b) => match (child(a), child(b)) {
                (Value::Const(x), Value::Const(y)) => Value::Const(f.apply(x, y)),
                (a, b) => {
                    let (a, b) = (self.reg(a), self.reg(b));
                    self.emit(Instr::Func2(*f, a, b))
                }
            },
        })
    }

    fn neg(&mut self, a: Value) -> Value {
        match a {
            Value::Const(c) => Value::Const(-c),
            Value::Reg(r) => match self.instr_at(r) {
                Some(Instr::Neg(inner)) => Value::Reg(inner),
                // `-(a - b)` is `b - a`: no negation left to run.
                Some(Instr::Sub(a, b)) => self.emit(Instr::Sub(b, a)),
                _ => self.emit(Instr::Neg(r)),
            },
        }
    }

    fn add(&mut self, a: Value, b: Value) -> Value {
        match (a, b) {
            (Value::Const(x), Value::Const(y)) => Value::Const(x + y),
            (Value::Const(0.0), other) | (other, Value::Const(0.0)) => other,
            _ => {
                let (a, b) = (self.reg(a), self.reg(b));
                self.emit(Instr::Add(a.min(b), a.max(b)))
            }
        }
    }

    fn sub(&mut self, a: Value, b: Value) -> Value {
        match (a, b) {
            (Value::Const(x), Value::Const(y)) => Value::Const(x - y),
            (other, Value::Const(0.0)) => other,
            (Value::Const(0.0), other) => self.neg(other),
            _ => {
                let (a, b) = (self.reg(a), self.reg(b));
                self.emit(Instr::Sub(a, b))
            }
        }
    }

    fn mul(&mut self, a: Value, b: Value) -> Value {
        match (a, b) {
            (Value::Const(x), Value::Const(y)) => Value::Const(x * y),
            (Value::Const(1.0), other) | (other, Value::Const(1.0)) => other,
            (Value::Const(-1.0), other) | (other, Value::Const(-1.0)) => self.neg(other),
            // `c * -x` is `(-c) * x`: the sign moves into the constant.
            (Value::Const(c), Value::Reg(r)) | (Value::Reg(r), Value::Const(c)) => {
                match self.instr_at(r) {
                    Some(Instr::Neg(inner)) => self.mul(Value::Const(-c), Value::Reg(inner)),
                    _ => {
                        let k = self.reg(Value::Const(c));
                        self.emit(Instr::Mul(k.min(r), k.max(r)))
                    }
                }
            }
            _ => {
                let (a, b) = (self.reg(a), self.reg(b));
                self.emit(Instr::Mul(a.min(b), a.max(b)))
            }
        }
    }

    fn div(&mut self, a: Value, b: Value) -> Value {
        match (a, b) {
            (Value::Const(x), Value::Const(y)) => Value::Const(x / y),
            (other, Value::Const(c)) => self.mul(other, Value::Const(1.0 / c)),
            _ => {
                let (a, b) = (self.reg(a), self.reg(b));
                self.emit(Instr::Div(a, b))
            }
        }
    }

    /// `a^n` by repeated squaring (`x^2` is one multiply); a negative power
    /// is one division of `1` by the positive one.
    fn pow(&mut self, a: Value, n: i32) -> Value {
        if let Value::Const(c) = a {
            return Value::Const(c.powi(n));
        }
        let mut result = Value::Const(1.0);
        let mut square = a;
        let mut k = n.unsigned_abs();
        while k > 0 {
            if k & 1 == 1 {
                result = self.mul(result, square);
            }
            k >>= 1;
            if k > 0 {
                square = self.mul(square, square);
            }
        }
        if n < 0 {
            self.div(Value::Const(1.0), result)
        } else {
            result
        }
    }

    /// The register of a value, giving a constant a register of its own.
    fn reg(&mut self, v: Value) -> Reg {
        match v {
            Value::Reg(r) => r,
            Value::Const(c) => {
                let next = self.constants.len();
                let i = *self.constant_index.entry(c.to_bits()).or_insert(next);
                if i == next {
                    self.constants.push(c);
                }
                CONST_TAG | i as Reg
            }
        }
    }

    /// The instruction that writes register `r`, if an instruction does.
    fn instr_at(&self, r: Reg) -> Option<Instr> {
        (r & INSTR_TAG != 0).then(|| self.instrs[(r & !INSTR_TAG) as usize])
    }

    /// Appends `instr` unless the same instruction exists already.
    fn emit(&mut self, instr: Instr) -> Value {
        let next = self.instrs.len();
        let i = *self.emitted.entry(instr).or_insert(next);
        if i == next {
            self.instrs.push(instr);
        }
        Value::Reg(INSTR_TAG | i as Reg)
    }

    /// Drops the instructions and constants no output needs (a peephole
    /// rewrite can leave the instruction it looked through unused), then
    /// renumbers the tagged registers into the final layout.
    fn finish(self, outputs: Vec<Value>) -> Tape {
        let mut live_instrs = vec![false; self.instrs.len()];
        let mut live_consts = vec![false; self.constants.len()];
        let mut mark = |r: Reg, live_instrs: &mut Vec<bool>| {
            if r & INSTR_TAG != 0 {
                live_instrs[(r & !INSTR_TAG) as usize] = true;
            } else if r & CONST_TAG != 0 {
                live_consts[(r & !CONST_TAG) as usize] = true;
            }
        };
        for v in &outputs {
            if let Value::Reg(r) = *v {
                mark(r, &mut live_instrs);
            }
        }
        // Operands are always earlier instructions, so one backward pass
        // finds everything live.
        for i in (0..self.instrs.len()).rev() {
            if live_instrs[i] {
                let (a, b) = self.instrs[i].operands();
                mark(a, &mut live_instrs);
                if let Some(b) = b {
                    mark(b, &mut live_instrs);
                }
            }
        }
        let renumber = |live: &[bool]| {
            let mut next = 0;
            live.iter()
                .map(|&l| {
                    let i = next;
                    next += usize::from(l);
                    i as Reg
                })
                .collect::<Vec<Reg>>()
        };
        let (instr_index, const_index) = (renumber(&live_instrs), renumber(&live_consts));
        let constants: Vec<f64> = self
            .constants
            .iter()
            .zip(&live_consts)
            .filter_map(|(&c, &l)| l.then_some(c))
            .collect();
        let inputs = self.inputs.len() as Reg;
        let base = inputs + constants.len() as Reg;
        let place = |r: Reg| {
            if r & INSTR_TAG != 0 {
                base + instr_index[(r & !INSTR_TAG) as usize]
            } else if r & CONST_TAG != 0 {
                inputs + const_index[(r & !CONST_TAG) as usize]
            } else {
                r
            }
        };
        let instrs = self
            .instrs
            .iter()
            .zip(&live_instrs)
            .filter(|(_, &l)| l)
            .map(|(instr, _)| instr.map_operands(place))
            .collect();
        let outputs = outputs
            .into_iter()
            .map(|v| match v {
                Value::Reg(r) => Value::Reg(place(r)),
                c => c,
            })
            .collect();
        Tape {
            inputs: self.inputs.len(),
            constants,
            instrs,
            outputs,
        }
    }
}

impl Instr {
    /// The registers the instruction reads.
    fn operands(&self) -> (Reg, Option<Reg>) {
        match *self {
            Instr::Add(a, b)
            | Instr::Sub(a, b)
            | Instr::Mul(a, b)
            | Instr::Div(a, b)
            | Instr::Func2(_, a, b) => (a, Some(b)),
            Instr::Neg(a) | Instr::Func(_, a) => (a, None),
        }
    }

    /// The same instruction reading the registers `f` gives.
    fn map_operands(&self, f: impl Fn(Reg) -> Reg) -> Instr {
        match *self {
            Instr::Add(a, b) => Instr::Add(f(a), f(b)),
            Instr::Sub(a, b) => Instr::Sub(f(a), f(b)),
            Instr::Mul(a, b) => Instr::Mul(f(a), f(b)),
            Instr::Div(a, b) => Instr::Div(f(a), f(b)),
            Instr::Neg(a) => Instr::Neg(f(a)),
            Instr::Func(g, a) => Instr::Func(g, f(a)),
            Instr::Func2(g, a, b) => Instr::Func2(g, f(a), f(b)),
        }
    }
}

/// The operands of a node.
fn children_of(e: &Expr) -> Vec<&Expr> {
    match e.kind() {
        ExprKind::Num(_) | ExprKind::Pi | ExprKind::Sym(_) => Vec::new(),
        ExprKind::Neg(a) | ExprKind::Pow(a, _) | ExprKind::Func(_, a) => vec![a],
        ExprKind::Add(a, b)
        | ExprKind::Sub(a, b)
        | ExprKind::Mul(a, b)
        | ExprKind::Div(a, b)
        | ExprKind::Func2(_, a, b) => vec![a, b],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn structurally_equal_subtrees_are_evaluated_once() {
        let (phi, x, y) = (Expr::sym("phi"), Expr::sym("x"), Expr::sym("y"));
        // Two separately built `sin(phi)` nodes, not one shared pointer.
        let e = phi.sin() * x + phi.sin() * y;
        let tape = Tape::compile(&[e], &names(&["phi", "x", "y"])).unwrap();
        let counts = tape.op_counts();
        assert_eq!(counts.sin, 1);
        assert_eq!(counts.mul, 2);
        assert_eq!(counts.add, 1);
        assert_eq!(counts.total(), 4);
        let v = tape.eval_vec(&[0.3, 2.0, -1.0])[0];
        assert!((v - 0.3f64.sin()).abs() < 1e-15);
    }

    #[test]
    fn shares_across_outputs_and_commuted_operands() {
        let (a, b) = (Expr::sym("a"), Expr::sym("b"));
        let tape = Tape::compile(&[&a * &b, &b * &a], &names(&["a", "b"])).unwrap();
        assert_eq!(tape.op_counts().mul, 1);
        assert_eq!(tape.eval_vec(&[3.0, 4.0]), vec![12.0, 12.0]);
    }

    #[test]
    fn constant_subtrees_fold_and_division_by_a_constant_multiplies() {
        let x = Expr::sym("x");
        // (cos(pi/3) * 4 + 1) * x / 3 : the whole constant factor folds.
        let c = (Expr::pi() / Expr::int(3)).cos() * Expr::int(4) + Expr::one();
        let tape = Tape::compile(&[c * x.clone() / Expr::int(3)], &names(&["x"])).unwrap();
        let counts = tape.op_counts();
        assert_eq!(counts.cos, 0);
        assert_eq!(counts.div, 0);
        assert_eq!(counts.mul, 2);
        assert!((tape.eval_vec(&[1.5])[0] - 1.5).abs() < 1e-15);
    }

    #[test]
    fn powers_lower_to_multiplies() {
        let x = Expr::sym("x");
        let tape = Tape::compile(&[x.pow(2), x.pow(5), x.pow(-2)], &names(&["x"])).unwrap();
        let counts = tape.op_counts();
        // x*x, x^2*x^2, x^4*x, 1/(x^2): the square is shared.
        assert_eq!(counts.mul, 3);
        assert_eq!(counts.div, 1);
        assert_eq!(tape.eval_vec(&[2.0]), vec![4.0, 32.0, 0.25]);
    }

    #[test]
    fn signs_move_into_subtractions_and_constants() {
        let (a, b) = (Expr::sym("a"), Expr::sym("b"));
        let tape = Tape::compile(
            &[-(&a - &b), -a.clone() * Expr::int(3)],
            &names(&["a", "b"]),
        )
        .unwrap();
        let counts = tape.op_counts();
        assert_eq!((counts.add, counts.mul, counts.neg), (1, 1, 0));
        assert_eq!(tape.eval_vec(&[2.0, 5.0]), vec![3.0, -6.0]);
    }

    #[test]
    fn bound_constants_fold() {
        let (m, v) = (Expr::sym("m"), Expr::sym("v"));
        let constants = BTreeMap::from([("m".to_string(), 0.5)]);
        let e = &m * &m * v;
        let tape = Tape::compile_with_constants(&[e], &names(&["v"]), &constants).unwrap();
        assert_eq!(tape.op_counts().mul, 1);
        assert_eq!(tape.eval_vec(&[2.0]), vec![0.5]);
    }

    #[test]
    fn unknown_symbols_are_unbound() {
        let e = Expr::sym("x") + Expr::sym("q");
        let err = Tape::compile(&[e], &names(&["x"])).unwrap_err();
        assert_eq!(err, EvalError::Unbound("q".to_string()));
        assert_eq!(err.to_string(), "`q` has no value");
    }

    #[test]
    fn scratch_is_reused_without_growing() {
        let x = Expr::sym("x");
        let tape = Tape::compile(&[x.sin() + x.cos()], &names(&["x"])).unwrap();
        let mut scratch = Vec::new();
        let mut out = [0.0];
        tape.eval(&[0.1], &mut scratch, &mut out);
        let (len, cap) = (scratch.len(), scratch.capacity());
        tape.eval(&[0.2], &mut scratch, &mut out);
        assert_eq!((scratch.len(), scratch.capacity()), (len, cap));
        assert!((out[0] - (0.2f64.sin() + 0.2f64.cos())).abs() < 1e-15);
    }
}
