//! The vibration amplitude of a friction-oscillator run, read as the driver samples it.
//!
//! ```text
//! amplitude = max_k |ẏ_k − ẏ_qs(t_k)|     over the samples t_k = k / f_s of the run
//! ẏ_k       the record's ẏ column (held at v_w in stick), ẏ_qs as Block::quasi_static_velocity
//! ```
//! [`Block::largest_departure_from_quasi_static`] reads the same maximum from a written
//! record; this reduction takes each sample as it is made, so a reading that needs the
//! one number (the stability map's cells) writes no record and reads none back. The
//! two agree bit for bit: the same samples, the same expressions, the maximum taken in
//! the same order.
//!
//! [`Block::largest_departure_from_quasi_static`]: super::Block::largest_departure_from_quasi_static

use numerics::events::Record;

use super::oscillator::FrictionOscillator;
use crate::contact::Phase;

/// The largest |ẏ − ẏ_qs| [m/s] over the samples taken so far (0 for none).
#[derive(Clone, Copy, Debug)]
pub struct Departure<'a> {
    oscillator: &'a FrictionOscillator,
    largest_m_s: f64,
}

impl<'a> Departure<'a> {
    /// No sample yet, for runs of `oscillator`.
    pub fn new(oscillator: &'a FrictionOscillator) -> Self {
        Departure {
            oscillator,
            largest_m_s: 0.0,
        }
    }

    /// The amplitude over the samples taken [m/s].
    pub fn largest_m_s(&self) -> f64 {
        self.largest_m_s
    }
}

impl Record<FrictionOscillator> for Departure<'_> {
    fn restart(&mut self) {
        self.largest_m_s = 0.0;
    }

    #[inline(always)]
    fn sample(&mut self, phase: Phase, t_s: f64, y: &[f64]) {
        let osc = self.oscillator;
        let v = osc.recorded_velocity_m_s(phase, t_s, y);
        // As `fold(0.0, f64::max)` over the record.
        self.largest_m_s = f64::max(self.largest_m_s, osc.block.departure_m_s(t_s, v));
    }
}
