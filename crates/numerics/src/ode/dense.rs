//! The dense output of one accepted step: Hairer's `contd5` quartic (Hairer, Nørsett,
//! Wanner, *Solving ODEs I*, §II.6), evaluated per component or for the whole state.

/// What takes the samples of [`DenseStep::samples`]: a trait rather than a closure, so
/// that its `sample` can be marked to inline into the loop.
pub trait Sampled {
    /// The state `y` at time `t`.
    fn sample(&mut self, t: f64, y: &[f64]);
}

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
    ///
    /// The state sizes of the models (1 to 4) take a copy of their own with the rows'
    /// offsets fixed: the general loop over five row slices of run-time length cost
    /// about 70 instructions a sample for two components, the copy for two about 40
    /// (callgrind, the stability map). Each component's arithmetic is the same in every
    /// copy.
    #[inline]
    pub fn eval(&self, t: f64, out: &mut [f64]) {
        match self.n {
            1 => self.eval_fixed::<1>(t, out),
            2 => self.eval_fixed::<2>(t, out),
            3 => self.eval_fixed::<3>(t, out),
            4 => self.eval_fixed::<4>(t, out),
            _ => self.eval_any(t, out),
        }
    }

    /// The samples of this step: for each k from `*next` while k < `n_total` and
    /// `*next_t` ≤ `end`, the state at `*next_t` (as [`DenseStep::eval`] gives it, bit
    /// for bit) handed to `f`, then `*next_t` = `time(k + 1)`. The state size is matched
    /// once for the step, not at every sample, and `f` is inlined into the loop.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub fn samples(
        &self,
        next: &mut usize,
        next_t: &mut f64,
        n_total: usize,
        end: f64,
        time: impl Fn(usize) -> f64,
        buf: &mut [f64],
        f: &mut impl Sampled,
    ) {
        let a = (next, next_t, n_total, end, time, buf, f);
        match self.n {
            1 => self.samples_by(|s, t, o| s.eval_fixed::<1>(t, o), a),
            2 => self.samples_by(|s, t, o| s.eval_fixed::<2>(t, o), a),
            3 => self.samples_by(|s, t, o| s.eval_fixed::<3>(t, o), a),
            4 => self.samples_by(|s, t, o| s.eval_fixed::<4>(t, o), a),
            _ => self.samples_by(|s, t, o| s.eval_any(t, o), a),
        }
    }

    /// [`DenseStep::samples`] with the evaluation given.
    #[allow(clippy::type_complexity)]
    #[inline(always)]
    fn samples_by<E, T, F>(
        &self,
        eval: E,
        (next, next_t, n_total, end, time, buf, f): (
            &mut usize,
            &mut f64,
            usize,
            f64,
            T,
            &mut [f64],
            &mut F,
        ),
    ) where
        E: Fn(&Self, f64, &mut [f64]),
        T: Fn(usize) -> f64,
        F: Sampled,
    {
        while *next < n_total && *next_t <= end {
            eval(self, *next_t, buf);
            f.sample(*next_t, buf);
            *next += 1;
            *next_t = time(*next);
        }
    }

    /// [`DenseStep::eval`] for a state of `N` components.
    #[inline(always)]
    fn eval_fixed<const N: usize>(&self, t: f64, out: &mut [f64]) {
        if out.len() < N || self.rcont.len() < 5 * N {
            return self.eval_any(t, out);
        }
        let r = &self.rcont[..5 * N];
        let out = &mut out[..N];
        if t == self.t0 + self.h {
            for i in 0..N {
                out[i] = r[i] + r[N + i];
            }
            return;
        }
        let s = (t - self.t0) / self.h;
        let s1 = 1.0 - s;
        for i in 0..N {
            out[i] = r[i]
                + s * (r[N + i] + s1 * (r[2 * N + i] + s * (r[3 * N + i] + s1 * r[4 * N + i])));
        }
    }

    /// [`DenseStep::eval`] for any state size.
    fn eval_any(&self, t: f64, out: &mut [f64]) {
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

#[cfg(test)]
mod tests {
    use super::DenseStep;

    /// The copies for 1 to 4 components give the general loop's numbers bit for bit,
    /// inside the step and at its end, and write only as far as the shorter of the state
    /// and the buffer.
    #[test]
    fn each_fixed_size_copy_is_the_general_loop_bit_for_bit() {
        for n in 1..=6 {
            let rcont: Vec<f64> = (0..5 * n)
                .map(|k| ((k as f64 + 0.37) * 1.618).sin() * 10f64.powi(k as i32 % 7 - 3))
                .collect();
            let step = DenseStep {
                t0: 0.15,
                h: 3.7e-5,
                n,
                rcont: &rcont,
            };
            for t in [0.15, 0.150_01, 0.150_03, 0.15 + 3.7e-5] {
                for len in [n - 1, n, n + 2] {
                    let (mut fixed, mut any) = (vec![-7.0; len], vec![-7.0; len]);
                    step.eval(t, &mut fixed);
                    step.eval_any(t, &mut any);
                    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                    assert_eq!(bits(&fixed), bits(&any), "n = {n}, t = {t}, buffer {len}");
                    assert!(any[n.min(len)..].iter().all(|&x| x == -7.0));
                    // Inside the step, the per-component form too (at the end it reads
                    // θ = (t − t₀)/h, which need not round to 1).
                    if t != step.t1() {
                        for (i, &x) in any.iter().enumerate().take(n) {
                            assert_eq!(x.to_bits(), step.component(i, t).to_bits());
                        }
                    }
                }
            }
        }
    }

    /// The samples of a step are its grid times up to its end and the record's length,
    /// each the state `eval` gives, and the counter is left at the next sample.
    #[test]
    fn a_step_s_samples_are_its_grid_times_evaluated_as_eval_does() {
        struct Taken(Vec<(f64, Vec<f64>)>);
        impl super::Sampled for Taken {
            fn sample(&mut self, t: f64, y: &[f64]) {
                self.0.push((t, y.to_vec()));
            }
        }
        for n in [2, 5] {
            let rcont: Vec<f64> = (0..5 * n).map(|k| (k as f64 * 0.7).cos()).collect();
            let step = DenseStep {
                t0: 0.1,
                h: 0.00035,
                n,
                rcont: &rcont,
            };
            let time = |k: usize| k as f64 / 10_000.0;
            for (n_total, want) in [(2000, 4), (1003, 3)] {
                let (mut next, mut next_t) = (1000, time(1000));
                let mut buf = vec![0.0; n];
                let mut taken = Taken(Vec::new());
                step.samples(
                    &mut next,
                    &mut next_t,
                    n_total,
                    step.t1(),
                    time,
                    &mut buf,
                    &mut taken,
                );
                assert_eq!(taken.0.len(), want, "n = {n}, {n_total} samples");
                assert_eq!((next, next_t), (1000 + want, time(1000 + want)));
                for (k, (t, y)) in taken.0.iter().enumerate() {
                    let mut e = vec![0.0; n];
                    step.eval(*t, &mut e);
                    assert_eq!(*t, time(1000 + k));
                    assert_eq!(
                        y.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                        e.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
                    );
                }
            }
        }
    }
}
