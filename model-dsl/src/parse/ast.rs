//! The syntax tree of a model file, as written: every node keeps its span so
//! that a message points at the wheel, key or value at fault.
//!
//! Parsing checks what the grammar alone decides (block and key names, the
//! shape of each value); [`super::valid`] checks the meaning. Inside a block
//! a mistake in one entry is recorded and parsing resumes at the next `,`, so
//! several mistakes are reported at once.

use super::ctxt::Ctxt;
use super::expr::{parse_expr, skip_rest, within, ExprAst};
use super::suggest;
use crate::model::LoopKind;
use proc_macro2::{Span, TokenTree};
use syn::ext::IdentExt;
use syn::parse::ParseStream;
use syn::{Ident, Token};

/// The shape of a key's value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum ValueType {
    /// `key = EXPR`.
    Expr,
    /// `key = EXPR` or `key = [EXPR, ...]`.
    Gains,
    /// `key = true|false`.
    Bool,
    /// `key = body|wheels`.
    Loop,
}

/// One key a block or wheel kind accepts.
#[derive(Clone, Copy, Debug)]
pub(crate) struct KeySpec {
    pub name: &'static str,
    pub ty: ValueType,
    pub required: bool,
}

const fn required(name: &'static str) -> KeySpec {
    KeySpec {
        name,
        ty: ValueType::Expr,
        required: true,
    }
}

/// A key of the Cartesian placement (`x`, `y`, `yaw`): the polar keys are
/// required unless these are given, which `valid.rs` checks.
const fn optional(name: &'static str) -> KeySpec {
    KeySpec {
        name,
        ty: ValueType::Expr,
        required: false,
    }
}

const ACTUATED: KeySpec = KeySpec {
    name: "actuated",
    ty: ValueType::Bool,
    required: false,
};

const FIXED_KEYS: &[KeySpec] = &[
    required("alpha"),
    required("beta"),
    required("l"),
    optional("x"),
    optional("y"),
    optional("yaw"),
    required("radius"),
    ACTUATED,
];
const STEERED_KEYS: &[KeySpec] = &[
    required("alpha"),
    required("l"),
    optional("x"),
    optional("y"),
    required("radius"),
    ACTUATED,
];
const CASTOR_KEYS: &[KeySpec] = &[
    required("alpha"),
    required("l"),
    optional("x"),
    optional("y"),
    required("d"),
    required("radius"),
    ACTUATED,
];
const SWEDISH_KEYS: &[KeySpec] = &[
    required("alpha"),
    required("beta"),
    required("l"),
    optional("x"),
    optional("y"),
    optional("yaw"),
    required("gamma"),
    required("radius"),
    ACTUATED,
];
const SPHERICAL_KEYS: &[KeySpec] = &[
    required("alpha"),
    required("l"),
    optional("x"),
    optional("y"),
    required("radius"),
    ACTUATED,
];

pub(crate) const BODY_KEYS: &[KeySpec] = &[
    required("mass"),
    required("inertia"),
    KeySpec {
        name: "com",
        ty: ValueType::Gains,
        required: false,
    },
];
pub(crate) const FRICTION_KEYS: &[KeySpec] = &[
    required("mu_k"),
    required("mu_s"),
    required("mu_v"),
    required("c_s"),
    optional("normal"),
];
/// A wheel's entry `WHEEL { .. }` inside `friction`: any of the block's
/// keys, each overriding the block's value for that wheel.
pub(crate) const WHEEL_FRICTION_KEYS: &[KeySpec] = &[
    optional("mu_k"),
    optional("mu_s"),
    optional("mu_v"),
    optional("c_s"),
    optional("normal"),
];
pub(crate) const CONTROLLER_KEYS: &[KeySpec] = &[
    KeySpec {
        name: "loop",
        ty: ValueType::Loop,
        required: true,
    },
    KeySpec {
        name: "kp",
        ty: ValueType::Gains,
        required: true,
    },
    KeySpec {
        name: "ki",
        ty: ValueType::Gains,
        required: true,
    },
    required("force_limit"),
];

