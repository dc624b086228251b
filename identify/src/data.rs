//! Measured runs: a CSV or Parquet file with the time `t` and columns named
//! as `chassis simulate` names them (cli.md). Every value is checked as it
//! is read: a finite number, `t` strictly increasing. Rows count from 1 at
//! the first sample (a CSV's row `n` is its line `n + 1`, after the header).

use crate::Error;
use arrow_array::{Array, ArrayRef, BooleanArray, Float32Array, Float64Array, RecordBatchReader};
use arrow_array::{Int32Array, Int64Array, UInt32Array, UInt64Array};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use std::path::{Path, PathBuf};

/// The name of the time column.
pub const TIME: &str = "t";

/// One measured run, column by column.
#[derive(Clone, Debug, PartialEq)]
pub struct Data {
    /// The file it was read from, for messages.
    pub path: PathBuf,
    /// The column names in the file's order.
    pub names: Vec<String>,
    /// The values of each column, in `names` order.
    pub columns: Vec<Vec<f64>>,
}

impl Data {
    /// Reads `path`: Parquet for a name ending in `.parquet`, CSV otherwise.
    pub fn read(path: &Path) -> Result<Data, Error> {
        let (names, columns) = match path.extension().and_then(|e| e.to_str()) {
            Some("parquet") => parquet_columns(path)?,
            _ => csv_columns(path)?,
        };
        Data::new(path, names, columns)
    }

    /// A run from its columns, checked as [`Data::read`] checks a file's:
    /// `t` present, every value finite, `t` increasing, two samples or more.
    pub fn new(path: &Path, names: Vec<String>, columns: Vec<Vec<f64>>) -> Result<Data, Error> {
        let path = path.to_path_buf();
        for (i, name) in names.iter().enumerate() {
            if names[..i].contains(name) {
                return Err(Error::Duplicate {
                    path,
                    column: name.clone(),
                });
            }
        }
        for (name, values) in names.iter().zip(&columns) {
            if let Some(row) = values.iter().position(|v| !v.is_finite()) {
                return Err(Error::NotFinite {
                    path,
                    row: row + 1,
                    column: name.clone(),
                    value: values[row],
                });
            }
        }
        let Some(t) = names.iter().position(|n| n == TIME) else {
            return Err(Error::NoTime { path });
        };
        let time = &columns[t];
        if let Some(i) = time.windows(2).position(|w| w[1] <= w[0]) {
            return Err(Error::TimeOrder {
                path,
                row: i + 2,
                before: time[i],
                after: time[i + 1],
            });
        }
        if time.len() < 2 {
            return Err(Error::TooShort {
                path,
                rows: time.len(),
            });
        }
        Ok(Data {
            path,
            names,
            columns,
        })
    }

    /// The values of column `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let i = self.names.iter().position(|n| n == name)?;
        Some(&self.columns[i])
    }

    /// The sample times.
    pub fn time(&self) -> &[f64] {
        self.column(TIME).expect("checked by Data::new")
    }
}

/// A CSV's header and columns; a cell that is not a number names its row
/// and column.
fn csv_columns(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), Error> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::Read {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let names: Vec<String> = lines
        .next()
        .unwrap_or_default()
        .split(',')
        .map(|n| n.trim().to_string())
        .filter(|n| !n.is_empty())
        .collect();
    let mut columns = vec![Vec::new(); names.len()];
    for (i, line) in lines.enumerate() {
        let row = i + 1;
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != names.len() {
            return Err(Error::RowLength {
                path: path.to_path_buf(),
                row,
                expected: names.len(),
                found: cells.len(),
            });
        }
        for ((cell, name), column) in cells.iter().zip(&names).zip(&mut columns) {
            let value = cell.parse::<f64>().map_err(|_| Error::NotNumber {
                path: path.to_path_buf(),
                row,
                column: name.clone(),
                text: cell.to_string(),
            })?;
            column.push(value);
        }
    }
    Ok((names, columns))
}

/// A Parquet file's columns, each numeric or boolean; a missing value is
/// read as NaN, which [`Data::new`] refuses with its row.
fn parquet_columns(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), Error> {
    let read = |message: String| Error::Read {
        path: path.to_path_buf(),
        message,
    };
    let file = std::fs::File::open(path).map_err(|e| read(e.to_string()))?;
    let reader = ParquetRecordBatchReaderBuilder::try_new(file)
        .and_then(|b| b.build())
        .map_err(|e| read(e.to_string()))?;
    let schema = reader.schema();
    let names: Vec<String> = schema.fields().iter().map(|f| f.name().clone()).collect();
    let mut columns = vec![Vec::new(); names.len()];
    for batch in reader {
        let batch = batch.map_err(|e| read(e.to_string()))?;
        for ((name, column), array) in names.iter().zip(&mut columns).zip(batch.columns()) {
            append(column, array).ok_or_else(|| read(format!("column `{name}` is not numeric")))?;
        }
    }
    Ok((names, columns))
}

/// Appends `array`'s values as `f64` (a flag as 1 or 0, a null as NaN);
/// `None` for an array of another type.
fn append(column: &mut Vec<f64>, array: &ArrayRef) -> Option<()> {
    let any = array.as_any();
    let value = |i: usize, v: f64| if array.is_null(i) { f64::NAN } else { v };
    macro_rules! numbers {
        ($($t:ty),*) => {$(
            if let Some(a) = any.downcast_ref::<$t>() {
                column.extend((0..a.len()).map(|i| value(i, a.value(i) as f64)));
                return Some(());
            }
        )*};
    }
    numbers!(
        Float64Array,
        Float32Array,
        Int64Array,
        Int32Array,
        UInt64Array,
        UInt32Array
    );
    let flags = any.downcast_ref::<BooleanArray>()?;
    column.extend((0..flags.len()).map(|i| value(i, f64::from(u8::from(flags.value(i))))));
    Some(())
}
