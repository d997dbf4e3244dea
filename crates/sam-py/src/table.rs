//! Tables as NumPy arrays, holding exactly the numbers of the CSV the CLI writes.
//!
//! The library's writer ([`sam::output::to_csv`]) fixes the columns, their order and the
//! digits (Rust's shortest round-trip form of each f64, which reads back as itself). A
//! run's table is built from the same numbers the writer formats
//! ([`sam::output::row_values`]), without the text ([`Columns::from_rows`]); charts and
//! sweep tables are read from their CSV text ([`Columns::from_csv`]). There an empty cell
//! reads as NaN (as in pandas), and columns with other cells that are not numbers (labels,
//! say) stay strings.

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
    /// The table of `rows` (of a system with coordinates `names`): the columns and the
    /// very numbers the CLI's CSV holds ([`sam::output::row_values`] is what its writer
    /// formats, and each number's shortest round-trip text reads back as itself), built
    /// without the text: 8 bytes a cell.
    pub fn from_rows(rows: &[sam::engine::Row], names: &[String]) -> Self {
        let exact = sam::output::has_energy(rows);
        let header = sam::output::header(names, exact);
        let mut columns: Vec<Vec<f64>> = (0..header.len())
            .map(|_| Vec::with_capacity(rows.len()))
            .collect();
        for row in rows {
            let mut k = 0;
            sam::output::row_values(row, exact, |x| {
                if let Some(col) = columns.get_mut(k) {
                    col.push(x);
                }
                k += 1;
            });
        }
        Columns {
            names: header,
            columns: columns.into_iter().map(Column::Numbers).collect(),
        }
    }

    /// Reads CSV text with a header line. Cells are parsed as they are read; a column
    /// keeps its cells as text only if one of them is not a number (a second pass over
    /// the text collects those), so a numeric table costs 8 bytes a cell.
    pub fn from_csv(text: &[u8]) -> Result<Self, String> {
        let mut reader = csv::Reader::from_reader(text);
        let names: Vec<String> = reader
            .headers()
            .map_err(|e| e.to_string())?
            .iter()
            .map(str::to_string)
            .collect();
        // None once the column has a cell that is not a number.
        let mut numbers: Vec<Option<Vec<f64>>> = vec![Some(Vec::new()); names.len()];
        let mut record = csv::StringRecord::new();
        while reader.read_record(&mut record).map_err(|e| e.to_string())? {
            for (col, cell) in numbers.iter_mut().zip(record.iter()) {
                if let Some(values) = col {
                    // An empty cell is a figure that does not exist: NaN, as pandas reads it.
                    match cell.trim() {
                        "" => values.push(f64::NAN),
                        c => match c.parse::<f64>() {
                            Ok(x) => values.push(x),
                            Err(_) => *col = None,
                        },
                    }
                }
            }
        }
        let text_columns: Vec<usize> = (0..names.len()).filter(|&k| numbers[k].is_none()).collect();
        let mut texts: Vec<Vec<String>> = vec![Vec::new(); names.len()];
        if !text_columns.is_empty() {
            let mut reader = csv::Reader::from_reader(text);
            while reader.read_record(&mut record).map_err(|e| e.to_string())? {
                for &k in &text_columns {
                    if let Some(cell) = record.get(k) {
                        texts[k].push(cell.to_string());
                    }
                }
            }
        }
        let columns = numbers
            .into_iter()
            .zip(texts)
            .map(|(n, t)| match n {
                Some(v) => Column::Numbers(v),
                None => Column::Text(t),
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
