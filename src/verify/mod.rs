//! Checks of the dynamics against closed forms (rocking, sliding, waves, damping,
//! arches) and the page that reports them (`fdem verify`).
pub mod arch;
mod arch_page;
pub mod chart;
pub mod damping;
pub mod housner;
pub mod limit;
pub mod newmark;
mod page;
pub mod rocking;
mod rocking_page;
mod scene;
pub mod sliding;
mod sliding_page;
pub mod statics;
mod statics_page;
pub mod waves;
mod waves_page;

pub use housner::Block;
pub use page::{run, Check, Section, CHECKS};
pub use rocking::{RockingCase, RockingOutcome};
