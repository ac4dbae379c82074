//! Modal analysis of the slack-adjuster compensator, paper §7 (Table 6, Figs. 17–19).
//!
//! The rod is a line of finite elements; the generalised symmetric eigenproblem
//!
//! ```text
//! K φ = λ M φ,   λ = ω² = (2π f)²,   φᵀ M φ = I
//! ```
//! is solved by Cholesky reduction (M = L Lᵀ, L⁻¹ K L⁻ᵀ z = λ z, φ = L⁻ᵀ z) with
//! nalgebra for small systems, and by subspace iteration (Bathe) on banded K and M for
//! large ones, whose Rayleigh–Ritz step uses the same reduction. Eigenvalues come out
//! ascending (nalgebra's `SymmetricEigen` leaves them unsorted; they are sorted here).
//!
//! Elements:
//! * bending, two nodes (w, θ): Timoshenko with the interdependent interpolation of
//!   Friedman & Kosmatka [1] (consistent mass including rotary inertia; shear parameter
//!   Φ = 12EI/(κGA ℓ²), κ after Cowper [2]: κ = 6(1+ν)/(7+6ν) for a solid circle);
//!   Euler–Bernoulli is Φ = 0 without rotary inertia.
//! * axial (u) and torsion (ψ): linear bars with consistent mass, EA/ρA and GJ/ρJ.
//!
//! Supports: clamped w = θ = 0, pinned w = 0; for the axial and torsional modes a
//! supported end (clamped or pinned) holds u and ψ. Each bending frequency of a round
//! rod is a pair (two planes).
//!
//! References:
//! 1. Z. Friedman, J. B. Kosmatka, "An improved two-node Timoshenko beam finite
//!    element", Computers & Structures 47 (1993) 473–481.
//! 2. G. R. Cowper, "The shear coefficient in Timoshenko's beam theory", J. Appl.
//!    Mech. 33 (1966) 335–340.
//! 3. S. M. Han, H. Benaroya, T. Wei, "Dynamics of transversely vibrating beams using
//!    four engineering theories", J. Sound Vib. 225 (1999) 935–988 (closed forms used
//!    in the tests).

use nalgebra::DMatrix;
use serde::Serialize;

use crate::choice::Choice;
use crate::error::ModalError;

/// Supports of the compensator rod.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Boundary {
    /// Clamped at x = 0, free at x = L (the paper's "one end fixed").
    ClampedFree,
    /// Pinned at both ends.
    PinnedPinned,
    /// Clamped at x = 0, pinned at x = L.
    ClampedPinned,
    /// Clamped at both ends.
    ClampedClamped,
}

crate::choice_enum!(Boundary, [ClampedFree => "clamped-free": "clamped–free", PinnedPinned => "pinned-pinned": "pinned–pinned", ClampedPinned => "clamped-pinned": "clamped–pinned", ClampedClamped => "clamped-clamped": "clamped–clamped"]);

/// Beam theory of the compensator's bending elements.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BeamTheory {
    /// Shear deformation (Cowper coefficient) and rotary inertia.
    Timoshenko,
    /// Classical thin-beam theory.
    EulerBernoulli,
}

crate::choice_enum!(BeamTheory, [Timoshenko => "timoshenko": "Timoshenko", EulerBernoulli => "euler-bernoulli": "Euler–Bernoulli"]);

/// Input of the modal stage: the compensator rod and its mesh (built by
/// [`crate::inputs::modal`]). The chain keeps the last modes keyed by this value, so a
/// change of any field recomputes them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModalInput {
    /// Rod diameter d [mm].
    pub compensator_diameter_mm: f64,
    /// Rod length L [mm].
    pub compensator_length_mm: f64,
    /// Young's modulus E [GPa].
    pub youngs_modulus_gpa: f64,
    /// Density ρ [kg/m³].
    pub density_kg_m3: f64,
    /// Poisson's ratio ν [-].
    pub poisson_ratio: f64,
    /// Supports.
    pub boundary: Boundary,
    /// Beam theory of the bending elements.
    pub beam_theory: BeamTheory,
    /// Elements along the rod [-].
    pub elements: u32,
}

