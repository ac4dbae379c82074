//! brakevib's view: [`study::Results`] into pixels and words.
//!
//! **Rule of this layer:** it draws and describes what the results hold, and never
//! calls a solver. Every figure is drawn on any plotters `DrawingBackend` (SVG in the
//! native tests, a canvas in the page); the page's state — which view, which time
//! window, which tour step — is pure data here, parsed from and written to the URL,
//! so it is tested natively.

pub mod figures;
pub mod kit;
pub mod motion;
pub mod page;
pub mod readouts;
pub mod tour;
pub mod views;
pub mod words;
pub mod zoom;

pub use {numerics, physics, study};
