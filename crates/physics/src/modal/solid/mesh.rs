//! The rod's half-section (r, z) meshed with 8-node rectangles, numbered layer by layer
//! along z so that the profile of K and M stays about 1.5 layers wide.

use super::element::Cell;

/// One segment as the mesh sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct MeshSegment {
    /// Outer radius of the mesh [m] (the stiffness radius of a thread).
    pub radius_m: f64,
    /// Length [m].
    pub length_m: f64,
    /// Density of its elements [kg/m³].
    pub density_kg_m3: f64,
}

/// The mesh of the half-section.
#[derive(Clone, Debug, PartialEq)]
pub struct SolidMesh {
    /// Node coordinates (r, z) [m], z from the fixed end.
    pub nodes: Vec<[f64; 2]>,
    /// Elements by node index: corners (r−, z−), (r+, z−), (r+, z+), (r−, z+), then the
    /// mid-sides z−, r+, z+, r− (see `NODE_XI_ETA`).
    pub elements: Vec<[usize; 8]>,
    /// Segment (0-based, from the fixed end) of each element.
    pub element_segment: Vec<usize>,
    /// Boundary of the half-section as a closed loop of node indices (corner and
    /// mid-side nodes, counter-clockwise in (r, z)), for drawing the deformed section.
    pub outline: Vec<usize>,
    /// Element cells (geometry and density); elements share them.
    pub(crate) cells: Vec<Cell>,
    /// Cell of each element.
    pub(crate) element_cell: Vec<usize>,
}

fn divisions(length: f64, h: f64) -> usize {
    ((length / h) - 1e-9).ceil().max(1.0) as usize
}

impl SolidMesh {
    /// Meshes the segments with elements of size at most `h_m` [m].
    #[allow(clippy::needless_range_loop)] // c is a layer index into rows and the bases
    pub(crate) fn new(segments: &[MeshSegment], h_m: f64) -> SolidMesh {
        // Radial grid: every segment radius is a grid line, uniform divisions between.
        let mut radii: Vec<f64> = segments.iter().map(|s| s.radius_m).collect();
        radii.sort_by(f64::total_cmp);
        radii.dedup_by(|a, b| (*a - *b).abs() <= 1e-12);
        let mut rc = vec![0.0];
        let mut at_radius = Vec::new(); // (radius, index in rc)
        for &rb in &radii {
            let ra = *rc.last().unwrap_or(&0.0);
            let nd = divisions(rb - ra, h_m);
            for i in 1..=nd {
                rc.push(if i == nd {
                    rb
                } else {
                    ra + (rb - ra) * i as f64 / nd as f64
                });
            }
            at_radius.push((rb, rc.len() - 1));
        }
        let nr_of = |r: f64| {
            at_radius
                .iter()
                .find(|(rb, _)| (rb - r).abs() <= 1e-12)
                .map_or(rc.len() - 1, |x| x.1)
        };
        // Element rows along z.
        let mut rows: Vec<(f64, f64, usize)> = Vec::new(); // (z0, dz, segment)
        let mut z = 0.0;
        for (s, seg) in segments.iter().enumerate() {
            let nd = divisions(seg.length_m, h_m);
            let dz = seg.length_m / nd as f64;
            for i in 0..nd {
                rows.push((z + dz * i as f64, dz, s));
            }
            z += seg.length_m;
        }
        let seg_nr: Vec<usize> = segments.iter().map(|s| nr_of(s.radius_m)).collect();
        let nz = rows.len();
        let row_nr = |e: usize| seg_nr[rows[e].2];
        // Nodes: corner layer c (2·nr + 1 nodes), then mid layer c (nr + 1 nodes).
        let mut nodes = Vec::new();
        let mut corner_base = Vec::with_capacity(nz + 1);
        let mut mid_base = Vec::with_capacity(nz);
        for c in 0..=nz {
            let nrc = match (c.checked_sub(1), c < nz) {
                (Some(p), true) => row_nr(p).max(row_nr(c)),
                (Some(p), false) => row_nr(p),
                (None, _) => row_nr(c),
            };
            let zc = if c < nz { rows[c].0 } else { z };
            corner_base.push(nodes.len());
            for k in 0..=2 * nrc {
                let r = if k % 2 == 0 {
                    rc[k / 2]
                } else {
                    0.5 * (rc[k / 2] + rc[k / 2 + 1])
                };
                nodes.push([r, zc]);
            }
            if c < nz {
                mid_base.push(nodes.len());
                let zm = rows[c].0 + 0.5 * rows[c].1;
                for &r in rc.iter().take(row_nr(c) + 1) {
                    nodes.push([r, zm]);
                }
            }
        }
        // Cells: one per (segment, radial column).
        let mut cells = Vec::new();
        let mut cell_base = Vec::new();
        for (s, seg) in segments.iter().enumerate() {
            cell_base.push(cells.len());
            let dz = seg.length_m / divisions(seg.length_m, h_m) as f64;
            for j in 0..seg_nr[s] {
                cells.push(Cell {
                    r0_m: rc[j],
                    dr_m: rc[j + 1] - rc[j],
                    dz_m: dz,
                    density_kg_m3: seg.density_kg_m3,
                });
            }
        }
        let mut elements = Vec::new();
        let mut element_segment = Vec::new();
        let mut element_cell = Vec::new();
        for (e, &(_, _, s)) in rows.iter().enumerate() {
            let (c0, m0, c1) = (corner_base[e], mid_base[e], corner_base[e + 1]);
            for j in 0..seg_nr[s] {
                elements.push([
                    c0 + 2 * j,
                    c0 + 2 * j + 2,
                    c1 + 2 * j + 2,
                    c1 + 2 * j,
                    c0 + 2 * j + 1,
                    m0 + j + 1,
                    c1 + 2 * j + 1,
                    m0 + j,
                ]);
                element_segment.push(s);
                element_cell.push(cell_base[s] + j);
            }
        }
        let outline = outline(&elements);
        SolidMesh {
            nodes,
            elements,
            element_segment,
            outline,
            cells,
            element_cell,
        }
    }

