//! What the commands print and write: CSV files, tables, plots and the
//! check table of `verify`.

pub mod checks;
pub mod csv;
pub mod derivation;
pub mod plot;
pub mod table;
