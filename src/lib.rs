//! brakevib: friction-induced vibration of a railway tread brake, after
//! N. Kunla, A. Suebsomran, "An investigation on the friction-induced vibration in train
//! brake blocks on slack adjuster compensator", *Sound & Vibration* 60(1) 3813, 2026.
//!
//! This is the app, the top of the house: the web page (`web`, wasm32 only: leptos
//! signals, the DOM and canvases, nothing else) and, in the binary, the command line.
//! Everything it shows comes from the layers below, whose dependencies point down only:
//!
//! ```text
//! app (this crate: web/, cli.rs)
//!  └─ view      Results → figures, words, the page's state; never a solver
//!      └─ study     the Scenario and its keys, the engine, results, the paper's notes, maps
//!          └─ physics   brake, stopping, friction, block, mode coupling, modal, resonance
//!              └─ numerics  DOPRI5 and the event driver, eigen-solvers, spectra, quadrature
//! ```

pub use {numerics, physics, study, view};

pub mod bench;

#[cfg(target_arch = "wasm32")]
pub mod web;
