//! `fdem replay`: summaries, scalar CSV and pictures from a recording.
use fdem::record::{read_recording, render_frame_with, Recording, Render};
use fdem::{FdemError, Result};
use std::path::{Path, PathBuf};

/// Frame index for one `--at` item: `18mm`/`0.02m` (first displacement channel),
/// `0.05s`/`30ms` (time) or a bare integer (step).
fn frame_at(rec: &Recording, item: &str) -> Result<usize> {
    let item = item.trim();
    let bad = || {
        FdemError::Invalid(format!(
            "--at `{item}`: use 18mm, 0.02m, 30ms, 0.05s or a step number"
        ))
    };
    let nearest = |key: &dyn Fn(&fdem::record::RecordedFrame) -> f64, target: f64| {
        (0..rec.frames.len())
            .min_by(|&a, &b| {
                (key(&rec.frames[a]) - target)
                    .abs()
                    .total_cmp(&(key(&rec.frames[b]) - target).abs())
            })
            .unwrap()
    };
    let num = |s: &str| s.parse::<f64>().map_err(|_| bad());
    if let Some(v) = item
        .strip_suffix("mm")
        .map(num)
        .or_else(|| item.strip_suffix("ms").map(num).map(|r| r.map(|v| -v)))
    {
        let v = v?;
        if item.ends_with("ms") {
            return Ok(nearest(&|f| f.time_s, -v * 1e-3));
        }
        return displacement_frame(rec, v * 1e-3);
    }
    if let Some(v) = item.strip_suffix('m') {
        return displacement_frame(rec, num(v)?);
    }
    if let Some(v) = item.strip_suffix('s') {
        return Ok(nearest(&|f| f.time_s, num(v)?));
    }
    let step: u64 = item.parse().map_err(|_| bad())?;
    Ok(nearest(&|f| f.step as f64, step as f64))
}

/// The frame whose step is nearest the curve row where the first `displacement*`
/// channel is closest to `target` (m).
fn displacement_frame(rec: &Recording, target: f64) -> Result<usize> {
    let col = rec
        .columns
        .iter()
        .position(|c| c.starts_with("displacement"))
        .ok_or_else(|| {
            FdemError::Invalid(
                "the recording has no displacement channel: use a time or a step with --at".into(),
            )
        })?;
    rec.frame_where(col, target)
        .ok_or_else(|| FdemError::Invalid("the recording has no rows".into()))
}

/// `--magnify` and `--colour` as a [`Render`]; bad values are refused by name.
pub fn look(magnify: f64, colour: &str) -> Result<Render> {
    if !(magnify > 0.0 && magnify.is_finite()) {
        return Err(FdemError::Invalid(format!(
            "--magnify {magnify}: must be positive"
        )));
    }
    let colour = fdem::record::Colour::from_name(colour).ok_or_else(|| {
        FdemError::Invalid(format!(
            "--colour {colour}: use blocks, displacement, velocity or fidelity"
        ))
    })?;
    Ok(Render { magnify, colour })
}

/// What `fdem replay` writes.
pub struct Outputs {
    pub csv: Option<PathBuf>,
    pub png: Option<PathBuf>,
    pub vtk: Option<PathBuf>,
    pub rrd: Option<PathBuf>,
}

pub fn run(file: &Path, summary: bool, o: Outputs, at: Option<String>, look: Render) -> Result<()> {
    let Outputs { csv, png, vtk, rrd } = o;
    let rec = read_recording(file)?;
    if let Some(path) = &rrd {
        #[cfg(feature = "rerun")]
        {
            fdem::record::convert_to_rrd(&rec, path)?;
            println!(
                "wrote {} frames and {} rows to {}",
                rec.frames.len(),
                rec.rows.len(),
                path.display()
            );
        }
        #[cfg(not(feature = "rerun"))]
        return Err(FdemError::Invalid(format!(
            "{}: this fdem was built without the `rerun` feature",
            path.display()
        )));
    }
    if let Some(dir) = &vtk {
        fdem::record::write_vtk(&rec, dir)?;
        println!(
            "wrote {} frames to {}",
            rec.frames.len(),
            dir.join("series.pvd").display()
        );
    }
    if summary || (csv.is_none() && png.is_none() && vtk.is_none() && rrd.is_none()) {
        let (t0, t1) = (
            rec.frames.first().map_or(0.0, |f| f.time_s),
            rec.frames.last().map_or(0.0, |f| f.time_s),
        );
        println!(
            "{}: {} nodes, {} triangles, {} crack elements",
            file.display(),
            rec.topology.nodes.len(),
            rec.topology.triangles.len(),
            rec.topology.joints.len()
        );
        println!(
            "frames {}, rows {}, time {t0:.6} s to {t1:.6} s",
            rec.frames.len(),
            rec.rows.len()
        );
        for (i, c) in rec.columns.iter().enumerate() {
            let peak =
                rec.rows
                    .iter()
                    .map(|r| r[i])
                    .fold(0.0_f64, |a, b| if b.abs() > a.abs() { b } else { a });
            println!("peak {c}: {peak:.6e}");
        }
    }
    if let Some(path) = csv {
        use fdem::output::table;
        let mut w = table::writer(&path)?;
        table::write_row(&mut w, &path, &rec.columns)?;
        for r in &rec.rows {
            table::write_row(&mut w, &path, r.iter().map(|v| format!("{v:.9e}")))?;
        }
        table::finish(w, &path)?;
    }
    if let Some(dir) = png {
        if rec.frames.is_empty() {
            return Err(FdemError::Invalid(format!(
                "{}: no frames to draw",
                file.display()
            )));
        }
        std::fs::create_dir_all(&dir).map_err(|source| FdemError::Io {
            path: dir.display().to_string(),
            source,
        })?;
        let items: Vec<String> = at
            .map(|a| a.split(',').map(str::to_string).collect())
            .unwrap_or_else(|| vec![rec.frames.last().unwrap().step.to_string()]);
        for item in items {
            let k = frame_at(&rec, &item)?;
            let path = dir.join(format!("frame_{:08}.png", rec.frames[k].step));
            render_frame_with(&rec, k, &path, look)?;
            println!("{item}: step {} → {}", rec.frames[k].step, path.display());
        }
    }
    Ok(())
}
