//! Writers of the run folder: VTK XML (.vti, .vtp, .pvd), series.csv, PNG images and plots.

pub mod font;
pub mod image;
pub mod paraview;
pub mod plot;
pub mod pvd;
pub mod series;
pub mod view;
pub mod vti;
pub mod vtp;

use std::path::{Path, PathBuf};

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

/// The temporary name a file is written under before it is renamed into place:
/// `name.partial.ext` (the extension kept, for encoders that choose the format by it).
pub(crate) fn partial_path(path: &Path) -> PathBuf {
    let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let name = match path.extension() {
        Some(ext) => format!("{stem}.partial.{}", ext.to_string_lossy()),
        None => format!("{stem}.partial"),
    };
    path.with_file_name(name)
}

/// Write a file through [`partial_path`] and a rename, so that no reader (ParaView following a
/// run, a script, a restart) ever sees half a file: `fill` writes the whole content.
pub(crate) fn write_via_partial(
    path: &Path,
    fill: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> std::io::Result<()>,
) -> std::io::Result<()> {
    use std::io::Write;
    let tmp = partial_path(path);
    let mut f = std::io::BufWriter::new(std::fs::File::create(&tmp)?);
    fill(&mut f)?;
    f.flush()?;
    drop(f);
    std::fs::rename(&tmp, path)
}

/// Write `bytes` to `path` through a temporary file and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    write_via_partial(path, |f| f.write_all(bytes))
}

/// Write `header`, then the appended binary block, then the closing tags.
pub(crate) fn write_appended(path: &Path, header: &str, data: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    write_via_partial(path, |f| {
        f.write_all(header.as_bytes())?;
        f.write_all(b"  <AppendedData encoding=\"raw\">\n   _")?;
        f.write_all(data)?;
        f.write_all(b"\n  </AppendedData>\n</VTKFile>\n")
    })
}
