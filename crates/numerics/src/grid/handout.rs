//! A grid's cells handed out in chunks to workers that answer in any order (the page's
//! map workers): which chunk goes next, which cells are in, and the first cells without
//! a gap, which a picture drawn row by row can show while the rest is computed.
//!
//! ```text
//! chunks   [0, c), [c, 2c), …, [k·c, total)         handed out in order, each once
//! done     = number of distinct cells filled
//! prefix   = largest p with cells 0 … p−1 all filled     (0 ≤ prefix ≤ done ≤ total)
//! ```

use std::ops::Range;

/// How many workers a grid's chunks go to on a machine of `cores` logical cores (the
/// page's `navigator.hardwareConcurrency`), at most `max_workers`: one per core but the
/// main thread's, and two on a two-core machine, where the main thread idles while the
/// cells are computed (measured in the README: the page's 32 × 32 map of full runs in
/// 0.87–1.47 s with two workers against 1.49–2.52 s with one, frames still 17 ms apart).
pub fn workers_for(cores: usize, max_workers: usize) -> usize {
    cores
        .saturating_sub(1)
        .max(cores.min(2))
        .clamp(1, max_workers.max(1))
}

/// Cells handed out in chunks and filled in any order (module doc).
#[derive(Clone, Debug)]
pub struct Handout<T> {
    chunk: usize,
    next: usize,
    cells: Vec<Option<T>>,
    prefix: usize,
    done: usize,
}

impl<T: Clone> Handout<T> {
    /// `total` cells in chunks of `chunk` (at least one cell each).
    pub fn new(total: usize, chunk: usize) -> Self {
        Handout {
            chunk: chunk.max(1),
            next: 0,
            cells: vec![None; total],
            prefix: 0,
            done: 0,
        }
    }

    /// The next chunk to hand out, or `None` once every cell has been handed out.
    pub fn next_chunk(&mut self) -> Option<Range<usize>> {
        let total = self.cells.len();
        if self.next >= total {
            return None;
        }
        let start = self.next;
        self.next = (start + self.chunk).min(total);
        Some(start..self.next)
    }

    /// Fills cells `start`, `start + 1`, … with `values` (what lies past the grid is
    /// dropped; a cell filled twice keeps the later value and counts once).
    pub fn fill(&mut self, start: usize, values: impl IntoIterator<Item = T>) {
        for (slot, v) in self.cells.iter_mut().skip(start).zip(values) {
            if slot.is_none() {
                self.done += 1;
            }
            *slot = Some(v);
        }
        while self.cells.get(self.prefix).is_some_and(Option::is_some) {
            self.prefix += 1;
        }
    }

    /// The first cells without a gap, in order.
    pub fn prefix(&self) -> impl Iterator<Item = &T> {
        self.cells[..self.prefix].iter().flatten()
    }

    /// How many cells are filled.
    pub fn done(&self) -> usize {
        self.done
    }

    /// Cells in the grid.
    pub fn total(&self) -> usize {
        self.cells.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_machine_keeps_a_core_for_the_page_but_a_two_core_one_takes_both() {
        let counts: Vec<usize> = (0..=6).map(|c| workers_for(c, 16)).collect();
        assert_eq!(counts, [1, 1, 2, 2, 3, 4, 5]);
        assert_eq!(workers_for(64, 16), 16);
        assert_eq!(workers_for(8, 0), 1);
    }

    #[test]
    fn chunks_cover_the_grid_once_and_in_order() {
        let mut h = Handout::<u32>::new(10, 4);
        let chunks: Vec<_> = std::iter::from_fn(|| h.next_chunk()).collect();
        assert_eq!(chunks, vec![0..4, 4..8, 8..10]);
        assert_eq!(h.next_chunk(), None);
        let mut empty = Handout::<u32>::new(0, 4);
        assert_eq!(empty.next_chunk(), None);
        assert_eq!(Handout::<u32>::new(3, 0).next_chunk(), Some(0..1));
    }

    #[test]
    fn the_prefix_waits_for_the_gap_and_cells_count_once() {
        let mut h = Handout::new(10, 4);
        h.fill(4, [4, 5, 6, 7]);
        assert_eq!((h.done(), h.prefix().count()), (4, 0));
        h.fill(0, [0, 1, 2, 3]);
        assert_eq!(
            h.prefix().copied().collect::<Vec<_>>(),
            (0..8).collect::<Vec<_>>()
        );
        // Again, and past the end: counted once, nothing beyond the grid.
        h.fill(6, [60, 70, 80, 90, 100, 110]);
        assert_eq!((h.done(), h.total()), (10, 10));
        assert_eq!(
            h.prefix().copied().collect::<Vec<_>>(),
            vec![0, 1, 2, 3, 4, 5, 60, 70, 80, 90]
        );
    }
}
