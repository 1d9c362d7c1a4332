//! VTK XML ImageData (.vti): cell fields of the owned cells, binary appended data.

use super::{append_array, type_name, write_appended, FloatWidth};
use std::fmt::Write as _;
use std::path::Path;

/// One cell array: a name, 1 or 3 components, values in x-fastest order.
pub struct CellArray<'a> {
    /// Array name shown in ParaView.
    pub name: &'a str,
    /// Components per cell (1 or 3).
    pub components: usize,
    /// `components * cells` values, x fastest, components interleaved.
    pub values: &'a [f64],
}

/// Write a .vti of `cells` cells of edge `h` with the low corner at `origin`.
pub fn write_vti(
    path: &Path,
    cells: [usize; 3],
    origin: [f64; 3],
    h: f64,
    arrays: &[CellArray],
    width: FloatWidth,
) -> std::io::Result<()> {
    let n: usize = cells.iter().product();
    let mut data = Vec::new();
    let mut xml = String::new();
    let ext = format!("0 {} 0 {} 0 {}", cells[0], cells[1], cells[2]);
    let _ = writeln!(xml, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        xml,
        "<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"
    );
    let _ = writeln!(
        xml,
        "  <ImageData WholeExtent=\"{ext}\" Origin=\"{:e} {:e} {:e}\" Spacing=\"{h:e} {h:e} {h:e}\">",
        origin[0], origin[1], origin[2]
    );
    let _ = writeln!(xml, "    <Piece Extent=\"{ext}\">");
    let _ = writeln!(xml, "      <CellData>");
    for a in arrays {
        assert_eq!(a.values.len(), n * a.components, "array {} has the wrong length", a.name);
        let off = append_array(&mut data, a.values, width);
        let _ = writeln!(
            xml,
            "        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"appended\" offset=\"{off}\"/>",
            type_name(width),
            a.name,
            a.components
        );
    }
    let _ = writeln!(xml, "      </CellData>");
    let _ = writeln!(xml, "    </Piece>");
    let _ = writeln!(xml, "  </ImageData>");
    write_appended(path, &xml, &data)
}
