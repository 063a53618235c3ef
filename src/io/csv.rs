//! The small CSV dialect of sortie's data files (atmosphere and wind profiles).
//!
//! One header line of column names, then one line of numbers per row, separated by commas;
//! blank lines and lines starting with `#` are ignored, whitespace around fields is trimmed.
//! Every value must be a finite number. Errors give the line number (1-based).

use std::collections::HashMap;

/// A parsed file: column names and numeric rows with their line numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct Csv {
    /// Column names, in order.
    pub columns: Vec<String>,
    /// Rows: (line number, values).
    pub rows: Vec<(usize, Vec<f64>)>,
}

impl Csv {
    /// The values of column `name`, if present.
    #[must_use]
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|(_, r)| r[i]).collect())
    }

    /// Whether the file has column `name`.
    #[must_use]
    pub fn has(&self, name: &str) -> bool {
        self.columns.iter().any(|c| c == name)
    }

    /// Checks that column `name` is strictly increasing; the error names the line.
    pub fn check_increasing(&self, name: &str) -> Result<(), (usize, String)> {
        let v = self.column(name).unwrap_or_default();
        for k in 1..v.len() {
            if v[k] <= v[k - 1] {
                return Err((
                    self.rows[k].0,
                    format!("`{name}` must increase strictly ({} after {})", v[k], v[k - 1]),
                ));
            }
        }
        Ok(())
    }
}

/// Parses the text of a data file.
pub fn parse(text: &str) -> Result<Csv, (usize, String)> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (hline, header) = lines.next().ok_or((1, "the file has no header line".to_string()))?;
    let columns: Vec<String> = header.split(',').map(|c| c.trim().to_string()).collect();
    let mut seen = HashMap::new();
    for c in &columns {
        if c.is_empty() || c.parse::<f64>().is_ok() {
            return Err((hline, format!("the first line must name the columns (got `{header}`)")));
        }
        if seen.insert(c.clone(), ()).is_some() {
            return Err((hline, format!("column `{c}` appears twice")));
        }
    }
    let mut rows = Vec::new();
    for (n, line) in lines {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != columns.len() {
            return Err((n, format!("{} fields, the header has {}", fields.len(), columns.len())));
        }
        let mut row = Vec::with_capacity(fields.len());
        for (f, c) in fields.iter().zip(&columns) {
            match f.parse::<f64>() {
                Ok(v) if v.is_finite() => row.push(v),
                _ => return Err((n, format!("`{f}` in column `{c}` is not a finite number"))),
            }
        }
        rows.push((n, row));
    }
    if rows.len() < 2 {
        return Err((hline, format!("the file needs at least 2 data rows, it has {}", rows.len())));
    }
    Ok(Csv { columns, rows })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_reports_lines() {
        let c = parse("# comment\nalt_m, t\n\n0, 1\n10, 2\n").unwrap();
        assert_eq!(c.column("t"), Some(vec![1.0, 2.0]));
        assert_eq!(c.rows[1].0, 5);
        assert_eq!(parse("a,b\n1,2\n3\n").unwrap_err().0, 3);
        assert_eq!(parse("a,b\n1,2\n3,NaN\n").unwrap_err().0, 3);
        assert_eq!(parse("1,2\n1,2\n").unwrap_err().0, 1);
        assert_eq!(parse("a,a\n1,2\n").unwrap_err().0, 1);
        let c = parse("a\n1\n1\n").unwrap();
        assert_eq!(c.check_increasing("a").unwrap_err().0, 3);
    }
}
