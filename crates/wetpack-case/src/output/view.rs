//! The plane a run's images and pattern metrics look at (`output.view`): the top view, each
//! pixel the mean over z of a column of cells, for cells and Hele-Shaw gaps; or the side view,
//! the x-z slice through the middle row of cells along y, for 3D packs filled from below.

use crate::schema::View;

impl View {
    /// The grid axes along the image's width and height: x and y from the top, x and z from
    /// the side.
    pub fn axes(self) -> [usize; 2] {
        match self {
            View::Top => [0, 1],
            View::Side => [0, 2],
        }
    }

    /// Pixels along the image's width and height for a grid of `cells`.
    pub fn pixels(self, cells: [usize; 3]) -> [usize; 2] {
        let [a, b] = self.axes();
        [cells[a], cells[b]]
    }

    /// The row of cells along y the side view cuts, `ny / 2`.
    pub fn slice_row(cells: [usize; 3]) -> usize {
        cells[1] / 2
    }

    /// The cell pixel `(u, v)` shows (for the top view, the column's bottom cell).
    pub fn cell(self, cells: [usize; 3], u: usize, v: usize) -> [usize; 3] {
        match self {
            View::Top => [u, v, 0],
            View::Side => [u, Self::slice_row(cells), v],
        }
    }

    /// The image of `values` (owned cells, x fastest): per pixel (width fastest) the mean of
    /// the column's finite values from the top, the slice's value from the side; NaN where
    /// there is none (solid, no fluid).
    pub fn project(self, cells: [usize; 3], values: &[f64]) -> Vec<f64> {
        let [nx, ny, nz] = cells;
        match self {
            View::Top => {
                let mut top = vec![0.0; nx * ny];
                let mut count = vec![0u32; nx * ny];
                for k in 0..nz {
                    for j in 0..ny {
                        for i in 0..nx {
                            let v = values[i + nx * (j + ny * k)];
                            if v.is_finite() {
                                top[i + nx * j] += v;
                                count[i + nx * j] += 1;
                            }
                        }
                    }
                }
                for (t, &n) in top.iter_mut().zip(&count) {
                    *t = if n > 0 { *t / n as f64 } else { f64::NAN };
                }
                top
            }
            View::Side => (0..nz)
                .flat_map(|k| (0..nx).map(move |i| self.cell(cells, i, k)))
                .map(|[i, j, k]| values[i + nx * (j + ny * k)])
                .collect(),
        }
    }

    /// The outline of a grain of radius `r` at `centre` (both in cells from the grid's low
    /// corner) in this view, `[u, v, radius]` in pixels: its circle from the top; from the
    /// side the section `sqrt(r^2 - d^2)` of a sphere `d` from the slice plane (None when it
    /// misses the plane). On a 2D grid the side view has nothing to cut.
    pub fn outline(self, cells: [usize; 3], centre: [f64; 3], r: f64) -> Option<[f64; 3]> {
        match self {
            View::Top => Some([centre[0], centre[1], r]),
            View::Side => {
                let d = centre[1] - (Self::slice_row(cells) as f64 + 0.5);
                (d.abs() < r).then(|| [centre[0], centre[2], (r * r - d * d).sqrt()])
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The top view averages each column's finite values; the side view reads the middle
    /// row's slice, x fastest and z up.
    #[test]
    fn views_project_the_grid() {
        let cells = [3, 4, 2];
        let values: Vec<f64> = (0..24).map(|c| if c == 1 { f64::NAN } else { c as f64 }).collect();
        let top = View::Top.project(cells, &values);
        assert_eq!(top.len(), 12);
        assert_eq!(top[0], 6.0);
        assert_eq!(top[1], 13.0);
        let side = View::Side.project(cells, &values);
        assert_eq!(View::Side.pixels(cells), [3, 2]);
        assert_eq!(side, vec![6.0, 7.0, 8.0, 18.0, 19.0, 20.0]);
    }

    /// A sphere whose centre lies `d` from the slice plane shows the circle `sqrt(r^2 - d^2)`.
    #[test]
    fn side_outline_is_the_section() {
        let cells = [10, 10, 10];
        let o = View::Side.outline(cells, [4.0, 5.5 + 3.0, 2.0], 5.0).unwrap();
        assert_eq!(o, [4.0, 2.0, 4.0]);
        assert!(View::Side.outline(cells, [4.0, 0.4, 2.0], 5.0).is_none());
        assert_eq!(View::Top.outline(cells, [4.0, 0.4, 2.0], 5.0), Some([4.0, 0.4, 5.0]));
    }
}
