//! `sam._sam`: the native module of the `sam` Python package (PyO3).
//!
//! A thin layer over the `sam` library: it converts arguments and results and maps the
//! library's typed errors onto Python exceptions; every computation is the library's, and
//! the integrations run with the GIL released ([`Python::detach`]), so that Python threads
//! and Dask's threaded workers run cases in parallel. The Python-facing documentation is in
//! the docstrings below and in `python/sam/_sam.pyi`.

#![warn(missing_docs)]

mod chart;
mod errors;
mod interrupt;
mod results;
mod stability;
mod sweep;
mod system;
mod table;

use pyo3::prelude::*;

/// The native part of the `sam` package; import `sam`, not this module.
#[pymodule]
fn _sam(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("InputError", py.get_type::<errors::InputError>())?;
    m.add("WorkError", py.get_type::<errors::WorkError>())?;
    m.add(
        "IntegrationError",
        py.get_type::<errors::IntegrationError>(),
    )?;
    m.add("DEFAULT_THRESHOLD_DEG", sam::compare::DEFAULT_THRESHOLD_DEG)?;
    m.add_class::<system::System>()?;
    m.add_class::<results::Run>()?;
    m.add_class::<results::Comparison>()?;
    m.add_class::<sweep::Sweep>()?;
    m.add_class::<stability::Stability>()?;
    m.add_class::<chart::Chart>()?;
    m.add_function(wrap_pyfunction!(chart::plot_tables, m)?)?;
    Ok(())
}
