//! Two-parameter maps: a function evaluated on an nx × ny grid of cells, in parallel
//! natively and in budgeted chunks in the browser.
//!
//! ```text
//! cell (ix, iy),  0 ≤ ix < nx,  0 ≤ iy < ny        index i = iy · nx + ix   (row-major, y outer)
//! result[i] = f(ix, iy)
//! linspace(lo, hi, n)_j = lo + (hi − lo) · j/(n − 1),  j = 0 … n−1   (last = hi exactly; n = 1: lo)
//! ```
//! [`grid`] evaluates all cells at once: natively with rayon [1] (a chunk of cells at a
//! time, in parallel; the results keep their order), on wasm32 one cell after another,
//! as the page has one thread. It calls `progress(done, total)` on the calling thread
//! after each chunk, with `done` rising and reaching `total` exactly once, last.
//!
//! [`GridJob`] does the same work resumably: each [`GridJob::step`] evaluates at most
//! `budget_cells` cells in order and returns, so a page can run a few cells per
//! animation frame and stay responsive. Stepping to the end gives the same results as
//! [`grid`] (the cells are independent, so their order of evaluation cannot matter).
//! [`Handout`] hands a grid's cells out in chunks to workers that answer in any order;
//! [`workers_for`] says how many workers a machine's cores take.
//!
//! References:
//! 1. rayon, data-parallelism library for Rust: `IndexedParallelIterator` and
//!    `ParallelExtend for Vec` (order-preserving collection).

mod handout;
pub use handout::{workers_for, Handout};

/// How many progress reports [`grid`] aims at over a whole grid.
pub const PROGRESS_STEPS: usize = 100;

/// `n` evenly spaced values from `lo` to `hi` inclusive (see the module doc); `n` = 1
/// gives `[lo]`, `n` = 0 nothing. The values carry the unit of `lo` and `hi`.
pub fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    match n {
        0 => Vec::new(),
        1 => vec![lo],
        _ => {
            let step = (hi - lo) / (n - 1) as f64;
            (0..n)
                .map(|j| if j + 1 == n { hi } else { lo + step * j as f64 })
                .collect()
        }
    }
}

/// Cells per chunk: about [`PROGRESS_STEPS`] reports, and natively enough cells per
/// chunk to keep every thread busy.
fn chunk_cells(total: usize) -> usize {
    let per_step = total.div_ceil(PROGRESS_STEPS).max(1);
    #[cfg(not(target_arch = "wasm32"))]
    {
        per_step.max(4 * rayon::current_num_threads())
    }
    #[cfg(target_arch = "wasm32")]
    {
        per_step
    }
}

/// `f(ix, iy)` on every cell of an `nx` × `ny` grid, row-major with y outer (see the
/// module doc). `progress(done, total)` [cells] is called after each chunk, in order,
/// ending with `done == total` (once, also for an empty grid: `(0, 0)`).
pub fn grid<T: Send>(
    nx: usize,
    ny: usize,
    f: impl Fn(usize, usize) -> T + Sync,
    mut progress: impl FnMut(usize, usize),
) -> Vec<T> {
    let total = nx.saturating_mul(ny);
    let mut out: Vec<T> = Vec::with_capacity(total);
    if total == 0 {
        progress(0, 0);
        return out;
    }
    let chunk = chunk_cells(total);
    let mut done = 0;
    while done < total {
        let end = (done + chunk).min(total);
        #[cfg(not(target_arch = "wasm32"))]
        {
            use rayon::prelude::*;
            out.par_extend((done..end).into_par_iter().map(|i| f(i % nx, i / nx)));
        }
        #[cfg(target_arch = "wasm32")]
        {
            out.extend((done..end).map(|i| f(i % nx, i / nx)));
        }
        done = end;
        progress(done, total);
    }
    out
}

/// A grid evaluated a budget of cells at a time (see the module doc).
pub struct GridJob<T, F> {
    nx: usize,
    ny: usize,
    f: F,
    results: Vec<T>,
}

impl<T, F> std::fmt::Debug for GridJob<T, F> {
    fn fmt(&self, fmt: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        fmt.debug_struct("GridJob")
            .field("nx", &self.nx)
            .field("ny", &self.ny)
            .field("done", &self.results.len())
            .finish()
    }
}

impl<T, F: FnMut(usize, usize) -> T> GridJob<T, F> {
    /// A job for `f(ix, iy)` on an `nx` × `ny` grid; nothing is evaluated yet.
    pub fn new(nx: usize, ny: usize, f: F) -> Self {
        GridJob {
            nx,
            ny,
            f,
            results: Vec::new(),
        }
    }