    /// Nodes on the axis r = 0.
    pub fn on_axis(&self, node: usize) -> bool {
        self.nodes[node][0] == 0.0
    }
    /// Nodes on the fixed end face z = 0.
    pub fn on_fixed_face(&self, node: usize) -> bool {
        self.nodes[node][1] == 0.0
    }
}

/// Boundary loop: element edges (corner, mid-side, corner) that belong to one element
/// only, chained; counter-clockwise because each element lists its edges so.
fn outline(elements: &[[usize; 8]]) -> Vec<usize> {
    use std::collections::HashMap;
    // Edges of an element in counter-clockwise order: (corner a, mid, corner b).
    const EDGES: [(usize, usize, usize); 4] = [(0, 4, 1), (1, 5, 2), (2, 6, 3), (3, 7, 0)];
    let mut count: HashMap<(usize, usize), usize> = HashMap::new();
    for el in elements {
        for &(a, _, b) in &EDGES {
            *count
                .entry((el[a].min(el[b]), el[a].max(el[b])))
                .or_insert(0) += 1;
        }
    }
    // Directed boundary edges: start corner → (mid, end corner).
    let mut next: HashMap<usize, (usize, usize)> = HashMap::new();
    for el in elements {
        for &(a, m, b) in &EDGES {
            if count.get(&(el[a].min(el[b]), el[a].max(el[b]))) == Some(&1) {
                next.insert(el[a], (el[m], el[b]));
            }
        }
    }
    let Some(&start) = elements.first().map(|e| &e[0]) else {
        return vec![];
    };
    let mut loop_nodes = Vec::new();
    let mut at = start;
    for _ in 0..next.len() {
        let Some(&(m, b)) = next.get(&at) else {
            break;
        };
        loop_nodes.push(at);
        loop_nodes.push(m);
        at = b;
        if at == start {
            break;
        }
    }
    loop_nodes
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seg(d_mm: f64, l_mm: f64) -> MeshSegment {
        MeshSegment {
            radius_m: d_mm / 2000.0,
            length_m: l_mm / 1000.0,
            density_kg_m3: 7850.0,
        }
    }

    #[test]
    fn a_step_shares_the_smaller_sections_nodes() {
        let mesh = SolidMesh::new(&[seg(30.0, 12.0), seg(20.0, 9.0)], 0.003);
        // Radial grid 0, 2.5, 5, 7.5, 10 (to the small radius), 12.5, 15 mm.
        let at_step: Vec<[f64; 2]> = mesh
            .nodes
            .iter()
            .copied()
            .filter(|p| (p[1] - 0.012).abs() < 1e-12)
            .collect();
        assert_eq!(at_step.len(), 13); // 2·6 + 1 on the larger face
                                       // Every element node of the small segment at z = 12 mm is one of those nodes.
        let mut shared = 0;
        for (e, el) in mesh.elements.iter().enumerate() {
            if mesh.element_segment[e] == 1 {
                for &n in el {
                    if (mesh.nodes[n][1] - 0.012).abs() < 1e-12 {
                        assert!(mesh.nodes[n][0] <= 0.010 + 1e-12);
                        shared += 1;
                    }
                }
            }
        }
        assert!(shared > 0);
        // No duplicated node positions.
        for i in 0..mesh.nodes.len() {
            for j in 0..i {
                let (a, b) = (mesh.nodes[i], mesh.nodes[j]);
                assert!((a[0] - b[0]).abs() + (a[1] - b[1]).abs() > 1e-9, "{i} {j}");
            }
        }
        // Outline: axis, top face, the outer surface with the step, the fixed face.
        let n_out = mesh.outline.len();
        let pts: Vec<[f64; 2]> = mesh.outline.iter().map(|&i| mesh.nodes[i]).collect();
        let area2: f64 = (0..n_out)
            .map(|i| {
                let (a, b) = (pts[i], pts[(i + 1) % n_out]);
                a[0] * b[1] - b[0] * a[1]
            })
            .sum();
        let want = 0.015 * 0.012 + 0.010 * 0.009;
        assert!((0.5 * area2 - want).abs() < 1e-12, "{}", 0.5 * area2);
    }

    #[test]
    fn element_sizes_do_not_exceed_the_mesh_size() {
        let mesh = SolidMesh::new(&[seg(30.0, 290.0)], 0.003);
        assert_eq!(mesh.elements.len(), 5 * 97);
        for c in &mesh.cells {
            assert!(c.dr_m <= 0.003 + 1e-12 && c.dz_m <= 0.003 + 1e-12);
        }
        // Q8 nodes: 97 corner layers of 11 + 1 more, 97 mid layers of 6.
        assert_eq!(mesh.nodes.len(), 98 * 11 + 97 * 6);
    }
}
