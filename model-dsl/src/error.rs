//! Errors with positions: one type for model files, built from `syn::Error`
//! (which the `robot!` macro reports as compile errors on the offending token).

use std::fmt;

/// One mistake, with its 1-based line and column in the source.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    pub line: usize,
    /// 1-based, counted in characters.
    pub column: usize,
    pub message: String,
}

/// Every mistake found in a model, in source order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    pub diagnostics: Vec<Diagnostic>,
}

impl Error {
    /// An error at line 1, column 1 (for values that come from no source text).
    pub fn msg(message: impl Into<String>) -> Error {
        Error {
            diagnostics: vec![Diagnostic {
                line: 1,
                column: 1,
                message: message.into(),
            }],
        }
    }

    /// The first diagnostic.
    pub fn first(&self) -> &Diagnostic {
        &self.diagnostics[0]
    }

    /// The message of the first diagnostic.
    pub fn message(&self) -> &str {
        &self.first().message
    }

    /// Renders as `path:line:column: error: message`, one line per mistake.
    pub fn render(&self, path: &str) -> String {
        self.diagnostics
            .iter()
            .map(|d| format!("{path}:{}:{}: error: {}", d.line, d.column, d.message))
            .collect::<Vec<_>>()
            .join("\n")
    }
}

impl From<syn::Error> for Error {
    fn from(err: syn::Error) -> Error {
        let mut diagnostics: Vec<Diagnostic> = err
            .into_iter()
            .map(|e| {
                let start = e.span().start();
                Diagnostic {
                    line: start.line.max(1),
                    column: start.column + 1,
                    message: e.to_string(),
                }
            })
            .collect();
        diagnostics.sort_by_key(|d| (d.line, d.column));
        Error { diagnostics }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let lines: Vec<String> = self
            .diagnostics
            .iter()
            .map(|d| format!("{}:{}: {}", d.line, d.column, d.message))
            .collect();
        write!(f, "{}", lines.join("\n"))
    }
}

impl std::error::Error for Error {}
