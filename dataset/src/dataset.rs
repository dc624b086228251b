//! A spec opened against its model: every name checked, the columns known.

use crate::spec::{Entry, InputSpec, Position, Spec};
use crate::Error;
use chassis_runtime::{columns, names, quoted, Column};
use model_dsl::runtime::{Prepared, Runtime};
use model_dsl::Model;
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// A checked spec and its model, ready to generate from any thread: it
/// holds the model's text, and each thread derives the model from it once.
#[derive(Clone, Debug)]
pub struct Dataset {
    pub spec: Spec,
    /// The spec file as given.
    pub spec_path: PathBuf,
    /// The model file, resolved against the spec's folder.
    pub model_path: PathBuf,
    pub model_source: String,
    /// The robot's name in the model file.
    pub model_name: String,
    /// The SHA-256 of the model file's bytes, in hex.
    pub model_sha256: String,
    /// The actuated wheels, in the model's order.
    pub wheels: Vec<String>,
    /// The columns of the samples files after `trajectory`: `chassis
    /// simulate`'s CSV columns for this model and input kind.
    pub sample_columns: Vec<Column>,
    /// Tells this opening apart from every other in the process, so a
    /// thread's derived model is never one of another dataset.
    id: u64,
}

static OPENED: AtomicU64 = AtomicU64::new(0);

impl Dataset {
    /// Reads the spec at `spec_path` and its model, and checks every name of
    /// the spec against the model; errors name the spec's line and column.
    pub fn open(spec_path: &Path) -> Result<Dataset, Error> {
        let spec = Spec::read(spec_path)?;
        let origin = spec_path.display().to_string();
        let model_path = spec.model_path(spec_path);
        let bytes = std::fs::read(&model_path).map_err(|e| {
            Error::new(format!(
                "{origin}: error: cannot read the model `{}` (`model = \"{}\"`, relative to the spec's folder): {e}",
                model_path.display(),
                spec.model
            ))
        })?;
        let model_source = String::from_utf8(bytes.clone()).map_err(|_| {
            Error::new(format!(
                "error: the model `{}` is not UTF-8 text",
                model_path.display()
            ))
        })?;
        let rendered = model_path.display().to_string();
        let model = model_dsl::parse_str(&model_source).map_err(|e| e.render(&rendered))?;
        let prepared = Prepared::new(&model).map_err(|e| e.render(&rendered))?;
        let nominal = prepared.runtime(&BTreeMap::new()).map_err(|e| {
            Error::new(format!(
                "{}\n(the model's own values break its checks)",
                e.render(&rendered)
            ))
        })?;
        check_names(&spec, &origin, &model, &prepared, &nominal)?;
        let closed = matches!(spec.input, Some(InputSpec::Setpoints { .. }));
        Ok(Dataset {
            model_name: model.name.clone(),
            model_sha256: hex(&Sha256::digest(&bytes)),
            wheels: nominal.wheels().to_vec(),
            sample_columns: columns::columns(&nominal, closed),
            spec,
            spec_path: spec_path.to_path_buf(),
            model_path,
            model_source,
            id: OPENED.fetch_add(1, Ordering::Relaxed),
        })
    }

    /// This opening's identity in the process.
    pub(crate) fn id(&self) -> u64 {
        self.id
    }

    /// The names of the input's knot-value columns: `F_<wheel>` for forces,
    /// `setpoint_<name>` for setpoints; then `beta_<wheel>` per wheel of
    /// `steer`, `delta_<wheel>` per wheel of `delta`.
    pub fn knot_columns(&self) -> Vec<String> {
        let mut columns: Vec<String> = match &self.spec.input {
            None => return Vec::new(),
            Some(InputSpec::Forces { .. }) => {
                self.wheels.iter().map(|w| format!("F_{w}")).collect()
            }
            Some(InputSpec::Setpoints { setpoint, .. }) => setpoint
                .iter()
                .map(|e| format!("setpoint_{}", e.name))
                .collect(),
        };
        columns.extend(self.spec.steer.iter().map(|e| format!("beta_{}", e.name)));
        columns.extend(self.spec.delta.iter().map(|e| names::delta_name(&e.name)));
        columns
    }

