//! Reading a results dataset folder (`runs/`) back into memory, column by column.
//!
//! Only the requested columns are decoded (Parquet projection), so summarising a million-run
//! campaign touches a few megabytes per metric. Numeric columns of any integer or float type
//! come back as f64 with None for nulls; string columns as owned strings. Part files are read
//! in name order, which is run-index order.

use super::{IoError, file_err};
use arrow_array::{Array, LargeStringArray, RecordBatch, StringArray, StringViewArray};
use arrow_schema::DataType;
use parquet::arrow::ProjectionMask;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One column read from a dataset.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    /// Numbers (nulls as None).
    Number(Vec<Option<f64>>),
    /// Strings (nulls as None).
    Text(Vec<Option<String>>),
}

impl Column {
    /// Number of rows.
    #[must_use]
    pub fn len(&self) -> usize {
        match self {
            Column::Number(v) => v.len(),
            Column::Text(v) => v.len(),
        }
    }

    /// Whether there are no rows.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The value of row `i` as text (numbers formatted), for grouping keys.
    #[must_use]
    pub fn key(&self, i: usize) -> String {
        match self {
            Column::Number(v) => v[i].map_or_else(|| "null".into(), |x| x.to_string()),
            Column::Text(v) => v[i].clone().unwrap_or_else(|| "null".into()),
        }
    }
}

/// Columns read from a dataset, by name.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    /// The columns.
    pub columns: BTreeMap<String, Column>,
    /// Number of rows.
    pub rows: usize,
}

fn part_files(dir: &Path) -> Result<Vec<PathBuf>, IoError> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(file_err(dir))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "parquet"))
        .collect();
    files.sort();
    Ok(files)
}

fn append(col: &mut Column, batch: &RecordBatch, name: &str, path: &Path) -> Result<(), IoError> {
    let a = batch.column_by_name(name).expect("projected");
    let bad = |m: String| IoError::Corrupt { path: path.to_path_buf(), message: m };
    match col {
        Column::Text(v) => {
            // sortie writes Utf8; files rewritten by other tools may hold the large or view forms.
            let any = a.as_any();
            if let Some(s) = any.downcast_ref::<StringArray>() {
                v.extend(s.iter().map(|x| x.map(str::to_string)));
            } else if let Some(s) = any.downcast_ref::<LargeStringArray>() {
                v.extend(s.iter().map(|x| x.map(str::to_string)));
            } else if let Some(s) = any.downcast_ref::<StringViewArray>() {
                v.extend(s.iter().map(|x| x.map(str::to_string)));
            } else {
                return Err(bad(format!("{name} is not a string column")));
            }
        }
        Column::Number(v) => {
            let f =
                arrow_cast_f64(a.as_ref()).ok_or_else(|| bad(format!("{name} is not a numeric column")))?;
            v.extend(f);
        }
    }
    Ok(())
}

/// Numeric arrays as f64.
fn arrow_cast_f64(a: &dyn Array) -> Option<Vec<Option<f64>>> {
    use arrow_array::{Float64Array, Int64Array, UInt32Array, UInt64Array};
    let any = a.as_any();
    if let Some(x) = any.downcast_ref::<Float64Array>() {
        return Some(x.iter().collect());
    }
    if let Some(x) = any.downcast_ref::<UInt64Array>() {
        return Some(x.iter().map(|v| v.map(|v| v as f64)).collect());
    }
    if let Some(x) = any.downcast_ref::<Int64Array>() {
        return Some(x.iter().map(|v| v.map(|v| v as f64)).collect());
    }
    if let Some(x) = any.downcast_ref::<UInt32Array>() {
        return Some(x.iter().map(|v| v.map(f64::from)).collect());
    }
    None
}

impl Table {
    /// A group label per row from the columns `by` (`col=value` joined by commas; "all" when
    /// `by` is empty).
    #[must_use]
    pub fn group_labels(&self, by: &[String]) -> Vec<String> {
        (0..self.rows)
            .map(|i| {
                if by.is_empty() {
                    return "all".to_string();
                }
                by.iter().map(|c| format!("{c}={}", self.columns[c].key(i))).collect::<Vec<_>>().join(",")
            })
            .collect()
    }

    /// The column `name` as numbers (None if absent or textual).
    #[must_use]
    pub fn numbers(&self, name: &str) -> Option<&[Option<f64>]> {
        match self.columns.get(name)? {
            Column::Number(v) => Some(v),
            Column::Text(_) => None,
        }
    }

