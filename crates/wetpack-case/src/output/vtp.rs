//! VTK XML PolyData (.vtp): grains as points with radius, velocity, spin, forces.

use super::{append_array, append_i64, type_name, write_appended, FloatWidth};
use std::fmt::Write as _;
use std::path::Path;
use wetpack_dem::vec3::V3;
use wetpack_dem::Grains;

/// Write the grains as a vertex cloud with per-grain data.
pub fn write_grains_vtp(path: &Path, g: &Grains) -> std::io::Result<()> {
    let n = g.len();
    let w = FloatWidth::F64;
    let flat = |v: &[[f64; 3]]| -> Vec<f64> { v.iter().flat_map(|x| x.iter().copied()).collect() };
    let mut data = Vec::new();
    let mut xml = String::new();
    let _ = writeln!(xml, "<?xml version=\"1.0\"?>");
    let _ =
        writeln!(xml, "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">");
    let _ = writeln!(xml, "  <PolyData>");
    let _ = writeln!(xml, "    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">");
    let off = append_array(&mut data, &flat(&g.pos), w);
    let _ = writeln!(xml, "      <Points>");
    let _ = writeln!(xml, "        <DataArray type=\"{}\" Name=\"position\" NumberOfComponents=\"3\" format=\"appended\" offset=\"{off}\"/>", type_name(w));
    let _ = writeln!(xml, "      </Points>");
    let _ = writeln!(xml, "      <PointData Scalars=\"radius\" Vectors=\"velocity\">");
    let disloc: Vec<f64> =
        (0..n).map(|i| ((0..3).map(|a| (g.pos[i][a] - g.start_pos[i][a]).powi(2)).sum::<f64>()).sqrt()).collect();
    let fixed: Vec<f64> = g.fixed.iter().map(|&f| f as u8 as f64).collect();
    let displacement: Vec<V3> = (0..n).map(|i| std::array::from_fn(|a| g.pos[i][a] - g.start_pos[i][a])).collect();
    let arrays: [(&str, usize, Vec<f64>); 11] = [
        ("radius", 1, g.radius.clone()),
        ("velocity", 3, flat(&g.vel)),
        ("spin", 3, flat(&g.omega)),
        ("force", 3, flat(&g.force)),
        ("fluid_force", 3, flat(&g.ext_force)),
        ("fluid_torque", 3, flat(&g.ext_torque)),
        ("contact_force", 3, flat(&g.contact_force)),
        ("normal_contact_force", 1, g.normal_force_sum.clone()),
        ("dislocation", 1, disloc),
        ("displacement", 3, flat(&displacement)),
        ("fixed", 1, fixed),
    ];
    for (name, comp, vals) in &arrays {
        let off = append_array(&mut data, vals, w);
        let _ = writeln!(
            xml,
            "        <DataArray type=\"{}\" Name=\"{name}\" NumberOfComponents=\"{comp}\" format=\"appended\" offset=\"{off}\"/>",
            type_name(w)
        );
    }
    let ids: Vec<i64> = (0..n as i64).collect();
    let grain_ids: Vec<i64> = g.id.iter().map(|&i| i as i64).collect();
    let off_id = append_i64(&mut data, &grain_ids);
    let _ = writeln!(xml, "        <DataArray type=\"Int64\" Name=\"id\" format=\"appended\" offset=\"{off_id}\"/>");
    let _ = writeln!(xml, "      </PointData>");
    let conn = append_i64(&mut data, &ids);
    let offsets: Vec<i64> = (1..=n as i64).collect();
    let offs = append_i64(&mut data, &offsets);
    let _ = writeln!(xml, "      <Verts>");
    let _ = writeln!(
        xml,
        "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"appended\" offset=\"{conn}\"/>"
    );
    let _ = writeln!(xml, "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"appended\" offset=\"{offs}\"/>");
    let _ = writeln!(xml, "      </Verts>");
    let _ = writeln!(xml, "    </Piece>");
    let _ = writeln!(xml, "  </PolyData>");
    write_appended(path, &xml, &data)
}
