//! The one integration-test binary of the core crate (STYLE.md): one module per subject.
//!
//! Ground truth throughout is the paper's Definition 2 evaluated directly (`support`), never
//! the crate's own conflict functions. Every random test runs with a fixed, named seed.
//!
//! Every crate of the workspace has this layout: `tests/all/main.rs` and its modules beside
//! it, one test binary (cargo builds each `tests/*.rs` and `tests/*/main.rs` as its own).

mod support;

mod bound;
mod closest_approach;
mod cone_membership;
mod control_function;
mod gammas;
mod hot_path;
mod live;
mod monitor;
mod robustness;
mod symmetry;
mod validation;
