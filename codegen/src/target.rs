//! What the emitted code is compiled for: its float type and where its
//! float functions come from.

use proc_macro2::TokenStream;
use quote::quote;

/// The float type of every value in the emitted code (`--float f32`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Float {
    #[default]
    F64,
    F32,
}

/// Where `sin`, `sqrt`, ... come from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Math {
    /// `std`'s inherent float methods (`x.sin()`).
    #[default]
    Std,
    /// The `libm` crate's free functions (`libm::sin(x)`), for `#![no_std]`
    /// targets (`--no-std`): `core` has no transcendental float methods.
    Libm,
}

/// The float type and maths library of one emission.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Target {
    pub float: Float,
    pub math: Math,
}

impl Target {
    /// The float type's name, `f64` or `f32`.
    pub fn float_type(&self) -> TokenStream {
        match self.float {
            Float::F64 => quote!(f64),
            Float::F32 => quote!(f32),
        }
    }

    /// The name of the float type as text.
    pub fn float_name(&self) -> &'static str {
        match self.float {
            Float::F64 => "f64",
            Float::F32 => "f32",
        }
    }
}
