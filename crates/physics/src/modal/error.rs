//! The modal stage's failures, in the rod's own terms.

use numerics::error::EigenError;
use thiserror::Error;

/// The modal analysis could not be done.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModalError {
    /// No free degree of freedom remains after the supports.
    #[error(
        "{boundary} with {elements} element(s) leaves no free degree of freedom: use more elements"
    )]
    NoFreeDof {
        /// Boundary name.
        boundary: &'static str,
        /// Element count.
        elements: u32,
    },
    /// An eigen-solver failed (a matrix not positive definite: a loaded rod past its
    /// buckling load, or a degenerate mesh).
    #[error(transparent)]
    Eigen(#[from] EigenError),
    /// A field of the solid model's input is out of range.
    #[error("{field} = {value} is out of range: it must be {range}")]
    SolidOutOfRange {
        /// Field name with unit suffix (e.g. `mesh_mm`, `segments[1].diameter_mm`).
        field: String,
        /// The value given.
        value: f64,
        /// Allowed range with unit.
        range: String,
    },
    /// The solid model covers the beam's modes (to say which it confirms), and the
    /// beam's highest lies beyond the range the solid may search.
    #[error("the beam's highest mode is at {beam_top_hz:.0} Hz; the solid model, which covers the beam's modes to confirm them, searches up to {max_hz:.0} Hz at most, and a rod this short or stiff lies beyond it")]
    SolidBeyondBeam {
        /// The beam's highest mode [Hz].
        beam_top_hz: f64,
        /// The solid's largest search limit [Hz].
        max_hz: f64,
    },
    /// The solid mesh would need too much memory.
    #[error("a {mesh_mm} mm mesh needs about {entries} stored entries per matrix, more than the {limit} allowed: raise mesh_mm [mm]")]
    SolidTooLarge {
        /// Estimated profile entries of one matrix.
        entries: usize,
        /// The limit.
        limit: usize,
        /// Element size asked for [mm].
        mesh_mm: f64,
    },
    /// The solid stage, with its convergence series, would store more than one run may.
    #[error("the solid model at mesh_mm = {mesh_mm} mm needs about {entries} stored entries per matrix, more than the {limit} one run may take: raise mesh_mm [mm] or shorten the rod")]
    SolidTooCostly {
        /// Estimated profile entries of one matrix.
        entries: usize,
        /// The limit.
        limit: usize,
        /// Element size asked for [mm].
        mesh_mm: f64,
    },
    /// The solid model failed (beside a beam analysis that did not).
    #[error("the solid model: {source}")]
    Solid {
        /// The solid's own failure.
        source: Box<ModalError>,
    },
    /// One harmonic's eigenproblem failed.
    #[error("harmonic {harmonic}: {source}")]
    SolidHarmonic {
        /// Harmonic n.
        harmonic: u32,
        /// The eigen-solver's failure.
        source: EigenError,
    },
}
