//! The record being written by the driver: rows staged and appended column-wise in
//! blocks, so that a sample costs no capacity check per value.

use super::{Model, PhaseCode};
use crate::ode::Sampled;
use crate::series::Series;

/// Rows staged before they are written, column by column, into the record.
pub(super) const SINK_ROWS: usize = 256;

/// The record being written: each sample's row (time, the model's columns, the phase
/// code) is staged, and every [`SINK_ROWS`] rows are appended to the columns in one
/// pass each, without a capacity check per value.
pub(super) struct Sink<'m, M: Model + ?Sized> {
    model: &'m M,
    series: Series<M::Column>,
    /// Room for [`SINK_ROWS`] rows, of which the first `rows` are staged.
    staged: Vec<f64>,
    rows: usize,
    n_out: usize,
}

impl<'m, M: Model + ?Sized> Sink<'m, M> {
    /// A sink writing rows of time, the model's `n_out` columns and the phase code into
    /// `series`.
    pub(super) fn new(model: &'m M, series: Series<M::Column>, n_out: usize) -> Self {
        Sink {
            model,
            series,
            staged: vec![0.0; SINK_ROWS * (n_out + 2)],
            rows: 0,
            n_out,
        }
    }

    /// One sample's row, inlined into the driver's sample loop, with the append out of
    /// line and marked cold (callgrind on the stability map: README, performance).
    #[inline(always)]
    pub(super) fn push(&mut self, phase: M::Phase, t: f64, y: &[f64]) {
        let width = self.n_out + 2;
        let base = self.rows * width;
        let row = &mut self.staged[base..base + width];
        row[0] = t;
        self.model.output(phase, t, y, &mut row[1..=self.n_out]);
        row[self.n_out + 1] = phase.code();
        self.rows += 1;
        if self.rows == SINK_ROWS {
            self.flush();
        }
    }

    #[cold]
    #[inline(never)]
    fn flush(&mut self) {
        let width = self.n_out + 2;
        self.series
            .push_rows(&self.staged[..self.rows * width], width);
        self.rows = 0;
    }

    pub(super) fn finish(mut self) -> Series<M::Column> {
        self.flush();
        self.series
    }
}

/// A sink taking the samples of one phase ([`crate::ode::DenseStep::samples`]).
pub(super) struct InPhase<'s, 'm, M: Model + ?Sized>(pub &'s mut Sink<'m, M>, pub M::Phase);

impl<M: Model + ?Sized> Sampled for InPhase<'_, '_, M> {
    #[inline(always)]
    fn sample(&mut self, t: f64, y: &[f64]) {
        self.0.push(self.1, t, y);
    }
}