/// Largest system solved densely [DOF]; larger ones use subspace iteration.
pub const DENSE_MAX_DOF: usize = 48;

/// A solid round rod.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Rod {
    /// Diameter [m].
    pub diameter_m: f64,
    /// Length [m].
    pub length_m: f64,
    /// Young's modulus [Pa].
    pub youngs_pa: f64,
    /// Density [kg/m³].
    pub density_kg_m3: f64,
    /// Poisson's ratio [-].
    pub poisson: f64,
}

impl Rod {
    /// The scenario's compensator.
    pub fn from_input(s: &ModalInput) -> Self {
        Rod {
            diameter_m: s.compensator_diameter_mm / 1000.0,
            length_m: s.compensator_length_mm / 1000.0,
            youngs_pa: s.youngs_modulus_gpa * 1e9,
            density_kg_m3: s.density_kg_m3,
            poisson: s.poisson_ratio,
        }
    }
    /// Area A [m²].
    pub fn area_m2(&self) -> f64 {
        std::f64::consts::PI * self.diameter_m.powi(2) / 4.0
    }
    /// Second moment I [m⁴].
    pub fn second_moment_m4(&self) -> f64 {
        std::f64::consts::PI * self.diameter_m.powi(4) / 64.0
    }
    /// Polar moment J [m⁴].
    pub fn polar_moment_m4(&self) -> f64 {
        2.0 * self.second_moment_m4()
    }
    /// Shear modulus G = E / (2(1+ν)) [Pa].
    pub fn shear_modulus_pa(&self) -> f64 {
        self.youngs_pa / (2.0 * (1.0 + self.poisson))
    }
    /// Cowper's shear coefficient for a solid circle, κ = 6(1+ν)/(7+6ν) [-].
    pub fn cowper_kappa(&self) -> f64 {
        6.0 * (1.0 + self.poisson) / (7.0 + 6.0 * self.poisson)
    }
}

/// Kind of a mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModeKind {
    /// Transverse bending (a degenerate pair for a round rod).
    Bending,
    /// Axial (longitudinal).
    Axial,
    /// Torsion about the axis.
    Torsion,
}

impl std::fmt::Display for ModeKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            ModeKind::Bending => "bending",
            ModeKind::Axial => "axial",
            ModeKind::Torsion => "torsion",
        })
    }
}

/// A natural mode of the rod.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Mode {
    /// 1-based index in ascending frequency over all kinds.
    pub index: usize,
    /// Natural frequency [Hz].
    pub frequency_hz: f64,
    /// Kind.
    pub kind: ModeKind,
    /// Order within its kind (1 = first bending, …).
    pub order: usize,
    /// Nodal shape (w, u or ψ at x_i = i L/n), largest magnitude +1.
    #[serde(skip)]
    pub shape: Vec<f64>,
}

/// Symmetric banded matrix, lower band stored row by row.
#[derive(Clone, Debug, PartialEq)]
pub struct Band {
    n: usize,
    b: usize,
    data: Vec<f64>,
}