/// The blocks of a `robot { .. }`, in the order the spec lists them.
pub(crate) const BLOCKS: [&str; 5] = ["params", "wheels", "body", "friction", "controller"];

/// A wheel kind of the model language, before its keys are read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    Fixed,
    Steered,
    Castor,
    Swedish,
    Spherical,
}

impl Kind {
    pub(crate) const ALL: [Kind; 5] = [
        Kind::Fixed,
        Kind::Steered,
        Kind::Castor,
        Kind::Swedish,
        Kind::Spherical,
    ];

    pub(crate) fn keyword(self) -> &'static str {
        match self {
            Kind::Fixed => "fixed",
            Kind::Steered => "steered",
            Kind::Castor => "castor",
            Kind::Swedish => "swedish",
            Kind::Spherical => "spherical",
        }
    }

    fn from_keyword(word: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.keyword() == word)
    }

    pub(crate) fn keys(self) -> &'static [KeySpec] {
        match self {
            Kind::Fixed => FIXED_KEYS,
            Kind::Steered => STEERED_KEYS,
            Kind::Castor => CASTOR_KEYS,
            Kind::Swedish => SWEDISH_KEYS,
            Kind::Spherical => SPHERICAL_KEYS,
        }
    }

    /// Driven unless said otherwise: the standard and Swedish wheels; castor
    /// and spherical wheels are passive by default (spec, "Blocks").
    pub(crate) fn default_actuated(self) -> bool {
        matches!(self, Kind::Fixed | Kind::Steered | Kind::Swedish)
    }
}

/// A key's value as written.
#[derive(Clone, Debug)]
pub(crate) enum Value {
    Expr(ExprAst),
    Gains(Vec<ExprAst>),
    Bool(bool),
    Loop(LoopKind),
    /// Given, but it did not parse (already reported): counts as present so
    /// that no follow-on "has no `key`" error appears.
    Invalid,
}

/// `KEY = VALUE` in a block or wheel.
#[derive(Clone, Debug)]
pub(crate) struct Entry {
    pub key: &'static str,
    pub key_span: Span,
    pub value: Value,
}

/// Where a set of entries lives, for messages.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Owner<'a> {
    Wheel {
        name: &'a str,
        kind: Kind,
    },
    Block(&'static str),
    /// A wheel's entry inside `friction`.
    WheelFriction {
        wheel: &'a str,
    },
}

impl Owner<'_> {
    /// The place, as a message names it: ``wheel `left` ``, `` `friction` ``.
    pub(crate) fn place(self) -> String {
        match self {
            Owner::Wheel { name, .. } => format!("wheel `{name}`"),
            Owner::Block(block) => format!("`{block}`"),
            Owner::WheelFriction { wheel } => format!("`friction {{ {wheel} {{ .. }} }}`"),
        }
    }
}

/// The entries of one block or wheel, checked against its keys.
#[derive(Clone, Debug)]
pub(crate) struct Entries {
    pub keys: &'static [KeySpec],
    pub entries: Vec<Entry>,
    /// Keys suggested for a misspelt key: not reported again as missing.
    pub suggested: Vec<&'static str>,
}

impl Entries {
    pub(crate) fn new(keys: &'static [KeySpec]) -> Entries {
        Entries {
            keys,
            entries: Vec::new(),
            suggested: Vec::new(),
        }
    }

    fn spec(&self, key: &str) -> Option<KeySpec> {
        self.keys.iter().copied().find(|k| k.name == key)
    }

    /// Adds `key = value`, reporting an unknown or repeated key instead.
    pub(crate) fn insert(&mut self, cx: &Ctxt, owner: Owner, key: &str, span: Span, value: Value) {
        let Some(spec) = self.spec(key) else {
            self.report_unknown(cx, owner, key, span);
            return;
        };
        if self.entries.iter().any(|e| e.key == spec.name) {
            cx.error(
                span,
                format!(
                    "duplicate key `{key}` in {}; remove one of them",
                    owner.place()
                ),
            );
            return;
        }
        self.entries.push(Entry {
            key: spec.name,
            key_span: span,
            value,
        });
    }

