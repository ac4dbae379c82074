//! brakevib's study layer: a [`Scenario`] in, [`Results`] out.
//!
//! **Rule of this layer:** it is the only one that knows the scenario and its keys.
//! The key table ([`scenario::KEYS`]) drives the CLI, the URL, the sliders and the
//! property tests; [`inputs`] builds each stage's typed input from a scenario, once;
//! the [`Engine`] runs the physics and keeps what it can reuse; [`cycles`] continues
//! the steady states in a key; [`paper`] sets the
//! paper's numbers beside the chain's and writes the notes; [`map`] and [`bench`] are
//! studies over many runs. Errors name the key to change ([`Error::keys`]).
//!
//! ```
//! let mut s = brakevib_study::Scenario::preset("paper-cast-iron")?;
//! s.set("elements", "80")?; // any key, as on the CLI: KEY=VALUE text, checked
//! let r = brakevib_study::run(&s)?;
//! // The paper's 0.3531 Hz is the raw spectrum's first bin, 1/T:
//! assert!(r.response.raw_peak_in_first_bin);
//! assert!((r.response.raw_peak_hz - 1.0 / 2.832).abs() < 1e-9);
//! // The block rings at its own frequency, √(k/m)/2π:
//! assert!((r.response.peak_hz.unwrap() - r.response.natural_frequency_hz).abs() < 0.5);
//! # Ok::<(), brakevib_study::Error>(())
//! ```

pub mod bench;
pub mod cycles;
pub mod engine;
pub mod error;
pub mod inputs;
pub mod map;
pub mod paper;
pub mod results;
pub mod scenario;

pub use engine::{run, setup, Engine, Setup, StageTimes};
pub use error::Error;
pub use results::{Computed, Response, Results};
pub use scenario::Scenario;
pub use {numerics, physics};
