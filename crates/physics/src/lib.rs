//! brakevib's physics: one module per stage of the chain, after N. Kunla and
//! A. Suebsomran, *Sound & Vibration* 60(1) 3813, 2026, and the friction-induced
//! vibration beyond it.
//!
//! **Rule of this layer:** physics knows no key. Each stage takes its own typed
//! input, validates it with an error of its own that names its own fields, and
//! returns a typed output; the study layer above builds the inputs from a scenario.
//! Units are in every name (`stiffness_n_m`) or doc. Nothing here draws or parses.
//!
//! ```text
//! brake ─► stopping ─► friction ─► block (oscillator, stability, ring-down) ─► spectrum ─┐
//!                                   mode coupling                                       ├─► resonance
//!                                   modal (the compensator rod: beam, solid) ───────────┘
//! ```
//!
//! | module | what |
//! |---|---|
//! | [`brake`] | rigging forces, Eqs. (1)–(7) |
//! | [`stopping`] | deceleration, stopping time and distance, Table 4 |
//! | [`friction`] | Karwatzki's and Stribeck's laws μ(v), their slopes |
//! | [`wheel`] | the tread's motion: a braked wheel or a belt |
//! | [`contact`] | slip, stick and separation; the records' columns |
//! | [`cycle`] | the block on a belt: steady sliding, periodic orbits and their multipliers, the Hopf point, continuation |
//! | [`block`] | the block of Eq. (8): its parameters, the stick–slip oscillator, the stability of sliding, the ring-down |
//! | [`mode_coupling`] | Hoffmann et al.'s two-degree-of-freedom model, linear and nonlinear |
//! | [`modal`] | the compensator rod: beam and solid models, buckling, the block at its tip |
//! | [`resonance`] | excitations against the modes they can drive |
//! | [`choice`] | the names of the physics' own choices (boundary, theory, …) |

pub mod block;
pub mod brake;
pub mod choice;
pub mod contact;
pub mod cycle;
pub mod friction;
pub mod modal;
pub mod mode_coupling;
pub mod resonance;
pub mod stopping;
pub mod wheel;

pub use numerics;
