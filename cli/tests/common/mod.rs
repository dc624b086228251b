//! What the command line's test files share.

use std::path::Path;
use std::process::Command;

/// The Python that has PyArrow (`.ci/run` sets `CHASSIS_PYTHON`), or `None`
/// outside CI when there is none (the caller then skips, saying so).
pub fn pyarrow_python(root: &Path) -> Option<String> {
    let python = std::env::var("CHASSIS_PYTHON")
        .unwrap_or_else(|_| root.join("target/pyvenv/bin/python").display().to_string());
    let has_pyarrow = Command::new(&python)
        .args(["-c", "import pyarrow"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !has_pyarrow {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI needs `{python}` with pyarrow (set CHASSIS_PYTHON; .ci/run installs it)"
        );
        eprintln!("SKIPPED: no pyarrow at `{python}`; set CHASSIS_PYTHON to a Python that has it");
        return None;
    }
    Some(python)
}
