//! The eigen-solvers against closed forms, against each other (the dense Cholesky
//! reduction as the oracle, as RustFFT's tests use a naive DFT) and against their own
//! invariants: residuals, B-orthonormality, the Sturm count.

use super::ldl::Ldl;
use super::sturm::lowest_pairs;
use super::*;
use nalgebra::DVector;

/// xorshift64* in [−0.5, 0.5).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}

/// A random symmetric band of order n, half-bandwidth b, made positive definite by a
/// dominant diagonal when `definite` (entries spread over `decades` of magnitude).
fn random_band(rng: &mut Rng, n: usize, b: usize, definite: bool, decades: f64) -> Band {
    let mut a = Band::zeros(n, b);
    for i in 0..n {
        let s = 10f64.powf(decades * (rng.next() + 0.5));
        for j in i.saturating_sub(b)..i {
            a.add(i, j, s * rng.next());
        }
        a.add(
            i,
            i,
            if definite {
                s * (b as f64 + 1.5)
            } else {
                s * rng.next()
            },
        );
    }
    // Diagonal dominance across rows of different scale.
    if definite {
        for i in 0..n {
            let off: f64 = (0..n).filter(|&j| j != i).map(|j| a.get(i, j).abs()).sum();
            a.add(i, i, off);
        }
    }
    a
}

fn residual(k: &Band, m: &Band, x: &[f64], lam: f64) -> f64 {
    let n = k.order();
    let (mut kx, mut mx) = (vec![0.0; n], vec![0.0; n]);
    k.mul(x, &mut kx);
    m.mul(x, &mut mx);
    let r: f64 = kx.iter().zip(&mx).map(|(a, b)| (a - lam * b).powi(2)).sum();
    let d: f64 = kx.iter().map(|a| a * a).sum();
    (r / d).sqrt()
}

#[test]
fn band_cholesky_solves_like_dense() {
    let mut a = Band::zeros(6, 2);
    for i in 0..6 {
        a.add(i, i, 4.0 + i as f64);
        if i >= 1 {
            a.add(i, i - 1, -1.0);
        }
        if i >= 2 {
            a.add(i, i - 2, 0.5);
        }
    }
    let rhs = DVector::from_fn(6, |i, _| (i as f64).sin() + 1.0);
    let want = a.to_dense().cholesky().unwrap().solve(&rhs);
    let mut x: Vec<f64> = rhs.iter().copied().collect();
    a.cholesky("test").unwrap().solve(&mut x);
    for i in 0..6 {
        assert!((x[i] - want[i]).abs() < 1e-13);
    }
}

#[test]
fn band_product_is_the_dense_product() {
    let mut rng = Rng(7);
    for (n, b) in [(1, 0), (1, 3), (5, 1), (9, 3), (30, 6), (40, 9)] {
        let a = random_band(&mut rng, n, b, false, 2.0);
        let x: Vec<f64> = (0..n).map(|_| rng.next()).collect();
        let mut y = vec![0.0; n];
        a.mul(&x, &mut y);
        let want = a.to_dense() * DVector::from_column_slice(&x);
        for i in 0..n {
            assert!(
                (y[i] - want[i]).abs() <= 1e-13 * (1.0 + want[i].abs()),
                "n {n} b {b}"
            );
        }
    }
}

#[test]
fn ldl_counts_the_eigenvalues_below_a_shift_and_solves() {
    let mut rng = Rng(11);
    for (n, b) in [(1, 1), (6, 1), (17, 2), (40, 3), (64, 5), (50, 7)] {
        let k = random_band(&mut rng, n, b, true, 3.0);
        let m = random_band(&mut rng, n, b, true, 1.0);
        let dense = generalized_eigen(&k.to_dense(), &m.to_dense()).unwrap();
        let mut ldl = Ldl::new(n, b);
        for t in 0..40 {
            // Shifts between the eigenvalues (never within 1e-6 of one).
            let i = t % n;
            let sigma = if i + 1 < n {
                0.5 * (dense.values[i] + dense.values[i + 1])
            } else {
                2.0 * dense.values[i]
            };
            let below = dense.values.iter().filter(|&&l| l < sigma).count();
            assert_eq!(ldl.factor(&k, &m, sigma), below, "n {n} b {b} σ {sigma}");
            // (K − σM) x = r.
            let r: Vec<f64> = (0..n).map(|_| rng.next()).collect();
            let mut x = r.clone();
            ldl.solve(&mut x);
            let (mut kx, mut mx) = (vec![0.0; n], vec![0.0; n]);
            k.mul(&x, &mut kx);
            m.mul(&x, &mut mx);
            let scale: f64 = kx.iter().map(|v| v.abs()).fold(0.0, f64::max);
            for j in 0..n {
                assert!((kx[j] - sigma * mx[j] - r[j]).abs() <= 1e-8 * scale.max(1.0));
            }
        }
    }
}

#[test]
fn sturm_pairs_agree_with_the_dense_reduction_on_random_pencils() {
    let mut rng = Rng(3);
    let mut cases = 0;
    for n in [1usize, 2, 3, 8, 21, 48, 90, 160] {
        for b in [1usize, 2, 3, 5, 8] {
            let k = random_band(&mut rng, n, b, true, 4.0);
            let m = random_band(&mut rng, n, b, true, 2.0);
            let count = 5.min(n);
            let dense = generalized_eigen(&k.to_dense(), &m.to_dense()).unwrap();
            let Some(e) = lowest_pairs(&k, &m, count) else {
                panic!("n {n} b {b}: no answer on a well-separated pencil")
            };
            for j in 0..count {
                let (got, want) = (e.values[j], dense.values[j]);
                assert!(
                    (got - want).abs() <= 1e-9 * want.abs(),
                    "n {n} b {b} mode {j}: {got} vs {want}"
                );
                let x: Vec<f64> = e.vectors.column(j).iter().copied().collect();
                assert!(residual(&k, &m, &x, got) <= 1e-10, "n {n} b {b} mode {j}");
                // B-orthonormal.
                let mut mx = vec![0.0; n];
                for i in 0..count {
                    let y: Vec<f64> = e.vectors.column(i).iter().copied().collect();
                    m.mul(&y, &mut mx);
                    let g: f64 = x.iter().zip(&mx).map(|(a, b)| a * b).sum();
                    let want = if i == j { 1.0 } else { 0.0 };
                    assert!((g - want).abs() < 1e-8, "n {n} b {b}: (φ{i}, φ{j})_M = {g}");
                }
            }
            cases += 1;
        }
    }
    assert_eq!(cases, 40);
}