impl Band {
    /// Zero matrix of order `n` with half-bandwidth `b`.
    pub fn zeros(n: usize, b: usize) -> Self {
        Band {
            n,
            b,
            data: vec![0.0; n * (b + 1)],
        }
    }
    /// Order.
    pub fn order(&self) -> usize {
        self.n
    }
    #[inline]
    fn idx(&self, i: usize, j: usize) -> usize {
        i * (self.b + 1) + (j + self.b - i)
    }
    /// Entry (i, j), zero outside the band.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        if i - j > self.b {
            0.0
        } else {
            self.data[self.idx(i, j)]
        }
    }
    /// Adds `v` to (i, j) and (j, i); |i − j| must be within the band.
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        debug_assert!(i - j <= self.b);
        let k = self.idx(i, j);
        self.data[k] += v;
    }
    /// Dense copy.
    pub fn to_dense(&self) -> DMatrix<f64> {
        DMatrix::from_fn(self.n, self.n, |i, j| self.get(i, j))
    }
    /// y = A x.
    pub fn mul(&self, x: &[f64], y: &mut [f64]) {
        let (n, b) = (self.n, self.b);
        y[..n].iter_mut().for_each(|v| *v = 0.0);
        for i in 0..n {
            let row = &self.data[i * (b + 1)..(i + 1) * (b + 1)];
            let lo = i.saturating_sub(b);
            // Row i holds a(i, j) for j = i − b … i at offset j + b − i.
            let mut acc = row[b] * x[i];
            for j in lo..i {
                let a = row[j + b - i];
                acc += a * x[j];
                y[j] += a * x[i];
            }
            y[i] += acc;
        }
    }
    /// In-place Cholesky A = L Lᵀ (L in the band); error if not positive definite.
    pub fn cholesky(mut self, matrix: &'static str) -> Result<BandCholesky, ModalError> {
        let (n, b) = (self.n, self.b);
        for i in 0..n {
            let lo = i.saturating_sub(b);
            for j in lo..=i {
                let mut s = self.data[self.idx(i, j)];
                for k in lo.max(j.saturating_sub(b))..j {
                    s -= self.data[self.idx(i, k)] * self.data[self.idx(j, k)];
                }
                if i == j {
                    if !(s > 0.0) || !s.is_finite() {
                        return Err(ModalError::NotPositiveDefinite { matrix });
                    }
                    let k = self.idx(i, i);
                    self.data[k] = s.sqrt();
                } else {
                    let k = self.idx(i, j);
                    self.data[k] = s / self.data[self.idx(j, j)];
                }
            }
        }
        Ok(BandCholesky { l: self })
    }
}

/// Banded Cholesky factor.
#[derive(Clone, Debug)]
pub struct BandCholesky {
    l: Band,
}

impl BandCholesky {
    /// Solves A x = rhs in place.
    pub fn solve(&self, x: &mut [f64]) {
        let (n, b) = (self.l.n, self.l.b);
        for i in 0..n {
            let mut s = x[i];
            for (k, xk) in x.iter().enumerate().take(i).skip(i.saturating_sub(b)) {
                s -= self.l.data[self.l.idx(i, k)] * xk;
            }
            x[i] = s / self.l.data[self.l.idx(i, i)];
        }
        for i in (0..n).rev() {
            let mut s = x[i];
            for (k, xk) in x
                .iter()
                .enumerate()
                .take((i + b).min(n - 1) + 1)
                .skip(i + 1)
            {
                s -= self.l.data[self.l.idx(k, i)] * xk;
            }
            x[i] = s / self.l.data[self.l.idx(i, i)];
        }
    }
}

/// Eigenpairs of K φ = λ M φ, λ ascending, φ M-orthonormal (columns).
#[derive(Clone, Debug)]
pub struct Eigen {
    /// λ = ω² [rad²/s²], ascending.
    pub values: Vec<f64>,
    /// φ, one column per value.
    pub vectors: DMatrix<f64>,
}

/// Dense generalised eigenproblem by Cholesky reduction; all pairs, ascending.
pub fn generalized_eigen(k: &DMatrix<f64>, m: &DMatrix<f64>) -> Result<Eigen, ModalError> {
    let chol = m
        .clone()
        .cholesky()
        .ok_or(ModalError::NotPositiveDefinite { matrix: "mass" })?;
    let l = chol.l();
    // A = L⁻¹ K L⁻ᵀ, symmetrised against round-off.
    let linv_k = l
        .solve_lower_triangular(k)
        .ok_or(ModalError::NotPositiveDefinite { matrix: "mass" })?;
    let a_t = l
        .solve_lower_triangular(&linv_k.transpose())
        .ok_or(ModalError::NotPositiveDefinite { matrix: "mass" })?;
    let a = (&a_t + a_t.transpose()) * 0.5;
    let eig = a.symmetric_eigen();
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let n = k.nrows();
    let mut vectors = DMatrix::zeros(n, order.len());
    let lt = l.transpose();
    for (c, &i) in order.iter().enumerate() {
        let z = eig.eigenvectors.column(i).into_owned();
        let phi = lt
            .solve_upper_triangular(&z)
            .ok_or(ModalError::NotPositiveDefinite { matrix: "mass" })?;
        vectors.set_column(c, &phi);
    }
    Ok(Eigen {
        values: order.iter().map(|&i| eig.eigenvalues[i]).collect(),
        vectors,
    })
}

