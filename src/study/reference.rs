//! The reference peaks the validation compares with (`tests/data/validation_peaks.csv`).
use crate::Result;
use std::path::Path;

/// A reference peak of one wall, with the band it is known to and where it comes from.
#[derive(Clone, Debug, PartialEq, serde::Deserialize)]
pub struct Reference {
    pub wall: String,
    pub source: String,
    #[serde(rename = "peak_kN")]
    pub peak: f64,
    #[serde(rename = "low_kN")]
    pub low: f64,
    #[serde(rename = "high_kN")]
    pub high: f64,
    /// How certain the value is, in words.
    #[serde(rename = "reliability")]
    pub note: String,
}

/// Reads the reference table: `#` lines are comments, cells are trimmed; an error names
/// the file and the record.
pub fn references(path: &Path) -> Result<Vec<Reference>> {
    crate::output::table::read_records(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shipped table: the test peaks of the paper's walls, each inside its own band.
    #[test]
    fn shipped_references_hold_the_test_peaks() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/validation_peaks.csv");
        let refs = references(&path).unwrap();
        let find = |wall: &str, source: &str| {
            refs.iter()
                .find(|r| r.wall == wall && r.source == source)
                .unwrap_or_else(|| panic!("no {wall} {source} row"))
        };
        assert_eq!(find("J4D", "experiment").peak, 50.0);
        assert_eq!(find("J7D", "experiment").peak, 145.0);
        for r in &refs {
            assert!(r.low <= r.peak && r.peak <= r.high, "{r:?}");
            assert!(
                !r.note.is_empty(),
                "{} {} has no reliability note",
                r.wall,
                r.source
            );
        }
    }

    #[test]
    fn comments_quotes_and_bad_rows() {
        let dir = std::env::temp_dir().join(format!("fdem-ref-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let good = dir.join("good.csv");
        std::fs::write(
            &good,
            "# a comment\nwall,source,peak_kN,low_kN,high_kN,reliability\n X , test , 12.5, 10, 15,\"quoted, with a comma\"\n",
        )
        .unwrap();
        let r = references(&good).unwrap();
        assert_eq!(r.len(), 1);
        assert_eq!(
            (r[0].wall.as_str(), r[0].peak, r[0].high),
            ("X", 12.5, 15.0)
        );
        assert_eq!(r[0].note, "quoted, with a comma");
        let bad = dir.join("bad.csv");
        std::fs::write(
            &bad,
            "wall,source,peak_kN,low_kN,high_kN,reliability\nX,test,lots,1,2,n\n",
        )
        .unwrap();
        let e = references(&bad).unwrap_err().to_string();
        assert!(e.contains("bad.csv"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
