//! `chassis simulate`'s CSV (cli.md): a header row, then a row per sample;
//! flags as `1` and `0`, numbers in Rust's shortest round-trip form, so a
//! robot held by stiction shows exact zeros. Rows are written as samples
//! come, through the caller's buffered writer, with no allocation per value.

use crate::columns::Column;
use model_dsl::sim::Sample;
use std::io::{self, Write};

/// Writes the header row of `columns`.
pub fn write_header(out: &mut impl Write, columns: &[Column]) -> io::Result<()> {
    for (i, c) in columns.iter().enumerate() {
        if i > 0 {
            out.write_all(b",")?;
        }
        out.write_all(c.name.as_bytes())?;
    }
    out.write_all(b"\n")
}

/// Writes the row of `sample`, whose robot-frame velocity is `body`.
pub fn write_row(
    out: &mut impl Write,
    columns: &[Column],
    sample: &Sample,
    body: &[f64; 3],
) -> io::Result<()> {
    for (i, c) in columns.iter().enumerate() {
        if i > 0 {
            out.write_all(b",")?;
        }
        let value = c.quantity.number(sample, body);
        if c.quantity.is_flag() {
            out.write_all(if value != 0.0 { b"1" } else { b"0" })?;
        } else {
            write!(out, "{value}")?;
        }
    }
    out.write_all(b"\n")
}