/// The `count` lowest eigenpairs of banded K, M (dense or subspace iteration).
pub fn lowest_modes(k: &Band, m: &Band, count: usize) -> Result<Eigen, ModalError> {
    let n = k.order();
    let count = count.min(n);
    let q = (2 * count).max(count + 8).min(n);
    if n <= DENSE_MAX_DOF || q == n {
        let mut e = generalized_eigen(&k.to_dense(), &m.to_dense())?;
        e.values.truncate(count);
        e.vectors = e.vectors.columns(0, count).into_owned();
        return Ok(e);
    }
    subspace_iteration(k, m, count, q)
}

fn subspace_iteration(k: &Band, m: &Band, p: usize, q: usize) -> Result<Eigen, ModalError> {
    const MAX_ITER: usize = 200;
    const TOL: f64 = 1e-12;
    const RES_TOL: f64 = 1e-10;
    let n = k.order();
    let kf = k.clone().cholesky("stiffness")?;
    // Start: diag(M) and deterministic pseudo-random vectors.
    let mut x = DMatrix::zeros(n, q);
    let mut seed: u64 = 0x9E37_79B9_7F4A_7C15;
    for i in 0..n {
        x[(i, 0)] = m.get(i, i);
    }
    for j in 1..q {
        for i in 0..n {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            x[(i, j)] = ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5;
        }
    }
    let mut old = vec![0.0; p];
    let mut y = DMatrix::zeros(n, q);
    let mut mx = DMatrix::zeros(n, q);
    let mut last_res = f64::INFINITY;
    for iter in 0..MAX_ITER {
        // Y = M X;  X̄ = K⁻¹ Y  (columns are contiguous in nalgebra's storage).
        for j in 0..q {
            let col = j * n..(j + 1) * n;
            m.mul(
                &x.as_slice()[col.clone()],
                &mut y.as_mut_slice()[col.clone()],
            );
            let xs = &mut x.as_mut_slice()[col.clone()];
            xs.copy_from_slice(&y.as_slice()[col]);
            kf.solve(xs);
        }
        // Rayleigh–Ritz: K_r = X̄ᵀ K X̄ = X̄ᵀ Y,  M_r = X̄ᵀ M X̄.
        let kr = x.transpose() * &y;
        for j in 0..q {
            let col = j * n..(j + 1) * n;
            m.mul(&x.as_slice()[col.clone()], &mut mx.as_mut_slice()[col]);
        }
        let mr = x.transpose() * &mx;
        let kr = (&kr + kr.transpose()) * 0.5;
        let mr = (&mr + mr.transpose()) * 0.5;
        let small = generalized_eigen(&kr, &mr)?;
        x = &x * &small.vectors;
        let values_done = iter > 0
            && (0..p).all(|i| (small.values[i] - old[i]).abs() <= TOL * small.values[i].abs());
        old.copy_from_slice(&small.values[..p]);
        // Eigenvalues converge twice as fast as vectors: also wait for small residuals
        // ‖K x − λ M x‖ / ‖K x‖, or until round-off stops them falling (stagnation).
        if values_done {
            let res = max_residual(k, m, &x, &small.values[..p]);
            if res <= RES_TOL || res > 0.5 * last_res || iter + 1 == MAX_ITER {
                return Ok(Eigen {
                    values: small.values[..p].to_vec(),
                    vectors: x.columns(0, p).into_owned(),
                });
            }
            last_res = res;
        }
    }
    Err(ModalError::NotConverged {
        iterations: MAX_ITER,
    })
}

fn max_residual(k: &Band, m: &Band, x: &DMatrix<f64>, values: &[f64]) -> f64 {
    let n = k.order();
    let (mut kx, mut mx) = (vec![0.0; n], vec![0.0; n]);
    let mut worst = 0.0f64;
    for (j, &lam) in values.iter().enumerate() {
        let col = &x.as_slice()[j * n..(j + 1) * n];
        k.mul(col, &mut kx);
        m.mul(col, &mut mx);
        let (mut r, mut d) = (0.0, 0.0);
        for i in 0..n {
            r += (kx[i] - lam * mx[i]).powi(2);
            d += kx[i] * kx[i];
        }
        worst = worst.max((r / d.max(f64::MIN_POSITIVE)).sqrt());
    }
    worst
}

