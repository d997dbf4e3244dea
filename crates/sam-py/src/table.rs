//! Tables as NumPy arrays, taken from the very CSV text the CLI writes.
//!
//! The library's writer ([`sam::output::to_csv`]) fixes the columns, their order and the
//! digits (Rust's shortest round-trip form of each f64); reading that text back gives, for
//! each column, exactly the numbers of the CLI's file. An empty cell reads as NaN (as in
//! pandas); columns with other cells that are not numbers (labels, say) stay strings.

use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyDict};

/// One column of a table.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    /// Every cell is a number.
    Numbers(Vec<f64>),
    /// Some cell is not a number.
    Text(Vec<String>),
}

/// A table: column names in order, and their values.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Columns {
    /// Column names, in the CSV's order.
    pub names: Vec<String>,
    /// One column per name.
    pub columns: Vec<Column>,
}

impl Columns {
    /// Reads CSV text with a header line.
    pub fn from_csv(text: &[u8]) -> Result<Self, String> {
        let mut reader = csv::Reader::from_reader(text);
        let names: Vec<String> = reader
            .headers()
            .map_err(|e| e.to_string())?
            .iter()
            .map(str::to_string)
            .collect();
        let mut cells: Vec<Vec<String>> = vec![Vec::new(); names.len()];
        for rec in reader.records() {
            let rec = rec.map_err(|e| e.to_string())?;
            for (k, cell) in rec.iter().enumerate() {
                if let Some(col) = cells.get_mut(k) {
                    col.push(cell.to_string());
                }
            }
        }
        let columns = cells
            .into_iter()
            .map(|col| {
                // An empty cell is a figure that does not exist: NaN, as pandas reads it.
                let numbers: Option<Vec<f64>> = col
                    .iter()
                    .map(|c| match c.trim() {
                        "" => Some(f64::NAN),
                        c => c.parse::<f64>().ok(),
                    })
                    .collect();
                match numbers {
                    Some(v) => Column::Numbers(v),
                    None => Column::Text(col),
                }
            })
            .collect();
        Ok(Columns { names, columns })
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, |c| match c {
            Column::Numbers(v) => v.len(),
            Column::Text(v) => v.len(),
        })
    }

    /// A new dict {name: numpy array} in column order (float64, or str for text columns).
    pub fn to_numpy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let np = py.import("numpy")?;
        let dict = PyDict::new(py);
        for (name, col) in self.names.iter().zip(&self.columns) {
            let array = match col {
                Column::Numbers(v) => {
                    let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
                    // A bytearray, so that the array is writable like any other.
                    np.call_method1("frombuffer", (PyByteArray::new(py, &bytes), "<f8"))?
                }
                Column::Text(v) => np.call_method1("array", (v.clone(),))?,
            };
            dict.set_item(name, array)?;
        }
        Ok(dict)
    }

    /// A pandas DataFrame with the same columns, in order.
    pub fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pd = py.import("pandas").map_err(|e| {
            pyo3::exceptions::PyImportError::new_err(format!(
                "to_pandas() needs pandas (pip install pandas): {e}"
            ))
        })?;
        let kwargs = PyDict::new(py);
        kwargs.set_item("columns", self.names.clone())?;
        pd.call_method("DataFrame", (self.to_numpy(py)?,), Some(&kwargs))
    }
}
