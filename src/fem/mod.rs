//! Constant-strain triangles: co-rotational kinematics, orthotropic elasticity and crushing.
mod compression;
mod cst;
mod hill;
mod orthotropic;
mod prism;

pub use compression::{CompressionCurve, CompressionSpec};
pub use cst::{cst_forces, cst_reference, global_stress, CstOutput, CstReference};
pub use hill::{HillCompression, HillSpec, PlasticState};
pub use orthotropic::{principal_stresses, Orthotropic};
pub use prism::{stress_path, PathPoint, Prism};
