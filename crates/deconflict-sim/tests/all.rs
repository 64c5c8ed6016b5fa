//! Integration tests of the simulator: the paper's claims, the theorems as properties of
//! whole runs, and the determinism contract.

mod common;
mod determinism;
mod paper;
mod theorems;