    /// The unit of a sampled value of the trajectories table, where the
    /// name tells it (a parameter's unit is the model's business).
    pub fn value_unit(&self, name: &str) -> Option<&'static str> {
        // A wheel's own friction value has the unit of the block's.
        let shared = match name.split('.').collect::<Vec<_>>()[..] {
            ["friction", _wheel, key] => format!("friction.{key}"),
            _ => name.to_string(),
        };
        let unit = match shared.as_str() {
            "x" | "y" => "m",
            "phi" => "rad",
            _ if name.starts_with("beta_") || name.starts_with("delta_") => "rad",
            "v" | "v_y" => "m/s",
            "omega" => "rad/s",
            "body.mass" => "kg",
            "body.inertia" => "kg m^2",
            "friction.mu_k" | "friction.mu_s" => "1",
            "friction.mu_v" => "N s/m",
            "friction.c_s" => "s/m",
            "friction.normal" | "controller.force_limit" => "N",
            _ if name.starts_with("v_") => "m/s",
            _ => return None,
        };
        Some(unit)
    }

    /// The unit of a setpoint component: a mobility velocity's, or a rim
    /// speed's for `loop = wheels`.
    pub fn setpoint_unit(&self, name: &str) -> &'static str {
        match name {
            "omega" => "rad/s",
            _ => "m/s",
        }
    }
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// Every name of the spec is one the model has.
fn check_names(
    spec: &Spec,
    origin: &str,
    model: &Model,
    prepared: &Prepared,
    nominal: &Runtime,
) -> Result<(), Error> {
    let mut errors: Vec<(Position, String)> = Vec::new();
    let values = prepared.value_names();
    for e in &spec.params {
        if !values.contains(&e.name) {
            errors.push((
                e.at,
                format!(
                    "`{}` is not a value of model `{}`; its values are {}",
                    e.name,
                    model.name,
                    quoted(&values)
                ),
            ));
        }
    }
    let initial = names::initial_names(nominal);
    unknown(&spec.initial, &initial, "an initial value", &mut errors);
    let rims = |e: &&Entry| e.name.starts_with("v_") && nominal.eta().iter().all(|n| *n != e.name);
    let etas = |e: &&Entry| nominal.eta().contains(&e.name);
    if let (Some(rim), Some(_)) = (
        spec.initial.iter().find(rims),
        spec.initial.iter().find(etas),
    ) {
        errors.push((
            rim.at,
            format!(
                "`{}`: give the initial velocities either as mobility velocities ({}) or as rim speeds, not both",
                rim.name,
                quoted(nominal.eta())
            ),
        ));
    }
    if let Some(InputSpec::Setpoints { setpoint, .. }) = &spec.input {
        match names::setpoint_names(nominal) {
            Ok(names) => unknown(setpoint, &names, "a setpoint component", &mut errors),
            Err(_) => errors.push((
                setpoint.first().map_or(Position { line: 1, column: 1 }, |e| e.at),
                format!(
                    "`kind = \"setpoints\"` needs the model's internal loop, but `{}` has no `controller` block; use `kind = \"forces\"`",
                    model.name
                ),
            )),
        }
    }
    let steered = names::steered_wheels(nominal);
    for (key, entries) in [("steer", &spec.steer), ("delta", &spec.delta)] {
        match entries.first() {
            Some(e) if steered.is_empty() => errors.push((
                e.at,
                format!(
                    "`{}`: model `{}` has no independent steered wheel to steer; remove `{key}`",
                    e.name, model.name
                ),
            )),
            _ => unknown(
                entries,
                &steered,
                "an independent steered wheel",
                &mut errors,
            ),
        }
    }
    for e in spec
        .delta
        .iter()
        .filter(|e| spec.steer.iter().any(|s| s.name == e.name))
    {
        errors.push((
            e.at,
            format!(
                "`{}` is steered both in `steer` and in `delta`; give its angles in one of the two",
                e.name
            ),
        ));
    }
    for e in &spec.initial {
        let Some(wheel) = e.name.strip_prefix("delta_") else {
            continue;
        };
        if spec
            .initial
            .iter()
            .any(|b| b.name == format!("beta_{wheel}"))
        {
            errors.push((
                e.at,
                format!(
                    "`{}`: wheel `{wheel}`'s initial angle is given both as `beta_{wheel}` and from straight ahead; give one of the two",
                    e.name
                ),
            ));
        }
    }
    if errors.is_empty() {
        return Ok(());
    }
    errors.sort_by_key(|(p, _)| (p.line, p.column));
    Err(Error::new(
        errors
            .iter()
            .map(|(p, m)| format!("{origin}:{}:{}: error: {m}", p.line, p.column))
            .collect::<Vec<_>>()
            .join("\n"),
    ))
}

fn unknown(entries: &[Entry], known: &[String], what: &str, errors: &mut Vec<(Position, String)>) {
    for e in entries {
        if !known.contains(&e.name) {
            errors.push((
                e.at,
                format!(
                    "`{}` is not {what} of this robot; expected one of {}",
                    e.name,
                    quoted(known)
                ),
            ));
        }
    }
}
