//! brakevib: friction-induced vibration of a railway tread brake, after
//! N. Kunla, A. Suebsomran, "An investigation on the friction-induced vibration in train
//! brake blocks on slack adjuster compensator", *Sound & Vibration* 60(1) 3813, 2026.
//!
//! The chain, one module per stage:
//!
//! ```text
//! brake ─► stopping ─► friction ─► block (ode) ─► spectrum ─┐
//!                                                            ├─► resonance
//!                                   modal (compensator) ─────┘
//! ```
//! A [`Scenario`] goes in, [`Results`] come out ([`run`] or an [`Engine`] that keeps
//! FFT plans and the modal results between runs):
//!
//! ```
//! let mut s = brakevib::Scenario::preset("paper-cast-iron")?;
//! s.set("elements", "80")?; // any key, as on the CLI: KEY=VALUE text, checked
//! let r = brakevib::run(&s)?;
//! // The paper's 0.3531 Hz is the raw spectrum's first bin, 1/T:
//! assert!(r.response.raw_peak_in_first_bin);
//! assert!((r.response.raw_peak_hz - 1.0 / 2.832).abs() < 1e-9);
//! // The block rings at its own frequency, √(k/m)/2π:
//! assert!((r.response.peak_hz.unwrap() - r.response.natural_frequency_hz).abs() < 0.5);
//! # Ok::<(), brakevib::Error>(())
//! ```
//!
//! The physics modules have no web dependency; the browser app lives in `web`
//! (wasm32 only) and the CLI in `src/cli.rs`.

pub mod bench;
pub mod block;
pub mod brake;
pub mod chain;
pub mod choice;
pub mod describe;
pub mod error;
pub mod friction;
pub mod inputs;
pub mod map;
pub mod modal;
pub mod mode_coupling;
pub mod models;
pub mod ode;
pub mod page;
pub mod paper;
pub mod plots;
pub mod resonance;
pub mod results;
pub mod scenario;
pub mod spectrogram;
pub mod spectrum;
pub mod stability;
pub mod stopping;
pub mod study;
pub mod tour;
pub mod zoom;

#[cfg(target_arch = "wasm32")]
pub mod web;

pub use chain::{run, setup, Engine, Setup, StageTimes};
pub use error::Error;
pub use results::{Computed, Response, Results};
pub use scenario::Scenario;
