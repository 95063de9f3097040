//! Degrees of freedom: 5 per node, LPR nodes first, and the map between all DOFs and the free ones
//! (those left after the fixed torsional drive conditions are removed).

/// DOFs per node: x, y, θx, θy, θz.
pub const DOF_PER_NODE: usize = 5;

/// The five DOFs of a node, in their order within the node (docs/physics.md section 1):
/// translations x, y; rotations θx (about x), θy (about y); torsion θz (about the shaft axis z).
/// Bending kinematics: dx/dz = +θy, dy/dz = −θx.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Dof {
    X = 0,
    Y = 1,
    ThetaX = 2,
    ThetaY = 3,
    ThetaZ = 4,
}

impl Dof {
    pub const ALL: [Dof; DOF_PER_NODE] = [Dof::X, Dof::Y, Dof::ThetaX, Dof::ThetaY, Dof::ThetaZ];

    /// Index of this DOF of global node `node` in the full DOF vector.
    pub fn of_node(self, node: usize) -> usize {
        node * DOF_PER_NODE + self as usize
    }

    pub fn is_lateral(self) -> bool {
        self != Dof::ThetaZ
    }
}

/// Which DOFs are free, and where each lives in the reduced (free) vector.
#[derive(Debug, Clone, PartialEq)]
pub struct DofMap {
    /// For every full DOF, its index among the free DOFs, or `None` when constrained.
    free_index: Vec<Option<usize>>,
    /// For every free DOF, its full index.
    full_index: Vec<usize>,
}

impl DofMap {
    /// A map for `full_count` DOFs of which `constrained` (full indices) are removed.
    pub fn new(full_count: usize, constrained: &[usize]) -> DofMap {
        let mut free_index = vec![None; full_count];
        let mut full_index = Vec::with_capacity(full_count);
        for (full, slot) in free_index.iter_mut().enumerate() {
            if !constrained.contains(&full) {
                *slot = Some(full_index.len());
                full_index.push(full);
            }
        }
        DofMap { free_index, full_index }
    }

    /// Number of DOFs before constraints (5 × nodes).
    pub fn full_count(&self) -> usize {
        self.free_index.len()
    }

    /// Number of free DOFs (the size of the model's matrices).
    pub fn free_count(&self) -> usize {
        self.full_index.len()
    }

    /// Free index of a full DOF, `None` when it is constrained.
    pub fn free(&self, full: usize) -> Option<usize> {
        self.free_index[full]
    }

    /// Full index of a free DOF.
    pub fn full(&self, free: usize) -> usize {
        self.full_index[free]
    }

    /// Node and DOF kind of a free DOF.
    pub fn node_dof(&self, free: usize) -> (usize, Dof) {
        let full = self.full_index[free];
        (full / DOF_PER_NODE, Dof::ALL[full % DOF_PER_NODE])
    }
}
