//! `replay`: an MCAP recording as numpy arrays (topology, every frame, scalar histories).
use crate::convert::to_py;
use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// A table of `rows` rows of `width` values as a 2-D array.
fn table<'py, T: numpy::Element>(
    py: Python<'py>,
    rows: usize,
    width: usize,
    flat: Vec<T>,
) -> PyResult<Bound<'py, PyAny>> {
    let a = Array2::from_shape_vec((rows, width), flat)
        .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py).into_any())
}

/// Reads a recording: `nodes` (n×2 reference positions, m), `triangles` (t×3),
/// `triangle_block` (t), `blocks` (names), `block_tags`, `crack_elements` (c×4 nodes),
/// `crack_between_blocks` (c, bool), `steps`, `times` (s), `positions` (f×n×2, m),
/// `damage` (f×c), `broken` (f×c, bool), `stress` (f×t×3, Pa; empty if not recorded),
/// `scalars` (name → array over the scalar rows).
#[pyfunction]
pub fn replay(py: Python<'_>, path: PathBuf) -> PyResult<Bound<'_, PyDict>> {
    let rec = py
        .detach(|| fdem::record::read_recording(&path))
        .map_err(|e| to_py(py, e))?;
    let t = &rec.topology;
    let (n, nt, nc, nf) = (
        t.nodes.len(),
        t.triangles.len(),
        t.joints.len(),
        rec.frames.len(),
    );
    let d = PyDict::new(py);
    d.set_item("nodes", table(py, n, 2, t.nodes.concat())?)?;
    d.set_item("triangles", table(py, nt, 3, t.triangles.concat())?)?;
    d.set_item("triangle_block", PyArray1::from_vec(py, t.tri_body.clone()))?;
    d.set_item(
        "blocks",
        t.bodies.iter().map(|b| b.name.clone()).collect::<Vec<_>>(),
    )?;
    d.set_item(
        "block_tags",
        t.bodies.iter().map(|b| b.tag.clone()).collect::<Vec<_>>(),
    )?;
    d.set_item("crack_elements", table(py, nc, 4, t.joints.concat())?)?;
    d.set_item(
        "crack_between_blocks",
        PyArray1::from_vec(py, t.joint_between_blocks.clone()),
    )?;
    let f = &rec.frames;
    d.set_item(
        "steps",
        PyArray1::from_vec(py, f.iter().map(|f| f.step).collect()),
    )?;
    d.set_item(
        "times",
        PyArray1::from_vec(py, f.iter().map(|f| f.time_s).collect()),
    )?;
    let bad = |what: &str| {
        fdem::FdemError::Invalid(format!(
            "{}: a frame's {what} does not match the topology",
            path.display()
        ))
    };
    let mut x = Vec::with_capacity(nf * n * 2);
    let mut damage = Vec::with_capacity(nf * nc);
    let mut broken = vec![false; nf * nc];
    let with_stress = f.iter().all(|f| f.stress_pa.len() == 3 * nt) && nf > 0;
    let mut stress = Vec::with_capacity(if with_stress { nf * nt * 3 } else { 0 });
    for (k, fr) in f.iter().enumerate() {
        if fr.x_m.len() != 2 * n {
            return Err(to_py(py, bad("positions")));
        }
        if fr.damage.len() != nc {
            return Err(to_py(py, bad("damage")));
        }
        x.extend_from_slice(&fr.x_m);
        damage.extend_from_slice(&fr.damage);
        for &j in &fr.broken {
            if j >= nc {
                return Err(to_py(py, bad("broken crack elements")));
            }
            broken[k * nc + j] = true;
        }
        if with_stress {
            stress.extend_from_slice(&fr.stress_pa);
        }
    }
    let cube = |a: usize, b: usize, c: usize, v: Vec<f32>| -> PyResult<Bound<'_, PyAny>> {
        Ok(Array3::from_shape_vec((a, b, c), v)
            .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?
            .into_pyarray(py)
            .into_any())
    };
    d.set_item("positions", cube(nf, n, 2, x)?)?;
    d.set_item("damage", table(py, nf, nc, damage)?)?;
    d.set_item("broken", table(py, nf, nc, broken)?)?;
    let nfs = if with_stress { nf } else { 0 };
    d.set_item("stress", cube(nfs, nt, 3, stress)?)?;
    let scalars = PyDict::new(py);
    for name in &rec.columns {
        if let Some(c) = rec.column(name) {
            scalars.set_item(name, PyArray1::from_vec(py, c))?;
        }
    }
    d.set_item("scalars", scalars)?;
    Ok(d)
}
