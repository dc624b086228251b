//! The `chassis` binary: a thin layer over the libraries.

fn main() -> std::process::ExitCode {
    std::process::ExitCode::SUCCESS
}
