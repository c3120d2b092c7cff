//! CSV tables through the `csv` crate: the numeric curve tables fdem writes and reads back,
//! and typed records (the validation references) through serde.
use crate::error::{FdemError, Result};
use std::path::Path;

fn csv_error(path: &Path, e: impl std::fmt::Display) -> FdemError {
    FdemError::Invalid(format!("{}: {e}", path.display()))
}

/// A table of numbers under named columns (curve.csv): cells that are not numbers read
/// as NaN.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct NumberTable {
    pub header: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl NumberTable {
    /// The column named `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.header.iter().position(|h| h == name)?;
        Some(
            self.rows
                .iter()
                .map(|r| r.get(i).copied().unwrap_or(f64::NAN))
                .collect(),
        )
    }
}

/// Reads a CSV file with a header line into numbers.
pub fn read_numbers(path: &Path) -> Result<NumberTable> {
    let mut r = csv::Reader::from_path(path).map_err(|e| csv_error(path, e))?;
    let header = r
        .headers()
        .map_err(|e| csv_error(path, e))?
        .iter()
        .map(str::to_string)
        .collect();
    let mut rows = vec![];
    for rec in r.records() {
        let rec = rec.map_err(|e| csv_error(path, e))?;
        rows.push(
            rec.iter()
                .map(|c| c.trim().parse().unwrap_or(f64::NAN))
                .collect(),
        );
    }
    Ok(NumberTable { header, rows })
}

/// Reads typed records; lines starting with `#` are comments.
pub fn read_records<T: serde::de::DeserializeOwned>(path: &Path) -> Result<Vec<T>> {
    let mut r = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| csv_error(path, e))?;
    r.deserialize()
        .map(|rec| rec.map_err(|e| csv_error(path, e)))
        .collect()
}

/// A CSV writer on `path` (created or truncated), quoting cells where needed.
pub fn writer(path: &Path) -> Result<csv::Writer<std::fs::File>> {
    csv::Writer::from_path(path).map_err(|e| csv_error(path, e))
}

/// A CSV writer appending to `path` (header lines are the caller's).
pub fn appender(path: &Path, truncate: bool) -> Result<csv::Writer<std::fs::File>> {
    let f = std::fs::OpenOptions::new()
        .create(true)
        .append(!truncate)
        .write(true)
        .truncate(truncate)
        .open(path)
        .map_err(|source| FdemError::Io {
            path: path.display().to_string(),
            source,
        })?;
    Ok(csv::WriterBuilder::new().has_headers(false).from_writer(f))
}

/// Writes one record, naming the file in the error.
pub fn write_row<I, S>(w: &mut csv::Writer<std::fs::File>, path: &Path, cells: I) -> Result<()>
where
    I: IntoIterator<Item = S>,
    S: AsRef<[u8]>,
{
    w.write_record(cells).map_err(|e| csv_error(path, e))
}

/// Flushes a writer, naming the file in the error.
pub fn finish(mut w: csv::Writer<std::fs::File>, path: &Path) -> Result<()> {
    w.flush().map_err(|source| FdemError::Io {
        path: path.display().to_string(),
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cell with a comma and a quote survives the round trip; numbers read back; a
    /// cell that is not a number is NaN.
    #[test]
    fn round_trip_quotes_and_numbers() {
        let dir = std::env::temp_dir().join(format!("fdem-table-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("t.csv");
        let mut w = writer(&p).unwrap();
        write_row(&mut w, &p, ["a_m", "note, \"quoted\""]).unwrap();
        write_row(&mut w, &p, ["1.5e-3", "x"]).unwrap();
        finish(w, &p).unwrap();
        let t = read_numbers(&p).unwrap();
        assert_eq!(t.header, ["a_m", "note, \"quoted\""]);
        assert_eq!(t.column("a_m").unwrap(), [1.5e-3]);
        assert!(t.column("note, \"quoted\"").unwrap()[0].is_nan());
        #[derive(serde::Deserialize)]
        struct Row {
            a_m: f64,
        }
        std::fs::write(&p, "# a comment\na_m,b\n 2.5 ,\"y, z\"\n").unwrap();
        let rows: Vec<Row> = read_records(&p).unwrap();
        assert_eq!(rows[0].a_m, 2.5);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