/// Which DOFs a support fixes: (bending w, bending θ, axial/torsion).
fn fixed(b: Boundary, end: usize) -> (bool, bool, bool) {
    let clamped = (true, true, true);
    let pinned = (true, false, true);
    let free = (false, false, false);
    match (b, end) {
        (Boundary::ClampedFree, 0) => clamped,
        (Boundary::ClampedFree, _) => free,
        (Boundary::PinnedPinned, _) => pinned,
        (Boundary::ClampedPinned, 0) => clamped,
        (Boundary::ClampedPinned, _) => pinned,
        (Boundary::ClampedClamped, _) => clamped,
    }
}

/// Assembled, constrained matrices and the map from full DOFs to free ones.
#[derive(Clone, Debug)]
pub struct System {
    /// Stiffness over the free DOFs.
    pub k: Band,
    /// Mass over the free DOFs.
    pub m: Band,
    /// Full DOF index → free DOF index (`None` where a support fixes it).
    pub free: Vec<Option<usize>>,
}

fn assemble<const D: usize>(
    nodes: usize,
    per_node: usize,
    fixed_dof: &[bool],
    elem: impl Fn() -> ([[f64; D]; D], [[f64; D]; D]),
) -> System {
    let mut free = Vec::with_capacity(nodes * per_node);
    let mut nfree = 0;
    for &f in fixed_dof {
        free.push(if f {
            None
        } else {
            nfree += 1;
            Some(nfree - 1)
        });
    }
    let (ke, me) = elem();
    let mut k = Band::zeros(nfree, 2 * per_node - 1);
    let mut m = Band::zeros(nfree, 2 * per_node - 1);
    for e in 0..nodes - 1 {
        for a in 0..D {
            let Some(ia) = free[e * per_node + a] else {
                continue;
            };
            for bb in 0..=a {
                let Some(ib) = free[e * per_node + bb] else {
                    continue;
                };
                k.add(ia, ib, ke[a][bb]);
                m.add(ia, ib, me[a][bb]);
            }
        }
    }
    System { k, m, free }
}

/// Element matrices of a two-node bending element of length `le` [m] (DOFs w1 θ1 w2 θ2).
pub fn bending_element(rod: &Rod, theory: BeamTheory, le: f64) -> ([[f64; 4]; 4], [[f64; 4]; 4]) {
    let (e, rho, a, i) = (
        rod.youngs_pa,
        rod.density_kg_m3,
        rod.area_m2(),
        rod.second_moment_m4(),
    );
    let (phi, rotary) = match theory {
        BeamTheory::EulerBernoulli => (0.0, false),
        BeamTheory::Timoshenko => (
            12.0 * e * i / (rod.cowper_kappa() * rod.shear_modulus_pa() * a * le * le),
            true,
        ),
    };
    let l = le;
    let kc = e * i / (l.powi(3) * (1.0 + phi));
    let k = [
        [12.0, 6.0 * l, -12.0, 6.0 * l],
        [6.0 * l, (4.0 + phi) * l * l, -6.0 * l, (2.0 - phi) * l * l],
        [-12.0, -6.0 * l, 12.0, -6.0 * l],
        [6.0 * l, (2.0 - phi) * l * l, -6.0 * l, (4.0 + phi) * l * l],
    ]
    .map(|r| r.map(|v| v * kc));
    let p2 = phi * phi;
    let mt = rho * a * l / (210.0 * (1.0 + phi).powi(2));
    let m11 = 70.0 * p2 + 147.0 * phi + 78.0;
    let m12 = (35.0 * p2 + 77.0 * phi + 44.0) * l / 4.0;
    let m13 = 35.0 * p2 + 63.0 * phi + 27.0;
    let m14 = -(35.0 * p2 + 63.0 * phi + 26.0) * l / 4.0;
    let m22 = (7.0 * p2 + 14.0 * phi + 8.0) * l * l / 4.0;
    let m24 = -(7.0 * p2 + 14.0 * phi + 6.0) * l * l / 4.0;
    let mut m = [
        [m11, m12, m13, m14],
        [m12, m22, -m14, m24],
        [m13, -m14, m11, -m12],
        [m14, m24, -m12, m22],
    ]
    .map(|r| r.map(|v| v * mt));
    if rotary {
        let mr = rho * i / (30.0 * (1.0 + phi).powi(2) * l);
        let r12 = (3.0 - 15.0 * phi) * l;
        let r22 = (10.0 * p2 + 5.0 * phi + 4.0) * l * l;
        let r24 = (5.0 * p2 - 5.0 * phi - 1.0) * l * l;
        let r = [
            [36.0, r12, -36.0, r12],
            [r12, r22, -r12, r24],
            [-36.0, -r12, 36.0, -r12],
            [r12, r24, -r12, r22],
        ];
        for (row, rrow) in m.iter_mut().zip(r) {
            for (v, rv) in row.iter_mut().zip(rrow) {
                *v += mr * rv;
            }
        }
    }
    (k, m)
}