    fn report_unknown(&mut self, cx: &Ctxt, owner: Owner, key: &str, span: Span) {
        let place = match owner {
            Owner::Wheel { kind, .. } => format!("for a `{}` wheel", kind.keyword()),
            Owner::Block(_) | Owner::WheelFriction { .. } => format!("in {}", owner.place()),
        };
        let names = self.keys.iter().map(|k| k.name);
        if let Some(close) = suggest::closest(key, names.clone()) {
            self.suggested
                .extend(self.keys.iter().map(|k| k.name).find(|k| *k == close));
        }
        cx.error(
            span,
            format!(
                "unknown key `{key}` {place}; expected one of {}{}",
                suggest::quoted_list(names.clone()),
                suggest::hint(key, names),
            ),
        );
    }

    /// The entry for `key`, if given.
    pub(crate) fn get(&self, key: &str) -> Option<&Entry> {
        self.entries.iter().find(|e| e.key == key)
    }
}

/// `NAME = EXPR` in `params`.
#[derive(Clone, Debug)]
pub(crate) struct ParamAst {
    pub name: String,
    pub span: Span,
    /// `None` when the definition did not parse (already reported).
    pub value: Option<ExprAst>,
}

/// `NAME: KIND { .. }` in `wheels`.
#[derive(Clone, Debug)]
pub(crate) struct WheelAst {
    pub name: String,
    pub span: Span,
    /// `None` for an unknown kind (already reported).
    pub kind: Option<Kind>,
    pub entries: Entries,
}

/// The `wheels` block.
#[derive(Clone, Debug)]
pub(crate) struct WheelsAst {
    pub span: Span,
    pub wheels: Vec<WheelAst>,
}

/// A `body`, `friction` or `controller` block.
#[derive(Clone, Debug)]
pub(crate) struct BlockAst {
    pub span: Span,
    pub entries: Entries,
    /// `friction`'s per-wheel entries `WHEEL { .. }`; empty for the others.
    pub overrides: Vec<OverrideAst>,
}

/// `WHEEL { KEY = EXPR, .. }` inside `friction`.
#[derive(Clone, Debug)]
pub(crate) struct OverrideAst {
    pub wheel: String,
    pub span: Span,
    pub entries: Entries,
}

/// `robot NAME { .. }`.
#[derive(Clone, Debug)]
pub(crate) struct RobotAst {
    pub name: String,
    pub name_span: Span,
    pub params: Vec<ParamAst>,
    pub wheels: Option<WheelsAst>,
    pub body: Option<BlockAst>,
    pub friction: Option<BlockAst>,
    pub controller: Option<BlockAst>,
}

/// `robot NAME { BLOCK* }`, with nothing after it.
pub(crate) fn parse_robot(input: ParseStream, cx: &Ctxt) -> syn::Result<RobotAst> {
    let keyword = input
        .call(Ident::parse_any)
        .map_err(|e| syn::Error::new(e.span(), "expected `robot NAME { .. }`"))?;
    if keyword != "robot" {
        return Err(syn::Error::new(
            keyword.span(),
            format!("expected `robot NAME {{ .. }}`, found `{keyword}`"),
        ));
    }
    if input.is_empty() {
        return Err(syn::Error::new(
            keyword.span(),
            "expected the robot's name after `robot`",
        ));
    }
    let name = input
        .call(Ident::parse_any)
        .map_err(|e| syn::Error::new(e.span(), "expected the robot's name after `robot`"))?;
    if !input.peek(syn::token::Brace) {
        let span = if input.is_empty() {
            name.span()
        } else {
            input.span()
        };
        return Err(syn::Error::new(
            span,
            format!("expected `{{` after `robot {name}`"),
        ));
    }
    let content;
    syn::braced!(content in input);
    let mut robot = RobotAst {
        name: name.to_string(),
        name_span: name.span(),
        params: Vec::new(),
        wheels: None,
        body: None,
        friction: None,
        controller: None,
    };
    within(&content, |content| parse_blocks(content, cx, &mut robot))?;
    if !input.is_empty() {
        cx.error(
            input.span(),
            format!("unexpected tokens after the closing `}}` of `robot {name}`"),
        );
        skip_rest(input);
    }
    Ok(robot)
}

