//! The two tables as Arrow record batches and Parquet files: the samples
//! (one row per output sample) and the trajectories (one row per
//! trajectory), with typed columns and each column's unit in its field
//! metadata (`unit`), as `dataset.json` lists them.

use crate::dataset::Dataset;
use crate::draw::Draw;
use crate::Error;
use arrow_array::builder::{Float64Builder, ListBuilder};
use arrow_array::{ArrayRef, BooleanArray, Float64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{DataType, Field, Schema, SchemaRef};
use chassis_runtime::file::AtomicFile;
use chassis_runtime::{Column, Quantity};
use model_dsl::sim::Sample;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::arrow::ArrowWriter;
use parquet::basic::{Compression, Encoding};
use parquet::file::properties::{EnabledStatistics, WriterProperties};
use parquet::schema::types::ColumnPath;
use std::collections::HashMap;
use std::fs::File;

use std::path::Path;
use std::sync::Arc;

/// A column of either table as `dataset.json` describes it.
#[derive(Clone, Debug, PartialEq)]
pub struct ColumnInfo {
    pub name: String,
    /// `uint64`, `float64`, `bool`, `list<float64>` or `string`.
    pub kind: &'static str,
    pub unit: Option<&'static str>,
}

impl ColumnInfo {
    /// A samples column: float64, or bool for a flag, with its unit.
    pub fn of_sample(c: &Column) -> ColumnInfo {
        ColumnInfo {
            name: c.name.clone(),
            kind: if c.quantity.is_flag() {
                "bool"
            } else {
                "float64"
            },
            unit: (!c.unit.is_empty()).then_some(c.unit),
        }
    }

    fn field(&self) -> Field {
        let data_type = match self.kind {
            "uint64" => DataType::UInt64,
            "bool" => DataType::Boolean,
            "string" => DataType::Utf8,
            "list<float64>" => {
                DataType::List(Arc::new(Field::new("item", DataType::Float64, true)))
            }
            _ => DataType::Float64,
        };
        let field = Field::new(&self.name, data_type, false);
        match self.unit {
            Some(unit) => field.with_metadata(HashMap::from([("unit".into(), unit.into())])),
            None => field,
        }
    }
}

fn schema(columns: &[ColumnInfo]) -> SchemaRef {
    Arc::new(Schema::new(
        columns.iter().map(ColumnInfo::field).collect::<Vec<_>>(),
    ))
}

impl Dataset {
    /// The samples table's columns: `trajectory`, then `chassis simulate`'s.
    pub fn samples_columns(&self) -> Vec<ColumnInfo> {
        let mut columns = vec![ColumnInfo {
            name: "trajectory".into(),
            kind: "uint64",
            unit: None,
        }];
        columns.extend(self.sample_columns.iter().map(ColumnInfo::of_sample));
        columns
    }

    /// The trajectories table's columns: `trajectory`, every `[params]`
    /// and `[initial]` value under its spec name, the input's knots as
    /// lists, and `status`.
    pub fn trajectories_columns(&self) -> Vec<ColumnInfo> {
        let float = |name: &str, unit| ColumnInfo {
            name: name.to_string(),
            kind: "float64",
            unit,
        };
        let list = |name: &str, unit| ColumnInfo {
            name: name.to_string(),
            kind: "list<float64>",
            unit: Some(unit),
        };
        let mut columns = vec![ColumnInfo {
            name: "trajectory".into(),
            kind: "uint64",
            unit: None,
        }];
        let spec = &self.spec;
        for e in spec.params.iter().chain(&spec.initial) {
            columns.push(float(&e.name, self.value_unit(&e.name)));
        }
        if let Some(input) = &spec.input {
            columns.push(list("knot_t", "s"));
            let unit = |name: &str| match input {
                _ if name.starts_with("beta_") || name.starts_with("delta_") => "rad",
                crate::spec::InputSpec::Forces { .. } => "N",
                crate::spec::InputSpec::Setpoints { .. } => {
                    self.setpoint_unit(name.trim_start_matches("setpoint_"))
                }
            };
            for name in self.knot_columns() {
                columns.push(list(&name, unit(&name)));
            }
        }
        columns.push(ColumnInfo {
            name: "status".into(),
            kind: "string",
            unit: None,
        });
        columns
    }
}

/// One trajectory's samples, column by column, in the order of
/// [`Dataset::sample_columns`]: numbers and flags apart, each with the
/// quantity it holds.
#[derive(Clone, Debug, Default)]
pub struct SampleColumns {
    pub rows: usize,
    numbers: Vec<(Quantity, Vec<f64>)>,
    flags: Vec<(Quantity, Vec<bool>)>,
}

impl SampleColumns {
    /// Empty columns for `columns`, with room for `rows` samples.
    pub fn new(columns: &[Column], rows: usize) -> SampleColumns {
        let (flags, numbers): (Vec<_>, Vec<_>) = columns.iter().partition(|c| c.quantity.is_flag());
        SampleColumns {
            rows: 0,
            numbers: numbers
                .iter()
                .map(|c| (c.quantity, Vec::with_capacity(rows)))
                .collect(),
            flags: flags
                .iter()
                .map(|c| (c.quantity, Vec::with_capacity(rows)))
                .collect(),
        }
    }

    /// Appends `sample`, whose body velocity is `body`.
    pub fn push(&mut self, sample: &Sample, body: &[f64; 3]) {
        for (quantity, values) in &mut self.numbers {
            values.push(quantity.number(sample, body));
        }
        for (quantity, values) in &mut self.flags {
            values.push(quantity.number(sample, body) != 0.0);
        }
        self.rows += 1;
    }

    /// Drops every sample (a trajectory that failed has none).
    pub fn clear(&mut self) {
        self.rows = 0;
        self.numbers.iter_mut().for_each(|(_, v)| v.clear());
        self.flags.iter_mut().for_each(|(_, v)| v.clear());
    }
}

/// One simulated trajectory: what it drew, how it ended, its samples.
#[derive(Clone, Debug)]
pub struct Simulated {
    pub draw: Draw,
    /// `ok`, or the simulator's error.
    pub status: String,
    pub samples: SampleColumns,
}

/// The samples of a part's trajectories as one batch.
pub fn samples_batch(dataset: &Dataset, part: &[Simulated]) -> Result<RecordBatch, Error> {
    let rows: usize = part.iter().map(|s| s.samples.rows).sum();
    let mut trajectory = Vec::with_capacity(rows);
    for s in part {
        trajectory.extend(std::iter::repeat_n(s.draw.trajectory, s.samples.rows));
    }
    let mut arrays: Vec<ArrayRef> = vec![Arc::new(UInt64Array::from(trajectory))];
    let parts: Vec<&SampleColumns> = part.iter().map(|s| &s.samples).collect();
    arrays.extend(sample_arrays(&dataset.sample_columns, &parts));
    RecordBatch::try_new(schema(&dataset.samples_columns()), arrays)
        .map_err(|e| Error::new(format!("error: cannot assemble the samples: {e}")))
}

/// The arrays of `columns` holding the samples of `parts`, one after the
/// other.
fn sample_arrays(columns: &[Column], parts: &[&SampleColumns]) -> Vec<ArrayRef> {
    let rows: usize = parts.iter().map(|s| s.rows).sum();
    let (mut n, mut f) = (0, 0);
    let mut arrays: Vec<ArrayRef> = Vec::with_capacity(columns.len());
    for c in columns {
        if c.quantity.is_flag() {
            let mut values = Vec::with_capacity(rows);
            parts
                .iter()
                .for_each(|s| values.extend_from_slice(&s.flags[f].1));
            arrays.push(Arc::new(BooleanArray::from(values)));
            f += 1;
        } else {
            let mut values = Vec::with_capacity(rows);
            parts
                .iter()
                .for_each(|s| values.extend_from_slice(&s.numbers[n].1));
            arrays.push(Arc::new(Float64Array::from(values)));
            n += 1;
        }
    }
    arrays
}

/// Rows a [`SamplesFile`] gathers before it hands them to the Parquet
/// writer, which writes a row group whenever 65536 rows have come.
const BATCH_ROWS: usize = 8192;

/// One run's samples streamed into a Parquet file (`chassis simulate --out
/// FILE.parquet`): `chassis simulate`'s columns with the types and units of
/// a dataset's samples (dataset.md), written whole or not at all.
pub struct SamplesFile {
    writer: ArrowWriter<AtomicFile>,
    schema: SchemaRef,
    columns: Vec<Column>,
    batch: SampleColumns,
    path: std::path::PathBuf,
}

impl SamplesFile {
    /// Starts the file at `path` for samples of `columns`.
    pub fn create(path: &Path, columns: &[Column]) -> Result<SamplesFile, Error> {
        let file = AtomicFile::create(path)?;
        let info: Vec<ColumnInfo> = columns.iter().map(ColumnInfo::of_sample).collect();
        let schema = schema(&info);
        let properties = properties(&schema);
        let writer = ArrowWriter::try_new(file, Arc::clone(&schema), Some(properties))
            .map_err(|e| cannot_write(path, &e))?;
        Ok(SamplesFile {
            writer,
            schema,
            columns: columns.to_vec(),
            batch: SampleColumns::new(columns, BATCH_ROWS),
            path: path.to_path_buf(),
        })
    }

    /// Appends `sample`, whose body velocity is `body`.
    pub fn push(&mut self, sample: &Sample, body: &[f64; 3]) -> Result<(), Error> {
        self.batch.push(sample, body);
        if self.batch.rows == BATCH_ROWS {
            self.flush()?;
        }
        Ok(())
    }

    /// Writes the last rows, closes the file and renames it to its path.
    pub fn finish(mut self) -> Result<(), Error> {
        self.flush()?;
        let file = self
            .writer
            .into_inner()
            .map_err(|e| cannot_write(&self.path, &e))?;
        Ok(file.commit()?)
    }

    fn flush(&mut self) -> Result<(), Error> {
        if self.batch.rows == 0 {
            return Ok(());
        }
        let arrays = sample_arrays(&self.columns, &[&self.batch]);
        let batch = RecordBatch::try_new(Arc::clone(&self.schema), arrays)
            .map_err(|e| cannot_write(&self.path, &e))?;
        self.writer
            .write(&batch)
            .map_err(|e| cannot_write(&self.path, &e))?;
        self.batch.clear();
        Ok(())
    }
}

fn cannot_write(path: &Path, e: &dyn std::fmt::Display) -> Error {
    Error::new(format!("error: cannot write `{}`: {e}", path.display()))
}

/// The rows of a part's trajectories as one batch.
pub fn trajectories_batch(dataset: &Dataset, part: &[Simulated]) -> Result<RecordBatch, Error> {
    let spec = &dataset.spec;
    let mut arrays: Vec<ArrayRef> = vec![Arc::new(UInt64Array::from_iter_values(
        part.iter().map(|s| s.draw.trajectory),
    ))];
    for i in 0..spec.params.len() {
        arrays.push(Arc::new(Float64Array::from_iter_values(
            part.iter().map(|s| s.draw.params[i]),
        )));
    }
    for i in 0..spec.initial.len() {
        arrays.push(Arc::new(Float64Array::from_iter_values(
            part.iter().map(|s| s.draw.initial[i]),
        )));
    }
    if spec.input.is_some() {
        let list = |values: &dyn Fn(&Simulated) -> &[f64]| {
            let mut builder = ListBuilder::new(Float64Builder::new());
            for s in part {
                builder.values().append_slice(values(s));
                builder.append(true);
            }
            Arc::new(builder.finish()) as ArrayRef
        };
        arrays.push(list(&|s| &s.draw.knot_t));
        for i in 0..dataset.knot_columns().len() {
            arrays.push(list(&|s| &s.draw.knots[i]));
        }
    }
    arrays.push(Arc::new(StringArray::from_iter_values(
        part.iter().map(|s| s.status.as_str()),
    )));
    RecordBatch::try_new(schema(&dataset.trajectories_columns()), arrays)
        .map_err(|e| Error::new(format!("error: cannot assemble the trajectories: {e}")))
}

/// Snappy-compressed pages; a dictionary only for `trajectory`, whose runs
/// of one value it turns into almost nothing; the float columns split into
/// byte streams (`BYTE_STREAM_SPLIT`: a sample's neighbours share their
/// sign and exponent bytes, which Snappy then finds), which makes the
/// files a fraction of the plain size for a few per cent of the time; row
/// groups of at most 65536 rows, so a gathered trajectories table is written
/// in bounded memory. Of the float columns only `t` has statistics (each
/// page's and row group's minimum and maximum): a reader selects rows by it
/// and by `trajectory`, and for every other float column they cost as much
/// as the byte streams and select nothing.
fn properties(schema: &Schema) -> WriterProperties {
    let mut builder = WriterProperties::builder()
        .set_compression(Compression::SNAPPY)
        .set_dictionary_enabled(false)
        .set_column_dictionary_enabled(ColumnPath::from("trajectory"), true)
        .set_max_row_group_row_count(Some(1 << 16));
    for field in schema.fields() {
        if field.data_type() == &DataType::Float64 {
            let column = ColumnPath::from(field.name().as_str());
            builder = builder.set_column_encoding(column.clone(), Encoding::BYTE_STREAM_SPLIT);
            if field.name() != "t" {
                builder = builder.set_column_statistics_enabled(column, EnabledStatistics::None);
            }
        }
    }
    builder.build()
}

/// Writes `batches` to `path` whole or not at all
/// ([`chassis_runtime::file::AtomicFile`]).
pub fn write_parquet(
    path: &Path,
    schema: SchemaRef,
    batches: impl IntoIterator<Item = Result<RecordBatch, Error>>,
) -> Result<(), Error> {
    let mut file = AtomicFile::create(path)?;
    let cannot = |e: &dyn std::fmt::Display| {
        Error::new(format!("error: cannot write `{}`: {e}", path.display()))
    };
    let properties = properties(&schema);
    let mut writer =
        ArrowWriter::try_new(file.writer(), schema, Some(properties)).map_err(|e| cannot(&e))?;
    for batch in batches {
        writer.write(&batch?).map_err(|e| cannot(&e))?;
    }
    writer.close().map_err(|e| cannot(&e))?;
    Ok(file.commit()?)
}

/// `batch` as the bytes of a Parquet file, encoded in memory (CPU work
/// that a pool thread does, apart from the disk's).
pub fn encode(batch: &RecordBatch) -> Result<Vec<u8>, Error> {
    let cannot =
        |e: &dyn std::fmt::Display| Error::new(format!("error: cannot encode a part: {e}"));
    let properties = properties(&batch.schema());
    let mut writer = ArrowWriter::try_new(Vec::new(), batch.schema(), Some(properties))
        .map_err(|e| cannot(&e))?;
    writer.write(batch).map_err(|e| cannot(&e))?;
    writer.into_inner().map_err(|e| cannot(&e))
}

/// Copies the rows of the trajectories files `parts`, in order, into one
/// file at `path` (written as [`write_parquet`] does), one part in memory
/// at a time.
pub fn gather(dataset: &Dataset, parts: &[std::path::PathBuf], path: &Path) -> Result<(), Error> {
    let batches = parts.iter().flat_map(|part| match read_parquet(part) {
        Ok(batches) => batches.into_iter().map(Ok).collect::<Vec<_>>(),
        Err(e) => vec![Err(e)],
    });
    write_parquet(path, schema(&dataset.trajectories_columns()), batches)
}

/// Every batch of the Parquet file at `path`.
pub fn read_parquet(path: &Path) -> Result<Vec<RecordBatch>, Error> {
    let cannot = |e: &dyn std::fmt::Display| {
        Error::new(format!("error: cannot read `{}`: {e}", path.display()))
    };
    let file = File::open(path).map_err(|e| cannot(&e))?;
    let reader = ParquetRecordBatchReaderBuilder::try_new(file)
        .map_err(|e| cannot(&e))?
        .build()
        .map_err(|e| cannot(&e))?;
    reader
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| cannot(&e))
}