/// The constrained bending system (DOFs w_i, θ_i per node) of `elements` equal elements.
pub fn bending_system(rod: &Rod, boundary: Boundary, theory: BeamTheory, elements: u32) -> System {
    let ne = elements as usize;
    let nodes = ne + 1;
    let le = rod.length_m / ne as f64;
    let mut fixed_dof = vec![false; 2 * nodes];
    for (end, node) in [(0, 0), (1, ne)] {
        let (w, th, _) = fixed(boundary, end);
        fixed_dof[2 * node] |= w;
        fixed_dof[2 * node + 1] |= th;
    }
    assemble::<4>(nodes, 2, &fixed_dof, || bending_element(rod, theory, le))
}

/// The `count` lowest bending modes: (frequency [Hz], nodal w normalised), ascending.
pub fn bending_modes(
    rod: &Rod,
    boundary: Boundary,
    theory: BeamTheory,
    elements: u32,
    count: usize,
) -> Result<Vec<(f64, Vec<f64>)>, ModalError> {
    solve(
        bending_system(rod, boundary, theory, elements),
        count,
        2,
        boundary,
        elements,
    )
}

/// The constrained axial (`torsion = false`) or torsional system, one DOF per node.
pub fn bar_system(rod: &Rod, boundary: Boundary, torsion: bool, elements: u32) -> System {
    let ne = elements as usize;
    let nodes = ne + 1;
    let le = rod.length_m / ne as f64;
    let (stiff, inertia) = if torsion {
        (
            rod.shear_modulus_pa() * rod.polar_moment_m4(),
            rod.density_kg_m3 * rod.polar_moment_m4(),
        )
    } else {
        (
            rod.youngs_pa * rod.area_m2(),
            rod.density_kg_m3 * rod.area_m2(),
        )
    };
    let mut fixed_dof = vec![false; nodes];
    fixed_dof[0] = fixed(boundary, 0).2;
    fixed_dof[ne] |= fixed(boundary, 1).2;
    let k = stiff / le;
    let m = inertia * le / 6.0;
    assemble::<2>(nodes, 1, &fixed_dof, || {
        ([[k, -k], [-k, k]], [[2.0 * m, m], [m, 2.0 * m]])
    })
}

/// The `count` lowest axial (`torsion = false`) or torsional modes.
pub fn bar_modes(
    rod: &Rod,
    boundary: Boundary,
    torsion: bool,
    elements: u32,
    count: usize,
) -> Result<Vec<(f64, Vec<f64>)>, ModalError> {
    solve(
        bar_system(rod, boundary, torsion, elements),
        count,
        1,
        boundary,
        elements,
    )
}

