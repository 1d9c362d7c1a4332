//! Walls that grains collide with: planes and the inner side of a vertical cylinder.

use crate::vec3::{dot, V3};

/// A wall and its material index.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Wall {
    /// The half-space `(x - point) . normal >= 0` is open; `normal` is a unit vector.
    Plane {
        /// A point on the plane, m.
        point: V3,
        /// Unit normal pointing into the open side.
        normal: V3,
        /// Material index.
        material: usize,
    },
    /// The inside of a cylinder with axis along z through `centre` is open (a cell's rim).
    CylinderInner {
        /// Axis position (x, y), m.
        centre: [f64; 2],
        /// Radius, m.
        radius: f64,
        /// Material index.
        material: usize,
    },
}

/// Contact of a grain with a wall: overlap, normal into the grain side, effective radius and the
/// lever from the grain centre to the contact point.
#[derive(Debug, Clone, Copy, serde::Serialize, serde::Deserialize)]
pub struct WallContact {
    /// Overlap, m (> 0 in contact).
    pub overlap: f64,
    /// Unit normal from the wall towards the grain.
    pub normal: V3,
    /// Effective radius R*: R for a plane, R Rc / (Rc - R) for the concave cylinder.
    pub r_star: f64,
}

impl Wall {
    /// Material index of the wall.
    pub fn material(&self) -> usize {
        match self {
            Wall::Plane { material, .. } | Wall::CylinderInner { material, .. } => *material,
        }
    }

    /// Contact with a grain of centre `x` and radius `r`, or `None` when they do not touch.
    #[inline]
    pub fn contact(&self, x: V3, r: f64) -> Option<WallContact> {
        match *self {
            Wall::Plane { point, normal, .. } => {
                let s = dot([x[0] - point[0], x[1] - point[1], x[2] - point[2]], normal);
                let overlap = r - s;
                (overlap > 0.0).then_some(WallContact { overlap, normal, r_star: r })
            }
            Wall::CylinderInner { centre, radius, .. } => {
                let dx = x[0] - centre[0];
                let dy = x[1] - centre[1];
                let rho = (dx * dx + dy * dy).sqrt();
                let overlap = rho + r - radius;
                if overlap <= 0.0 || rho == 0.0 {
                    return None;
                }
                let normal = [-dx / rho, -dy / rho, 0.0];
                let r_star = if radius > r { r * radius / (radius - r) } else { r };
                Some(WallContact { overlap, normal, r_star })
            }
        }
    }
}
