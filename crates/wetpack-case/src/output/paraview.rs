//! A ParaView state for a 3D run (`paraview_state.py` in the run folder): the cell fields on
//! the x-z and y-z slices through the grid's middle, and a 3D view of the interface (colour
//! 1/2) with the grains drawn as spheres of their radii. It is a Python state file: ParaView's
//! File > Load State opens it, and `pvpython paraview_state.py --screenshot` renders the last
//! output of both views to `images/paraview_slices.png` and `images/paraview_3d.png`.

use std::fmt::Write as _;

/// What the state shows.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpec {
    /// The point both slices pass through, m: the centre of the middle cell row along y and
    /// of the middle column along x, as the side view's images cut.
    pub centre: [f64; 3],
    /// The field the slices are coloured by (`colour` when written, else the first field).
    pub field: String,
    /// Whether `colour` is written, so that the interface can be drawn.
    pub interface: bool,
    /// Whether grains are written (`particles.pvd`).
    pub grains: bool,
}

/// The Python text of the state.
pub fn paraview_state(spec: &StateSpec) -> String {
    let mut s = String::new();
    let [x, y, z] = spec.centre;
    let _ = writeln!(s, "# ParaView state of this Wetpack run: the field '{}' on the x-z and y-z", spec.field);
    let _ = writeln!(s, "# slices through the grid's middle and a 3D view of the run. Open it with File > Load");
    let _ = writeln!(s, "# State (a Python state file), or render the last output of both views to PNG with");
    let _ = writeln!(s, "#   pvpython paraview_state.py --screenshot");
    s.push_str(
        "import os\nimport sys\nfrom paraview.simple import *\n\n\
         HERE = os.path.dirname(os.path.abspath(__file__))\n",
    );
    let _ = writeln!(s, "CENTRE = [{x:e}, {y:e}, {z:e}]");
    let _ = writeln!(s, "FIELD = {:?}", spec.field);
    s.push_str(
        r#"
fields = PVDReader(registrationName="fields", FileName=os.path.join(HERE, "fields.pvd"))
fields.UpdatePipelineInformation()
times = list(fields.TimestepValues) if hasattr(fields.TimestepValues, "__len__") else [fields.TimestepValues]
scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
if times:
    scene.AnimationTime = times[-1]

slices = []
for name, normal in (("x-z slice", [0.0, 1.0, 0.0]), ("y-z slice", [1.0, 0.0, 0.0])):
    cut = Slice(registrationName=name, Input=fields)
    cut.SliceType = "Plane"
    cut.SliceType.Origin = CENTRE
    cut.SliceType.Normal = normal
    slices.append(cut)

view_slices = GetActiveViewOrCreate("RenderView")
for cut in slices:
    shown = Show(cut, view_slices)
    ColorBy(shown, ("CELLS", FIELD))
    shown.SetScalarBarVisibility(view_slices, True)
view_slices.CameraPosition = [CENTRE[0] - 3.0 * CENTRE[2], CENTRE[1] - 4.0 * CENTRE[2], 2.0 * CENTRE[2]]
view_slices.CameraFocalPoint = CENTRE
view_slices.CameraViewUp = [0.0, 0.0, 1.0]
view_slices.ResetCamera()

view_3d = CreateView("RenderView")
try:
    layout = GetLayout(view_slices)
    layout.SplitHorizontal(0, 0.5)
    layout.AssignView(2, view_3d)
except Exception:
    pass
SetActiveView(view_3d)
outline = Show(Outline(registrationName="box", Input=fields), view_3d)
"#,
    );
    if spec.interface {
        s.push_str(
            r#"points = CellDatatoPointData(registrationName="fields on points", Input=fields)
interface = Contour(registrationName="interface", Input=points)
interface.ContourBy = ["POINTS", "colour"]
interface.Isosurfaces = [0.5]
shown = Show(interface, view_3d)
ColorBy(shown, None)
shown.DiffuseColor = [0.2, 0.4, 0.9]
"#,
        );
    }
    if spec.grains {
        s.push_str(
            r#"grains = PVDReader(registrationName="grains", FileName=os.path.join(HERE, "particles.pvd"))
spheres = Glyph(registrationName="spheres", Input=grains, GlyphType="Sphere")
spheres.ScaleArray = ["POINTS", "radius"]
spheres.ScaleFactor = 2.0
spheres.GlyphMode = "All Points"
spheres.GlyphType.ThetaResolution = 16
spheres.GlyphType.PhiResolution = 12
shown = Show(spheres, view_3d)
ColorBy(shown, ("POINTS", "dislocation"))
shown.SetScalarBarVisibility(view_3d, True)
"#,
        );
    }
    s.push_str(
        r#"view_3d.CameraPosition = [CENTRE[0] - 3.0 * CENTRE[2], CENTRE[1] - 4.0 * CENTRE[2], 3.0 * CENTRE[2]]
view_3d.CameraFocalPoint = CENTRE
view_3d.CameraViewUp = [0.0, 0.0, 1.0]
view_3d.ResetCamera()
Render(view_3d)

if "--screenshot" in sys.argv:
    os.makedirs(os.path.join(HERE, "images"), exist_ok=True)
    SaveScreenshot(os.path.join(HERE, "images", "paraview_slices.png"), view_slices, ImageResolution=[800, 600])
    SaveScreenshot(os.path.join(HERE, "images", "paraview_3d.png"), view_3d, ImageResolution=[800, 600])
"#,
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The state reads the run's two collections, cuts both slices through the given point
    /// and draws the interface and the spheres only when they are written.
    #[test]
    fn state_names_what_the_run_wrote() {
        let spec = StateSpec { centre: [1.0, 2.0, 3.0], field: "colour".into(), interface: true, grains: true };
        let s = paraview_state(&spec);
        assert!(s.contains("CENTRE = [1e0, 2e0, 3e0]") && s.contains("FIELD = \"colour\""));
        assert!(s.contains("fields.pvd") && s.contains("particles.pvd") && s.contains("Isosurfaces = [0.5]"));
        let bare = paraview_state(&StateSpec { field: "pressure".into(), interface: false, grains: false, ..spec });
        assert!(!bare.contains("particles.pvd") && !bare.contains("Contour(") && bare.contains("\"pressure\""));
    }
}