    /// The column `name` as text (None if absent or numeric).
    #[must_use]
    pub fn texts(&self, name: &str) -> Option<&[Option<String>]> {
        match self.columns.get(name)? {
            Column::Text(v) => Some(v),
            Column::Number(_) => None,
        }
    }
}

/// The column names of the first part file in `dir` (empty for an empty dataset).
pub fn column_names(dir: &Path) -> Result<Vec<String>, IoError> {
    let Some(path) = part_files(dir)?.into_iter().next() else { return Ok(Vec::new()) };
    let file = std::fs::File::open(&path).map_err(file_err(&path))?;
    let b = ParquetRecordBatchReaderBuilder::try_new(file)
        .map_err(|e| IoError::Corrupt { path: path.clone(), message: e.to_string() })?;
    Ok(b.schema().fields().iter().map(|f| f.name().clone()).collect())
}

/// Reads the named columns of every part file in `dir`. A name that no file has is an
/// error listing the available columns.
pub fn read_columns(dir: &Path, names: &[&str]) -> Result<Table, IoError> {
    let mut table = Table::default();
    for path in part_files(dir)? {
        read_part(&path, names, &mut table)?;
    }
    Ok(table)
}

/// Appends the named columns of one part file to `table`.
fn read_part(path: &Path, names: &[&str], table: &mut Table) -> Result<(), IoError> {
    {
        let path = path.to_path_buf();
        let file = std::fs::File::open(&path).map_err(file_err(&path))?;
        let corrupt = |e: parquet::errors::ParquetError| IoError::Corrupt {
            path: path.clone(),
            message: e.to_string(),
        };
        let builder = ParquetRecordBatchReaderBuilder::try_new(file).map_err(corrupt)?;
        let schema = builder.schema().clone();
        let mut indices = Vec::new();
        for n in names {
            let Some((i, f)) = schema.column_with_name(n) else {
                let have: Vec<&str> = schema.fields().iter().map(|f| f.name().as_str()).collect();
                return Err(IoError::Corrupt {
                    path: path.clone(),
                    message: format!("no column `{n}`; the columns are {}", have.join(", ")),
                });
            };
            indices.push(i);
            table.columns.entry(n.to_string()).or_insert_with(|| match f.data_type() {
                DataType::Utf8 | DataType::LargeUtf8 | DataType::Utf8View => Column::Text(Vec::new()),
                _ => Column::Number(Vec::new()),
            });
        }
        let mask = ProjectionMask::roots(builder.parquet_schema(), indices);
        for batch in builder.with_projection(mask).build().map_err(corrupt)? {
            let batch = batch.map_err(|e| IoError::Corrupt { path: path.clone(), message: e.to_string() })?;
            for n in names {
                append(table.columns.get_mut(*n).expect("inserted"), &batch, n, &path)?;
            }
            table.rows += batch.num_rows();
        }
    }
    Ok(())
}

/// Reads the named columns of the rows of `dir` whose `run_index` is in `runs` (`run_index`
/// must be among `names`). Part files are in run-index order, so reading stops after the
/// first file that reaches past the largest run asked for.
pub fn read_columns_for_runs(
    dir: &Path,
    names: &[&str],
    runs: &std::collections::BTreeSet<u64>,
) -> Result<Table, IoError> {
    let mut table = Table::default();
    let Some(&last) = runs.last() else { return Ok(table) };
    for path in part_files(dir)? {
        let mut part = Table::default();
        read_part(&path, names, &mut part)?;
        let Some(ri) = part.numbers("run_index") else {
            return Err(IoError::Corrupt { path, message: "no numeric `run_index` column".into() });
        };
        let keep: Vec<usize> =
            (0..part.rows).filter(|&i| ri[i].is_some_and(|r| runs.contains(&(r as u64)))).collect();
        let beyond = ri.iter().flatten().any(|&r| r as u64 >= last);
        for (name, col) in part.columns {
            let dst = table.columns.entry(name).or_insert_with(|| match col {
                Column::Number(_) => Column::Number(Vec::new()),
                Column::Text(_) => Column::Text(Vec::new()),
            });
            match (dst, col) {
                (Column::Number(d), Column::Number(s)) => d.extend(keep.iter().map(|&i| s[i])),
                (Column::Text(d), Column::Text(s)) => d.extend(keep.iter().map(|&i| s[i].clone())),
                _ => {
                    return Err(IoError::Corrupt {
                        path,
                        message: "column types differ between parts".into(),
                    });
                }
            }
        }
        table.rows += keep.len();
        if beyond {
            break;
        }
    }
    Ok(table)
}
