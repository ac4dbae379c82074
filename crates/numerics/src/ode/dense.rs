//! The dense output of one accepted step: Hairer's `contd5` quartic (Hairer, Nørsett,
//! Wanner, *Solving ODEs I*, §II.6), evaluated per component or for the whole state.

/// The continuous solution over one accepted step [t0, t0 + h].
pub struct DenseStep<'a> {
    /// Start of the step.
    pub t0: f64,
    /// Step size.
    pub h: f64,
    /// State dimension.
    pub(super) n: usize,
    /// The five coefficient rows of `contd5`, each `n` long.
    pub(super) rcont: &'a [f64],
}

impl DenseStep<'_> {
    /// End of the step.
    pub fn t1(&self) -> f64 {
        self.t0 + self.h
    }

    /// Component `i` of the solution at `t` (4th-order interpolant, `contd5`).
    #[inline(always)]
    pub fn component(&self, i: usize, t: f64) -> f64 {
        self.at_theta(i, (t - self.t0) / self.h)
    }

    /// Component `i` at θ = (t − t₀)/h.
    #[inline(always)]
    fn at_theta(&self, i: usize, s: f64) -> f64 {
        let s1 = 1.0 - s;
        let n = self.n;
        let r = self.rcont;
        r[i] + s * (r[n + i] + s1 * (r[2 * n + i] + s * (r[3 * n + i] + s1 * r[4 * n + i])))
    }

    /// Bound on how far component `i` departs from the chord between its end values
    /// inside the step: the interpolant is chord + θ(1−θ)(r₃ + θ(r₄ + (1−θ) r₅)), and
    /// θ(1−θ) ≤ ¼ (used to rule out an event in a step without probing it).
    #[inline]
    pub fn chord_deviation_bound(&self, i: usize) -> f64 {
        let n = self.n;
        let r = self.rcont;
        0.25 * (r[2 * n + i].abs() + r[3 * n + i].abs() + r[4 * n + i].abs())
    }

    /// The whole state at `t`.
    #[inline(always)]
    pub fn eval(&self, t: f64, out: &mut [f64]) {
        // One division for all components (it was one per component). At the step's
        // end t₀ + h (where the samples of an exact step and most event tests fall) the
        // interpolant is r₀ + r₁, bit for bit what Horner's chain gives at θ = 1, and
        // no division is needed.
        let n = self.n;
        if t == self.t0 + self.h {
            for (i, o) in out.iter_mut().enumerate().take(n) {
                *o = self.rcont[i] + self.rcont[n + i];
            }
            return;
        }
        let s = (t - self.t0) / self.h;
        let s1 = 1.0 - s;
        // The five coefficient rows as slices: no bounds check per component.
        let (r0, rest) = self.rcont.split_at(n);
        let (r1, rest) = rest.split_at(n);
        let (r2, rest) = rest.split_at(n);
        let (r3, r4) = rest.split_at(n);
        for (((((o, a), b), c), d), e) in out.iter_mut().zip(r0).zip(r1).zip(r2).zip(r3).zip(r4) {
            *o = a + s * (b + s1 * (c + s * (d + s1 * e)));
        }
    }
}