/// The blocks inside `robot NAME { .. }`, in any order, each at most once.
fn parse_blocks(input: ParseStream, cx: &Ctxt, robot: &mut RobotAst) -> syn::Result<()> {
    let mut seen: Vec<&str> = Vec::new();
    while !input.is_empty() {
        let keyword = input.call(Ident::parse_any).map_err(|e| {
            syn::Error::new(
                e.span(),
                format!("expected a block: one of {}", suggest::quoted_list(BLOCKS)),
            )
        })?;
        let word = keyword.to_string();
        let span = keyword.span();
        let Some(block) = BLOCKS.into_iter().find(|b| *b == word) else {
            cx.error(
                span,
                format!(
                    "unknown block `{word}`; expected one of {}{}",
                    suggest::quoted_list(BLOCKS),
                    suggest::hint(&word, BLOCKS),
                ),
            );
            if input.peek(syn::token::Brace) {
                input.parse::<TokenTree>()?;
            }
            continue;
        };
        if !input.peek(syn::token::Brace) {
            return Err(input.error(format!("expected `{{` after `{block}`")));
        }
        let content;
        syn::braced!(content in input);
        if seen.contains(&block) {
            cx.error(
                span,
                format!("duplicate `{block}` block; merge it into the first one"),
            );
            skip_rest(&content);
            continue;
        }
        seen.push(block);
        match block {
            "params" => robot.params = parse_params(&content, cx),
            "wheels" => {
                robot.wheels = Some(WheelsAst {
                    span,
                    wheels: parse_wheels(&content, cx),
                });
            }
            "friction" => robot.friction = Some(parse_friction(&content, cx, span)),
            _ => {
                let keys = match block {
                    "body" => BODY_KEYS,
                    _ => CONTROLLER_KEYS,
                };
                let mut entries = Entries::new(keys);
                parse_entries(&content, cx, Owner::Block(block), &mut entries);
                let parsed = Some(BlockAst {
                    span,
                    entries,
                    overrides: Vec::new(),
                });
                match block {
                    "body" => robot.body = parsed,
                    _ => robot.controller = parsed,
                }
            }
        }
    }
    Ok(())
}

/// Ends one comma-separated item: expects `,` or the end of the block. A
/// mistake in the item is recorded and parsing skips to the next `,`; a
/// missing `,` after a complete item is recorded and parsing goes on as if
/// it were there, so the next entry is still read (no follow-on errors).
fn finish_item(input: ParseStream, cx: &Ctxt, after: &str, item: syn::Result<()>) {
    if item.is_ok() && !input.is_empty() && !input.peek(Token![,]) {
        cx.push(input.error(format!("expected `,` or `}}` after {after}")));
        return;
    }
    let result = item.and_then(|()| {
        if input.peek(Token![,]) {
            input.parse::<Token![,]>().map(drop)
        } else {
            Ok(())
        }
    });
    if let Err(err) = result {
        cx.push(err);
        while !input.is_empty() && !input.peek(Token![,]) {
            if input.parse::<TokenTree>().is_err() {
                break;
            }
        }
        if input.peek(Token![,]) {
            let _ = input.parse::<Token![,]>();
        }
    }
}

/// A name at the start of an entry.
fn parse_name(input: ParseStream, what: &str) -> syn::Result<Ident> {
    if input.peek(Ident::peek_any) {
        input.call(Ident::parse_any)
    } else {
        Err(input.error(format!("expected {what}")))
    }
}

fn parse_eq(input: ParseStream, name: &Ident) -> syn::Result<()> {
    if input.peek(Token![=]) && !input.peek(Token![==]) {
        input.parse::<Token![=]>().map(drop)
    } else {
        Err(input.error(format!("expected `=` after `{name}`")))
    }
}

