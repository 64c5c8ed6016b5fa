//! Integration tests of the simulator: the paper's claims, the theorems as properties of
//! whole runs, and the determinism contract.

mod allocation;
mod common;
mod continuous;
mod determinism;
mod generators;
mod live;
mod metrics;
mod monitor;
mod paper;
mod robustness;
mod sensing;
mod theorems;
