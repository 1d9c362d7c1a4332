//! Writers of the run folder: VTK XML (.vti, .vtp, .pvd), series.csv, PNG images and plots.

pub mod font;
pub mod image;
pub mod plot;
pub mod pvd;
pub mod series;
pub mod vti;
pub mod vtp;

/// Float width of binary VTK arrays.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FloatWidth {
    /// Float32.
    F32,
    /// Float64.
    F64,
}

/// Append one raw little-endian array to `buf` with its UInt64 byte-count header, as VTK's
/// appended raw encoding with `header_type="UInt64"` expects; returns the array's offset.
pub(crate) fn append_array(buf: &mut Vec<u8>, values: &[f64], width: FloatWidth) -> usize {
    let offset = buf.len();
    let bytes = values.len() * if width == FloatWidth::F32 { 4 } else { 8 };
    buf.extend_from_slice(&(bytes as u64).to_le_bytes());
    for &v in values {
        match width {
            FloatWidth::F32 => buf.extend_from_slice(&(v as f32).to_le_bytes()),
            FloatWidth::F64 => buf.extend_from_slice(&v.to_le_bytes()),
        }
    }
    offset
}

/// Append Int64 values (connectivity, offsets, ids).
pub(crate) fn append_i64(buf: &mut Vec<u8>, values: &[i64]) -> usize {
    let offset = buf.len();
    buf.extend_from_slice(&((values.len() * 8) as u64).to_le_bytes());
    for &v in values {
        buf.extend_from_slice(&v.to_le_bytes());
    }
    offset
}

pub(crate) fn type_name(width: FloatWidth) -> &'static str {
    match width {
        FloatWidth::F32 => "Float32",
        FloatWidth::F64 => "Float64",
    }
}

/// Write `header`, then the appended binary block, then the closing tags.
pub(crate) fn write_appended(path: &std::path::Path, header: &str, data: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    f.write_all(header.as_bytes())?;
    f.write_all(b"  <AppendedData encoding=\"raw\">\n   _")?;
    f.write_all(data)?;
    f.write_all(b"\n  </AppendedData>\n</VTKFile>\n")?;
    f.flush()
}