    /// Evaluates the next `budget_cells` cells at most, in row-major order; returns
    /// whether the grid is complete.
    pub fn step(&mut self, budget_cells: usize) -> bool {
        let total = self.total();
        let end = self.results.len().saturating_add(budget_cells).min(total);
        let nx = self.nx;
        for i in self.results.len()..end {
            let v = (self.f)(i % nx, i / nx);
            self.results.push(v);
        }
        self.is_done()
    }

    /// Cells in the grid, nx · ny.
    pub fn total(&self) -> usize {
        self.nx.saturating_mul(self.ny)
    }

    /// Cells evaluated so far.
    pub fn done(&self) -> usize {
        self.results.len()
    }

    /// Whether every cell has been evaluated.
    pub fn is_done(&self) -> bool {
        self.results.len() == self.total()
    }

    /// Fraction done, in [0, 1] (1 for an empty grid) [-].
    pub fn fraction(&self) -> f64 {
        match self.total() {
            0 => 1.0,
            t => self.results.len() as f64 / t as f64,
        }
    }

    /// Grid size (nx, ny).
    pub fn shape(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    /// The results so far, row-major (the first [`GridJob::done`] cells).
    pub fn results(&self) -> &[T] {
        &self.results
    }

    /// The results, complete if [`GridJob::is_done`].
    pub fn into_results(self) -> Vec<T> {
        self.results
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cell function whose value depends on both indices in a way a transposed or
    /// shifted order would change.
    fn cell(ix: usize, iy: usize) -> (usize, usize, f64) {
        let x = linspace(0.5, 2.0, 13)[ix % 13];
        let y = iy as f64 * 0.37;
        (ix, iy, (x * 3.1).sin() * (1.0 + y).ln() + x / (1.0 + y * y))
    }

    fn sequential(nx: usize, ny: usize) -> Vec<(usize, usize, f64)> {
        let mut out = Vec::new();
        for iy in 0..ny {
            for ix in 0..nx {
                out.push(cell(ix, iy));
            }
        }
        out
    }

    #[test]
    fn linspace_is_inclusive_and_handles_one_and_zero() {
        assert_eq!(linspace(1.0, 2.0, 5), vec![1.0, 1.25, 1.5, 1.75, 2.0]);
        assert_eq!(linspace(3.0, 7.0, 1), vec![3.0]);
        assert!(linspace(3.0, 7.0, 0).is_empty());
        let v = linspace(0.1, 0.7, 7);
        assert_eq!(v[6], 0.7);
        assert!(v.windows(2).all(|w| (w[1] - w[0] - 0.1).abs() < 1e-15));
        assert_eq!(linspace(2.0, -2.0, 3), vec![2.0, 0.0, -2.0]);
    }

    #[test]
    fn grid_equals_a_sequential_double_loop() {
        for (nx, ny) in [(13, 7), (1, 50), (50, 1), (1, 1), (37, 29)] {
            let got = grid(nx, ny, cell, |_, _| {});
            assert_eq!(got, sequential(nx, ny), "{nx} × {ny}");
        }
    }

    #[test]
    fn progress_rises_and_reaches_total_exactly_once_at_the_end() {
        for (nx, ny) in [(37, 29), (3, 2), (1000, 3), (0, 5), (4, 0)] {
            let mut calls = Vec::new();
            let out = grid(nx, ny, cell, |d, t| calls.push((d, t)));
            let total = nx * ny;
            assert_eq!(out.len(), total);
            assert!(calls.iter().all(|&(_, t)| t == total));
            assert!(calls.windows(2).all(|w| w[1].0 > w[0].0), "{calls:?}");
            assert_eq!(calls.iter().filter(|c| c.0 == total).count(), 1);
            assert_eq!(calls.last(), Some(&(total, total)));
            assert!(calls.len() <= PROGRESS_STEPS + 1);
        }
    }

    #[test]
    fn grid_job_in_chunks_equals_the_one_shot_grid() {
        let (nx, ny) = (37, 29);
        let want = grid(nx, ny, cell, |_, _| {});
        for budget in [1, 7, 100, 37 * 29, 10_000] {
            let mut job = GridJob::new(nx, ny, cell);
            assert_eq!(job.fraction(), 0.0);
            let mut steps = 0;
            while !job.step(budget) {
                steps += 1;
                assert_eq!(job.done(), steps * budget);
                assert!(job.fraction() < 1.0);
            }
            assert_eq!(steps, (nx * ny).div_ceil(budget) - 1);
            assert!(job.is_done() && job.step(5));
            assert_eq!(job.fraction(), 1.0);
            assert_eq!(job.into_results(), want, "budget {budget}");
        }
        // A zero budget does nothing; an empty grid is done at once.
        let mut job = GridJob::new(3, 3, cell);
        assert!(!job.step(0));
        assert_eq!(job.done(), 0);
        assert!(GridJob::new(0, 3, cell).step(0));
    }
}
