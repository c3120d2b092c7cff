//! Physics tests: every mechanism against a closed form.
mod physics {
    pub mod common;
    mod compression;
    mod contact;
    mod crack;
    mod dynamics;
    mod elastic;
    mod fidelity;
    mod stability;
}
