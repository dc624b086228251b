//! # codegen-macros
//!
//! The `robot!` proc macro: the model language inline in Rust, parsed by the
//! same parser as model files and expanded by `codegen`.

/// A robot model written inline, expanded to `pub mod <name_in_snake_case>`
/// with the same items `chassis codegen` emits for it (`f64`, `std` floats):
///
/// ```
/// codegen_macros::robot! {
///     robot Unicycle {
///         params { r = 0.1 }
///         wheels { wheel: fixed { alpha = 0, beta = pi/2, l = 0, radius = r } }
///     }
/// }
/// let q = [0.0; unicycle::NQ];
/// let rates = unicycle::inverse_kinematics(&unicycle::Params::default(), &q, &[1.0, 0.0, 0.0]);
/// assert!((rates[0] - 10.0).abs() < 1e-12);
/// ```
///
/// A mistake in the model is a compile error on the offending token.
#[proc_macro]
pub fn robot(input: proc_macro::TokenStream) -> proc_macro::TokenStream {
    codegen::expand(input.into())
        .unwrap_or_else(syn::Error::into_compile_error)
        .into()
}
