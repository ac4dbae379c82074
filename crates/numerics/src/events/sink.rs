//! Where the driver puts a run's samples: the record, its rows staged and appended
//! column-wise in blocks so that a sample costs no capacity check per value; or a
//! caller's [`Record`], which reduces them as they come.
//!
//! The driver hands each step's samples over in one call through `dyn Take`, so that it
//! is compiled once for a model whatever takes its samples, while each taker has the
//! sample loop with its own work inlined.

use super::{Model, PhaseCode, Record};
use crate::ode::{DenseStep, Sampled};
use crate::series::Series;

/// Where the next sample is: its index, its time `next_t` = index / rate [s] (kept so
/// that a sample costs one division), and the record's length.
pub(super) struct Cursor {
    pub(super) next: usize,
    pub(super) next_t: f64,
    pub(super) n_total: usize,
    pub(super) sample_rate_hz: f64,
}

impl Cursor {
    /// The time of sample `k` [s].
    #[inline(always)]
    pub(super) fn time(&self, k: usize) -> f64 {
        k as f64 / self.sample_rate_hz
    }
}

/// What the driver hands a run's samples to.
pub(super) trait Take<M: Model + ?Sized> {
    /// The sample at `t` [s] of the state `y` in `phase`.
    fn push(&mut self, phase: M::Phase, t: f64, y: &[f64]);
    /// The samples at the cursor's times up to `end` [s] of `step`'s dense output, in
    /// `phase` (`buf` the state's room). Provided, so that each taker gets the loop with
    /// its own [`Take::push`] inlined.
    fn step(
        &mut self,
        step: &DenseStep<'_>,
        phase: M::Phase,
        cursor: &mut Cursor,
        end: f64,
        buf: &mut [f64],
    ) {
        let rate = cursor.sample_rate_hz;
        step.samples(
            &mut cursor.next,
            &mut cursor.next_t,
            cursor.n_total,
            end,
            |k| k as f64 / rate,
            buf,
            &mut InPhase::<Self, M> { take: self, phase },
        );
    }
    /// The run's series: the record, or its columns with no rows.
    fn finish(&mut self) -> Series<M::Column>;
}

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

    #[cold]
    #[inline(never)]
    fn flush(&mut self) {
        let width = self.n_out + 2;
        self.series
            .push_rows(&self.staged[..self.rows * width], width);
        self.rows = 0;
    }
}

impl<M: Model + ?Sized> Take<M> for Sink<'_, M> {
    /// One sample's row, inlined into the driver's sample loop, with the append out of
    /// line and marked cold (callgrind on the stability map: README, performance).
    #[inline(always)]
    fn push(&mut self, phase: M::Phase, t: f64, y: &[f64]) {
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

    fn finish(&mut self) -> Series<M::Column> {
        self.flush();
        std::mem::replace(&mut self.series, Series::with_columns(Vec::new(), 0))
    }
}

/// The samples handed on to a caller's [`Record`]; the run's series keeps the model's
/// columns and no rows.
pub(super) struct Forward<'r, R, C> {
    pub(super) record: &'r mut R,
    pub(super) columns: Vec<C>,
}

impl<M: Model + ?Sized, R: Record<M>> Take<M> for Forward<'_, R, M::Column> {
    #[inline(always)]
    fn push(&mut self, phase: M::Phase, t: f64, y: &[f64]) {
        self.record.sample(phase, t, y);
    }

    fn finish(&mut self) -> Series<M::Column> {
        Series::with_columns(std::mem::take(&mut self.columns), 0)
    }
}

/// The samples of one phase handed to a taker ([`crate::ode::DenseStep::samples`]).
struct InPhase<'s, T: ?Sized, M: Model + ?Sized> {
    take: &'s mut T,
    phase: M::Phase,
}

impl<T: Take<M> + ?Sized, M: Model + ?Sized> Sampled for InPhase<'_, T, M> {
    #[inline(always)]
    fn sample(&mut self, t: f64, y: &[f64]) {
        self.take.push(self.phase, t, y);
    }
}