fn solve(
    sys: System,
    count: usize,
    per_node: usize,
    boundary: Boundary,
    elements: u32,
) -> Result<Vec<(f64, Vec<f64>)>, ModalError> {
    if sys.k.order() == 0 {
        return Err(ModalError::NoFreeDof {
            boundary: boundary.name(),
            elements,
        });
    }
    let eig = lowest_modes(&sys.k, &sys.m, count)?;
    let nodes = sys.free.len() / per_node;
    Ok(eig
        .values
        .iter()
        .enumerate()
        .map(|(c, &lam)| {
            let mut shape: Vec<f64> = (0..nodes)
                .map(|i| sys.free[i * per_node].map_or(0.0, |r| eig.vectors[(r, c)]))
                .collect();
            let big = shape
                .iter()
                .copied()
                .fold(0.0f64, |a, v| if v.abs() > a.abs() { v } else { a });
            if big != 0.0 {
                shape.iter_mut().for_each(|v| *v /= big);
            }
            (lam.max(0.0).sqrt() / std::f64::consts::TAU, shape)
        })
        .collect())
}

/// Bending, axial and torsion modes of the scenario's rod, merged in ascending order.
pub fn modes(s: &ModalInput) -> Result<Vec<Mode>, ModalError> {
    let rod = Rod::from_input(s);
    let mut all = Vec::new();
    let mut push = |kind, list: Vec<(f64, Vec<f64>)>| {
        for (o, (f, shape)) in list.into_iter().enumerate() {
            all.push(Mode {
                index: 0,
                frequency_hz: f,
                kind,
                order: o + 1,
                shape,
            });
        }
    };
    push(
        ModeKind::Bending,
        bending_modes(&rod, s.boundary, s.beam_theory, s.elements, 4)?,
    );
    push(
        ModeKind::Axial,
        bar_modes(&rod, s.boundary, false, s.elements, 2)?,
    );
    push(
        ModeKind::Torsion,
        bar_modes(&rod, s.boundary, true, s.elements, 2)?,
    );
    all.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    for (i, m) in all.iter_mut().enumerate() {
        m.index = i + 1;
    }
    Ok(all)
}

/// One point of the mesh-convergence series (the paper's Fig. 17).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ConvergencePoint {
    /// Elements.
    pub elements: u32,
    /// First bending frequency [Hz].
    pub f1_hz: f64,
    /// Second bending frequency [Hz], if the mesh has one.
    pub f2_hz: Option<f64>,
}

/// Element counts of the convergence series.
pub const CONVERGENCE_ELEMENTS: [u32; 7] = [1, 2, 4, 8, 16, 32, 64];

/// First two bending frequencies against the element count.
pub fn convergence(s: &ModalInput) -> Vec<ConvergencePoint> {
    let rod = Rod::from_input(s);
    CONVERGENCE_ELEMENTS
        .iter()
        .filter_map(|&ne| {
            let m = bending_modes(&rod, s.boundary, s.beam_theory, ne, 2).ok()?;
            Some(ConvergencePoint {
                elements: ne,
                f1_hz: m.first()?.0,
                f2_hz: m.get(1).map(|x| x.0),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DVector;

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
        let dense = a.to_dense();
        let rhs = DVector::from_fn(6, |i, _| (i as f64).sin() + 1.0);
        let want = dense.clone().cholesky().unwrap().solve(&rhs);
        let mut x: Vec<f64> = rhs.iter().copied().collect();
        a.cholesky("test").unwrap().solve(&mut x);
        for i in 0..6 {
            assert!((x[i] - want[i]).abs() < 1e-13);
        }
    }

    #[test]
    fn subspace_iteration_agrees_with_the_dense_solver() {
        let rod = Rod {
            diameter_m: 0.03,
            length_m: 0.29,
            youngs_pa: 200e9,
            density_kg_m3: 7850.0,
            poisson: 0.29,
        };
        let ne = 60usize; // 120 DOF > DENSE_MAX_DOF
        let sys = bending_system(
            &rod,
            Boundary::ClampedFree,
            BeamTheory::Timoshenko,
            ne as u32,
        );
        let sub = lowest_modes(&sys.k, &sys.m, 5).unwrap();
        let dense = generalized_eigen(&sys.k.to_dense(), &sys.m.to_dense()).unwrap();
        for i in 0..5 {
            assert!(
                (sub.values[i] - dense.values[i]).abs() < 1e-9 * dense.values[i],
                "mode {i}"
            );
        }
    }
}