#[test]
fn sturm_matches_the_closed_form_of_a_fixed_fixed_chain() {
    // K = tridiag(−1, 2, −1), M = I: λ_j = 4 sin²(jπ / (2(n + 1))).
    for n in [1usize, 2, 7, 100, 400] {
        let mut k = Band::zeros(n, 1);
        let mut m = Band::zeros(n, 1);
        for i in 0..n {
            k.add(i, i, 2.0);
            m.add(i, i, 1.0);
            if i > 0 {
                k.add(i, i - 1, -1.0);
            }
        }
        let e = lowest_pairs(&k, &m, 6).expect("a simple spectrum");
        for (j, &l) in e.values.iter().enumerate() {
            let s = ((j + 1) as f64 * std::f64::consts::PI / (2.0 * (n + 1) as f64)).sin();
            let exact = 4.0 * s * s;
            assert!(
                (l - exact).abs() <= 1e-12 * exact,
                "n {n} j {j}: {l} vs {exact}"
            );
        }
    }
}

#[test]
fn a_cluster_is_refused_and_the_fallback_answers() {
    // Two equal eigenvalues (uncoupled rows with equal K_ii / M_ii): Sturm cannot split
    // them.
    let diag = [
        3.0, 4.0, 3.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0,
    ];
    let n = diag.len();
    let mut k = Band::zeros(n, 2);
    let mut m = Band::zeros(n, 2);
    for (i, &d) in diag.iter().enumerate() {
        k.add(i, i, d);
        m.add(i, i, 1.0);
    }
    assert!(lowest_pairs(&k, &m, 3).is_none());
    let e = lowest_modes(&k, &m, 3).unwrap();
    assert!((e.values[0] - 3.0).abs() < 1e-12 && (e.values[1] - 3.0).abs() < 1e-12);
}

#[test]
fn an_indefinite_pencil_is_bisected() {
    // Negative eigenvalues (a stiffness beyond buckling): the bisection path.
    let mut rng = Rng(5);
    for n in [4usize, 30, 70] {
        let k = random_band(&mut rng, n, 3, false, 1.0);
        let m = random_band(&mut rng, n, 3, true, 1.0);
        let dense = generalized_eigen(&k.to_dense(), &m.to_dense()).unwrap();
        assert!(dense.values[0] < 0.0);
        let e = lowest_pairs(&k, &m, 3).expect("separated eigenvalues");
        for j in 0..3 {
            let (got, want) = (e.values[j], dense.values[j]);
            let size = dense.values.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            assert!(
                (got - want).abs() <= 1e-10 * size,
                "n {n} mode {j}: {got} vs {want}"
            );
        }
    }
}

#[test]
fn a_mass_that_is_not_definite_is_refused() {
    let mut k = Band::zeros(3, 1);
    let mut m = Band::zeros(3, 1);
    for i in 0..3 {
        k.add(i, i, 2.0);
        m.add(i, i, if i == 1 { -1.0 } else { 1.0 });
    }
    assert!(lowest_pairs(&k, &m, 1).is_none());
    assert!(lowest_modes(&k, &m, 1).is_err());
}

#[test]
fn buckling_loads_agree_with_the_dense_reduction() {
    // K φ = P K_G φ with K_G semi-definite of low rank: the lowest −1/P by bisection.
    let mut rng = Rng(9);
    for n in [6usize, 40, 120] {
        let k = random_band(&mut rng, n, 3, true, 2.0);
        let mut kg = Band::zeros(n, 3);
        for i in (0..n).step_by(2) {
            kg.add(i, i, 1.0 + rng.next());
            if i > 0 {
                kg.add(i, i - 1, 0.1 * rng.next());
            }
        }
        let dense = generalized_eigen(&(-kg.to_dense()), &k.to_dense()).unwrap();
        let want: Vec<f64> = dense.values.iter().take(2).map(|&nu| -1.0 / nu).collect();
        let got = buckling_loads(&k, &kg, 2).unwrap();
        for j in 0..2 {
            assert!(
                (got[j] - want[j]).abs() <= 1e-9 * want[j],
                "n {n}: {got:?} vs {want:?}"
            );
        }
    }
}

#[test]
fn subspace_iteration_the_fallback_agrees_with_the_dense_reduction() {
    let mut rng = Rng(13);
    for (n, b) in [(60usize, 3usize), (120, 3), (90, 6)] {
        let k = random_band(&mut rng, n, b, true, 3.0);
        let m = random_band(&mut rng, n, b, true, 1.0);
        let dense = generalized_eigen(&k.to_dense(), &m.to_dense()).unwrap();
        let e = subspace_iteration(&k, &m, 4, 12, Reduced::Lowest).unwrap();
        for j in 0..4 {
            let (got, want) = (e.values[j], dense.values[j]);
            assert!(
                (got - want).abs() <= 1e-9 * want,
                "n {n} b {b} mode {j}: {got} vs {want}"
            );
        }
    }
}
