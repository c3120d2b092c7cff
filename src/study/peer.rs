//! An independent code's J4D curves: OOFEM with Lourenço's interface model
//! (`tests/data/peer-oofem-j4d/`, its README has the provenance and the parameters).
use crate::output::Curve;
use crate::Result;
use std::path::Path;

/// The peer's three runs, as (displacement mm, force kN) curves.
pub struct Peer {
    /// The vertical load held constant (fdem's `vertical: "free"`).
    pub free: Vec<(f64, f64)>,
    /// The beam's vertical motion frozen after the pre-compression (the test's restraint).
    pub held: Vec<(f64, f64)>,
    /// Held, with the units' potential cracks kept closed.
    pub held_uncracked: Vec<(f64, f64)>,
}

/// The folder of the peer data in the repository.
pub const PEER_DIR: &str = "tests/data/peer-oofem-j4d";

fn read(path: &Path) -> Result<Vec<(f64, f64)>> {
    let t = crate::output::table::read_numbers(path)?;
    let col = |name: &str| {
        t.column(name).ok_or_else(|| {
            crate::FdemError::Invalid(format!("{}: no column `{name}`", path.display()))
        })
    };
    let (d, f) = (col("displacement_mm")?, col("force_kN")?);
    Ok(d.into_iter().zip(f).collect())
}

/// The largest force and where it is (kN, mm).
pub fn peak(c: &[(f64, f64)]) -> (f64, f64) {
    c.iter().fold(
        (0.0, 0.0),
        |best, &(d, f)| if f > best.0 { (f, d) } else { best },
    )
}

impl Peer {
    pub fn load(root: &Path) -> Result<Self> {
        let dir = root.join(PEER_DIR);
        Ok(Peer {
            free: read(&dir.join("free_set_L.csv"))?,
            held: read(&dir.join("held_set_L.csv"))?,
            held_uncracked: read(&dir.join("held_set_L_units_uncracked.csv"))?,
        })
    }

    /// The three curves for the J4D chart.
    pub fn curves(&self) -> Vec<Curve> {
        vec![
            (
                "OOFEM (peer, Lourenço's set): top free".into(),
                self.free.clone(),
            ),
            (
                "OOFEM: held, units uncracked".into(),
                self.held_uncracked.clone(),
            ),
            ("OOFEM: held (stops converging)".into(), self.held.clone()),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shipped peer data: the peaks its README states.
    #[test]
    fn peer_peaks_are_those_of_its_readme() {
        let p = Peer::load(Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap();
        let (f, d) = peak(&p.free);
        assert!(
            (f - 32.8).abs() < 0.05 && (d - 0.88).abs() < 0.05,
            "{f} {d}"
        );
        let (f, d) = peak(&p.held_uncracked);
        assert!((f - 73.1).abs() < 0.05 && (d - 4.8).abs() < 0.1, "{f} {d}");
        let last = *p.held.last().unwrap();
        assert!(
            (last.1 - 50.5).abs() < 0.05 && (last.0 - 1.17).abs() < 0.01,
            "{last:?}"
        );
    }
}
