//! The finite-element mesh implied by a rotor's sections: node positions and element properties.
//!
//! Used both by validation (to check that disks, bearings, drives and the rub section sit on nodes) and
//! by the assembly (to place elements), so the two can never disagree.

use super::{SectionConfig, ShaftConfig};

/// Two axial positions closer than this are the same node, m.
pub const NODE_TOLERANCE_M: f64 = 1e-6;

/// One beam element of a rotor's mesh.
#[derive(Debug, Clone, Copy)]
pub struct MeshElement<'a> {
    /// 0-based index of the element's first node; the second is `first_node + 1`.
    pub first_node: usize,
    pub length_m: f64,
    pub section: &'a SectionConfig,
}

impl ShaftConfig {
    /// Number of elements of the whole rotor.
    pub fn element_count(&self) -> usize {
        self.sections.iter().map(|s| s.elements).sum()
    }

    /// The elements from front to rear.
    pub fn mesh_elements(&self) -> Vec<MeshElement<'_>> {
        let mut elements = Vec::with_capacity(self.element_count());
        for section in &self.sections {
            for _ in 0..section.elements {
                elements.push(MeshElement {
                    first_node: elements.len(),
                    length_m: section.length_m / section.elements as f64,
                    section,
                });
            }
        }
        elements
    }

    /// Axial position of every node, m (one more than the elements).
    pub fn node_positions_m(&self) -> Vec<f64> {
        let mut z = vec![self.start_z_m];
        let mut current = self.start_z_m;
        for element in self.mesh_elements() {
            current += element.length_m;
            z.push(current);
        }
        z
    }

    /// 0-based node index from a 1-based `node` number or an axial position `z_m` (exactly one of them).
    /// The error says what was wrong, without the field path (the caller knows it).
    pub fn locate(&self, node: Option<usize>, z_m: Option<f64>) -> Result<usize, String> {
        let positions = self.node_positions_m();
        match (node, z_m) {
            (Some(_), Some(_)) => Err("give either `node` or `z_m`, not both".into()),
            (None, None) => Err("a position is required: give `node` (1-based) or `z_m`".into()),
            (Some(n), None) => {
                if (1..=positions.len()).contains(&n) {
                    Ok(n - 1)
                } else {
                    Err(format!("node {n} does not exist: the rotor has nodes 1..={}", positions.len()))
                }
            }
            (None, Some(z)) => {
                if !z.is_finite() {
                    return Err(format!("must be a finite number, got {z}"));
                }
                let (nearest, distance) = positions
                    .iter()
                    .enumerate()
                    .map(|(i, p)| (i, (p - z).abs()))
                    .min_by(|a, b| a.1.total_cmp(&b.1))
                    .expect("a rotor has at least one node");
                let first = positions[0];
                let last = positions[positions.len() - 1];
                if z < first - NODE_TOLERANCE_M || z > last + NODE_TOLERANCE_M {
                    Err(format!("z = {z} m is off the shaft, which spans {first} .. {last} m"))
                } else if distance > NODE_TOLERANCE_M {
                    Err(format!(
                        "z = {z} m is not at a mesh node; the nearest is node {} at z = {} m \
                         (split a section or change its element count)",
                        nearest + 1,
                        positions[nearest]
                    ))
                } else {
                    Ok(nearest)
                }
            }
        }
    }

    /// Sections of the elements that touch a node (one at the ends, two inside).
    pub fn sections_at_node(&self, node: usize) -> Vec<&SectionConfig> {
        self.mesh_elements()
            .into_iter()
            .filter(|e| e.first_node == node || e.first_node + 1 == node)
            .map(|e| e.section)
            .collect()
    }
}
