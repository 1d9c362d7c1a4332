//! Boundary kinds of the six box faces.

/// One of the six faces of the box.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Face {
    /// x = 0
    XMin,
    /// x = Lx
    XMax,
    /// y = 0
    YMin,
    /// y = Ly
    YMax,
    /// z = 0
    ZMin,
    /// z = Lz
    ZMax,
}

impl Face {
    /// All faces in the order x_min, x_max, y_min, y_max, z_min, z_max.
    pub const ALL: [Face; 6] = [Face::XMin, Face::XMax, Face::YMin, Face::YMax, Face::ZMin, Face::ZMax];
    /// Axis the face is normal to (0, 1, 2).
    pub fn axis(self) -> usize {
        self as usize / 2
    }
    /// True for the high face of its axis.
    pub fn is_max(self) -> bool {
        self as usize % 2 == 1
    }
    /// The face name used in case files: `x_min` ... `z_max`.
    pub fn name(self) -> &'static str {
        ["x_min", "x_max", "y_min", "y_max", "z_min", "z_max"][self as usize]
    }
    /// Outward unit normal of the face.
    pub fn outward_normal(self) -> [f64; 3] {
        let mut n = [0.0; 3];
        n[self.axis()] = if self.is_max() { 1.0 } else { -1.0 };
        n
    }
}

/// How a box face treats the flow.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum BoundaryKind {
    /// No-slip, impermeable wall.
    Wall,
    /// Free-slip, impermeable wall (zero shear stress).
    Slip,
    /// Pressure outlet at the given gauge pressure, Pa.
    Outlet {
        /// Prescribed pressure, Pa.
        pressure: f64,
    },
    /// Periodic with the opposite face.
    Periodic,
}

impl BoundaryKind {
    /// True for walls of either kind (no flux through the face).
    pub fn is_wall(&self) -> bool {
        matches!(self, BoundaryKind::Wall | BoundaryKind::Slip)
    }
}

/// Boundary kind of each face, indexed as [`Face::ALL`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FaceBoundaries(pub [BoundaryKind; 6]);

impl FaceBoundaries {
    /// All six faces no-slip walls.
    pub fn walls() -> Self {
        FaceBoundaries([BoundaryKind::Wall; 6])
    }
    /// Kind of one face.
    pub fn get(&self, f: Face) -> BoundaryKind {
        self.0[f as usize]
    }
}
