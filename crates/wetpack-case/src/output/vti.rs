//! VTK XML ImageData (.vti): cell fields of the owned cells, binary appended data.

use super::{type_name, write_via_partial, FloatWidth};
use std::fmt::Write as _;
use std::io::Write as _;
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
    let bytes_per = if width == FloatWidth::F32 { 4 } else { 8 };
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
    // Each array's offset in the appended block: its 8-byte length, then its values.
    let mut off = 0;
    for a in arrays {
        assert_eq!(a.values.len(), n * a.components, "array {} has the wrong length", a.name);
        let _ = writeln!(
            xml,
            "        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"appended\" offset=\"{off}\"/>",
            type_name(width),
            a.name,
            a.components
        );
        off += 8 + a.values.len() * bytes_per;
    }
    let _ = writeln!(xml, "      </CellData>");
    let _ = writeln!(xml, "    </Piece>");
    let _ = writeln!(xml, "  </ImageData>");
    // The values go to the file as they are encoded: no copy of the fields in memory.
    write_via_partial(path, |f| {
        f.write_all(xml.as_bytes())?;
        f.write_all(b"  <AppendedData encoding=\"raw\">\n   _")?;
        for a in arrays {
            f.write_all(&((a.values.len() * bytes_per) as u64).to_le_bytes())?;
            for &v in a.values {
                match width {
                    FloatWidth::F32 => f.write_all(&(v as f32).to_le_bytes())?,
                    FloatWidth::F64 => f.write_all(&v.to_le_bytes())?,
                }
            }
        }
        f.write_all(b"\n  </AppendedData>\n</VTKFile>\n")
    })
}