/// `params { NAME = EXPR, ... }`.
fn parse_params(input: ParseStream, cx: &Ctxt) -> Vec<ParamAst> {
    let mut params = Vec::new();
    while !input.is_empty() {
        let mut after = String::from("a parameter");
        let item = parse_name(input, "a parameter name such as `r = 0.02`").and_then(|name| {
            after = format!("the value of `{name}`");
            let value = parse_eq(input, &name).and_then(|()| parse_expr(input));
            let (value, result) = match value {
                Ok(v) => (Some(v), Ok(())),
                Err(e) => (None, Err(e)),
            };
            params.push(ParamAst {
                name: name.to_string(),
                span: name.span(),
                value,
            });
            result
        });
        finish_item(input, cx, &after, item);
    }
    params
}

/// `wheels { NAME: KIND { KEY = VALUE, ... }, ... }`.
fn parse_wheels(input: ParseStream, cx: &Ctxt) -> Vec<WheelAst> {
    let mut wheels = Vec::new();
    while !input.is_empty() {
        let mut after = String::from("a wheel");
        let item = parse_name(input, "a wheel such as `left: fixed { .. }`").and_then(|name| {
            after = format!("wheel `{name}`");
            parse_wheel(input, cx, &name).map(|w| wheels.push(w))
        });
        finish_item(input, cx, &after, item);
    }
    wheels
}

/// `: KIND { .. }` after a wheel's name.
fn parse_wheel(input: ParseStream, cx: &Ctxt, name: &Ident) -> syn::Result<WheelAst> {
    if !input.peek(Token![:]) || input.peek(Token![::]) {
        return Err(input.error(format!(
            "expected `:` and a wheel kind after `{name}`, such as `{name}: fixed {{ .. }}`"
        )));
    }
    input.parse::<Token![:]>()?;
    let kinds = Kind::ALL.map(Kind::keyword);
    let kind_ident = parse_name(
        input,
        &format!("a wheel kind: one of {}", suggest::quoted_list(kinds)),
    )?;
    let word = kind_ident.to_string();
    let kind = Kind::from_keyword(&word);
    if kind.is_none() {
        cx.error(
            kind_ident.span(),
            format!(
                "unknown wheel kind `{word}`; expected one of {}{}",
                suggest::quoted_list(kinds),
                suggest::hint(&word, kinds),
            ),
        );
    }
    if !input.peek(syn::token::Brace) {
        return Err(input.error(format!("expected `{{` after `{name}: {word}`")));
    }
    let content;
    syn::braced!(content in input);
    let wheel_name = name.to_string();
    let mut entries = Entries::new(kind.map_or(&[], Kind::keys));
    match kind {
        Some(kind) => parse_entries(
            &content,
            cx,
            Owner::Wheel {
                name: &wheel_name,
                kind,
            },
            &mut entries,
        ),
        None => skip_rest(&content),
    }
    Ok(WheelAst {
        name: wheel_name,
        span: name.span(),
        kind,
        entries,
    })
}

/// `KEY = VALUE, ...` inside a block or wheel, each value read as its key's
/// [`ValueType`] says.
fn parse_entries(input: ParseStream, cx: &Ctxt, owner: Owner, entries: &mut Entries) {
    while !input.is_empty() {
        let mut after = String::from("a key");
        let item = parse_entry(input, cx, owner, entries, &mut after);
        finish_item(input, cx, &after, item);
    }
}

/// One `KEY = VALUE` of [`parse_entries`]; `after` becomes what a missing
/// `,` follows.
fn parse_entry(
    input: ParseStream,
    cx: &Ctxt,
    owner: Owner,
    entries: &mut Entries,
    after: &mut String,
) -> syn::Result<()> {
    let key = parse_name(input, "a key such as `key = <expr>`")?;
    *after = format!("the value of `{key}`");
    let word = key.to_string();
    let Some(spec) = entries.spec(&word) else {
        entries.report_unknown(cx, owner, &word, key.span());
        skip_value(input);
        return Ok(());
    };
    let value = parse_eq(input, &key).and_then(|()| parse_value(input, &key, spec.ty));
    let (value, result) = match value {
        Ok(v) => (v, Ok(())),
        Err(e) => (Value::Invalid, Err(e)),
    };
    entries.insert(cx, owner, &word, key.span(), value);
    result
}

