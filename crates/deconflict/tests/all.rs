//! The one integration-test binary of the core crate (STYLE.md): one module per subject.
//!
//! Ground truth throughout is the paper's Definition 2 evaluated directly (`support`), never
//! the crate's own conflict functions. Every random test runs with a fixed, named seed.
//!
//! The modules live in `tests/all/` rather than next to this file: cargo builds every
//! `tests/*.rs` as a separate test binary, and the modules are not standalone crates.

#[path = "all/support.rs"]
mod support;

#[path = "all/bound.rs"]
mod bound;
#[path = "all/closest_approach.rs"]
mod closest_approach;
#[path = "all/cone_membership.rs"]
mod cone_membership;
#[path = "all/control_function.rs"]
mod control_function;
#[path = "all/gammas.rs"]
mod gammas;
#[path = "all/hot_path.rs"]
mod hot_path;
#[path = "all/live.rs"]
mod live;
#[path = "all/robustness.rs"]
mod robustness;
#[path = "all/symmetry.rs"]
mod symmetry;
#[path = "all/validation.rs"]
mod validation;
