//! Collects every mistake before failing, so that three mistakes in a model
//! give three diagnostics in one go (serde_derive's `Ctxt`).

use proc_macro2::Span;
use std::cell::RefCell;
use std::fmt::Display;

/// The errors found so far, combined into one `syn::Error`.
#[derive(Default)]
pub(crate) struct Ctxt {
    errors: RefCell<Option<syn::Error>>,
}

impl Ctxt {
    pub(crate) fn new() -> Ctxt {
        Ctxt::default()
    }

    /// Records a mistake at `span`.
    pub(crate) fn error(&self, span: Span, message: impl Display) {
        self.push(syn::Error::new(span, message));
    }

    /// Records an error that already carries its span(s).
    pub(crate) fn push(&self, err: syn::Error) {
        let mut errors = self.errors.borrow_mut();
        match errors.as_mut() {
            Some(all) => all.combine(err),
            None => *errors = Some(err),
        }
    }

    /// Whether any mistake has been recorded.
    pub(crate) fn has_errors(&self) -> bool {
        self.errors.borrow().is_some()
    }

    /// Every recorded mistake followed by the fatal `err` that stopped parsing.
    pub(crate) fn fail(self, err: syn::Error) -> syn::Error {
        match self.errors.into_inner() {
            Some(mut all) => {
                all.combine(err);
                all
            }
            None => err,
        }
    }

    /// `Ok` if nothing was recorded, else every recorded mistake.
    pub(crate) fn finish(self) -> syn::Result<()> {
        match self.errors.into_inner() {
            Some(err) => Err(err),
            None => Ok(()),
        }
    }
}