/// `friction { KEY = VALUE, ..., WHEEL { KEY = VALUE, .. }, .. }`: the
/// values every wheel shares, and per-wheel entries that override some of
/// them (model-language.md, "per-wheel friction").
fn parse_friction(input: ParseStream, cx: &Ctxt, span: Span) -> BlockAst {
    let mut entries = Entries::new(FRICTION_KEYS);
    let mut overrides = Vec::new();
    while !input.is_empty() {
        let mut after = String::from("a key");
        let item = if input.peek(Ident::peek_any) && input.peek2(syn::token::Brace) {
            input.call(Ident::parse_any).and_then(|wheel| {
                after = format!("the entry of wheel `{wheel}`");
                let content;
                syn::braced!(content in input);
                let name = wheel.to_string();
                let mut wheel_entries = Entries::new(WHEEL_FRICTION_KEYS);
                let owner = Owner::WheelFriction { wheel: &name };
                parse_entries(&content, cx, owner, &mut wheel_entries);
                overrides.push(OverrideAst {
                    wheel: name,
                    span: wheel.span(),
                    entries: wheel_entries,
                });
                Ok(())
            })
        } else {
            parse_entry(
                input,
                cx,
                Owner::Block("friction"),
                &mut entries,
                &mut after,
            )
        };
        finish_item(input, cx, &after, item);
    }
    BlockAst {
        span,
        entries,
        overrides,
    }
}

/// Skips an unknown key's `= VALUE`, up to the next `,`.
fn skip_value(input: ParseStream) {
    while !input.is_empty() && !input.peek(Token![,]) {
        if input.parse::<TokenTree>().is_err() {
            break;
        }
    }
}

fn parse_value(input: ParseStream, key: &Ident, ty: ValueType) -> syn::Result<Value> {
    match ty {
        ValueType::Expr => parse_expr(input).map(Value::Expr),
        ValueType::Gains => {
            if !input.peek(syn::token::Bracket) {
                return parse_expr(input).map(|e| Value::Gains(vec![e]));
            }
            let span = input.span();
            let content;
            syn::bracketed!(content in input);
            let gains = within(&content, |content| {
                let mut gains = Vec::new();
                while !content.is_empty() {
                    gains.push(parse_expr(content)?);
                    if content.is_empty() {
                        break;
                    }
                    if !content.peek(Token![,]) {
                        return Err(content.error("expected `,` or `]` after a gain"));
                    }
                    content.parse::<Token![,]>()?;
                }
                Ok(gains)
            })?;
            if gains.is_empty() {
                return Err(syn::Error::new(
                    span,
                    format!("`{key} = []` has no gains; write one value or one per channel"),
                ));
            }
            Ok(Value::Gains(gains))
        }
        ValueType::Bool => {
            let word = parse_name(input, &format!("`true` or `false` after `{key} =`"))?;
            match word.to_string().as_str() {
                "true" => Ok(Value::Bool(true)),
                "false" => Ok(Value::Bool(false)),
                other => Err(syn::Error::new(
                    word.span(),
                    format!("`{key}` takes `true` or `false`, found `{other}`"),
                )),
            }
        }
        ValueType::Loop => {
            let word = parse_name(input, &format!("`body` or `wheels` after `{key} =`"))?;
            match word.to_string().as_str() {
                "body" => Ok(Value::Loop(LoopKind::Body)),
                "wheels" => Ok(Value::Loop(LoopKind::Wheels)),
                other => Err(syn::Error::new(
                    word.span(),
                    format!("`{key}` takes `body` or `wheels`, found `{other}`"),
                )),
            }
        }
    }
}
