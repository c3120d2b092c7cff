//! Block outlines (exact predicates, lyon paths) and their triangulation into CST meshes.
pub mod curves;
mod merge;
mod mesh;
mod overlap;
mod polygon;

pub use merge::merge_pieces;
pub use mesh::{mesh_group, mesh_polygon, min_angle_deg, MeshError, MeshPiece, Mesher};
pub use overlap::{interiors_overlap, place, Place};
pub use polygon::{bounds, Polygon};
