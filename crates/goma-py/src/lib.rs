//! `goma._goma`: the Python extension module. For now it only reports its version; the
//! environments and the assistant are bound in the Python-module work.

use pyo3::prelude::*;

/// The goma version string.
#[pyfunction]
fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

/// The native module.
#[pymodule]
fn _goma(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(version, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
