//! Test helpers shared by the integration tests (each test file includes what it uses).
#![allow(dead_code)] // each test crate uses part of it

pub mod block;
pub mod invariants;
pub mod rk4;
