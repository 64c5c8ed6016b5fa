//! Integration tests of the evaluation: campaigns against their golden results, sharding,
//! resuming and merging, and every committed campaign file.

mod compare;
mod encounters;
mod methods;
mod sensing;
