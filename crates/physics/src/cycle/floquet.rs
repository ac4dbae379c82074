//! Floquet multipliers: the eigenvalues of a periodic orbit's monodromy matrix (or of
//! its return map's Jacobian), which say whether it attracts.

/// A Floquet multiplier (re, im) [-].
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Multiplier {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Multiplier {
    /// |ρ|.
    pub fn abs(self) -> f64 {
        self.re.hypot(self.im)
    }
}

/// The eigenvalues of a 2 × 2 matrix, the one nearer 1 first.
pub fn eigenvalues_2x2(m: &[[f64; 2]; 2]) -> [Multiplier; 2] {
    let tr = m[0][0] + m[1][1];
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let disc = 0.25 * tr * tr - det;
    let mut e = if disc >= 0.0 {
        let r = disc.sqrt();
        // The root of larger magnitude first, the other from the product (no cancellation).
        let big = 0.5 * tr + r.copysign(tr);
        let small = if big != 0.0 { det / big } else { 0.0 };
        [
            Multiplier { re: big, im: 0.0 },
            Multiplier { re: small, im: 0.0 },
        ]
    } else {
        let r = (-disc).sqrt();
        [
            Multiplier {
                re: 0.5 * tr,
                im: r,
            },
            Multiplier {
                re: 0.5 * tr,
                im: -r,
            },
        ]
    };
    let dist = |z: Multiplier| (z.re - 1.0).hypot(z.im);
    if dist(e[1]) < dist(e[0]) {
        e.swap(0, 1);
    }
    e
}
