//! brakevib's numerics: maths only.
//!
//! **Rule of this layer:** no scenario, no key names, no units beyond SI. Every item
//! here is a method with its equations and references, checked in its own tests
//! against closed forms, published reference runs or a naive oracle; the physics
//! layer above calls it with its own models.
//!
//! | module | what |
//! |---|---|
//! | [`ode`] | Dormand–Prince 5(4), Hairer's step control and dense output |
//! | [`events`] | the event driver: piecewise-smooth models with phases, events located on the dense output, restarts |
//! | [`series`] | uniformly sampled records with typed columns |
//! | [`reference`] | the first block integrator, kept as the driver's reference (as RustFFT keeps `Dft`) |
//! | [`eigen`] | banded and dense symmetric generalized eigenproblems, subspace iteration, buckling |
//! | [`skyline`] | profile matrices, LDLᵀ with the Sturm count, shift-invert Lanczos |
//! | [`spectrum`] | single-sided amplitude spectra: the raw reading and the analysed one |
//! | [`stft`] | the short-time Fourier transform and its ridge |
//! | [`quadrature`] | adaptive Simpson, golden-section maximum |
//! | [`interp`] | monotone piecewise-cubic interpolation (Fritsch–Carlson) |
//! | [`grid`] | a function over a two-parameter grid: in parallel natively, resumably in slices |
//! | [`error`] | each method's failures, in its own terms |

pub mod eigen;
pub mod error;
pub mod events;
pub mod grid;
pub mod interp;
pub mod ode;
pub mod quadrature;
pub mod reference;
pub mod series;
pub mod skyline;
pub mod spectrum;
pub mod stft;
