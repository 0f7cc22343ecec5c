"""ParaView check and picture of a fixed-sphere run (pvpython, ParaView 5.11).

usage (from the repository root):
  ../shared/tools/paraview-run RUN_DIR tools/pv_fixed_sphere.py [PNG_NAME]
Opens RUN_DIR/fields.pvd, prints each cell array with its range, and renders a slice through
the sphere centre coloured by the streamwise gas velocity, with the α_s = 0.5 contour, to
RUN_DIR/PNG_NAME (default fixed_sphere_slice.png).
"""
import sys
from paraview.simple import *  # noqa: F401,F403

name = sys.argv[1] if len(sys.argv) > 1 else "fixed_sphere_slice.png"
reader = PVDReader(FileName="/data/fields.pvd")
reader.UpdatePipeline()
info = reader.GetDataInformation()
print("cells:", info.GetNumberOfCells())
for a in reader.CellData:
    print("array", a.Name, "components", a.GetNumberOfComponents(), "range", a.GetRange(-1 if a.GetNumberOfComponents() > 1 else 0))

points = CellDatatoPointData(Input=reader)
sphere = Contour(Input=points, ContourBy=["POINTS", "sphere_fraction"], Isosurfaces=[0.5])
bounds = info.GetBounds()
centre_y = 0.5 * (bounds[2] + bounds[3])
cut = Slice(Input=reader)
cut.SliceType.Origin = [0.5 * (bounds[0] + bounds[1]), centre_y, 0.5 * (bounds[4] + bounds[5])]
cut.SliceType.Normal = [0, 1, 0]

view = CreateRenderView()
view.ViewSize = [800, 900]
view.OrientationAxesVisibility = 0
shown = Show(cut, view)
ColorBy(shown, ("CELLS", "gas_velocity", "Z"))
lut = GetColorTransferFunction("gas_velocity")
lut.ApplyPreset("Cool to Warm", True)
shown.SetScalarBarVisibility(view, True)
bar = GetScalarBar(lut, view)
bar.Title = "u_z (m/s)"
bar.ComponentTitle = ""
surf = Show(sphere, view)
surf.DiffuseColor = [0.1, 0.1, 0.1]
surf.Representation = "Wireframe"
Render(view)
view.CameraPosition = [0.075, -0.9, 0.2]
view.CameraFocalPoint = [0.075, 0.075, 0.2]
view.CameraViewUp = [0, 0, 1]
view.CameraParallelProjection = 1
view.CameraParallelScale = 0.06
Render(view)
SaveScreenshot(f"/data/{name}", view, ImageResolution=[800, 900])
print("wrote", name)
