"""Picture of one coupled run's output folder (pvpython, ParaView 5.11).

usage (from the repository root; paraview-run mounts RUN_DIR at /data):
  ../shared/tools/paraview-run RUN_DIR tools/pv_render_run.py /data [--label NNNN|final] [--out /data/PNG]
or, with a pvpython of one's own:
  pvpython tools/pv_render_run.py RUN_DIR [--label NNNN|final] [--out PNG] [--size W H]
      [--particle-color velocity|fluid_force|contact_force]

Shows, in one view: the void_iso (eps = 0.8) isosurface, semi-transparent; each sphere at its
true diameter (opacity --sphere-opacity, default 0.35: the trajectory lies inside it); the sphere
trajectories (whole run) coloured by time; the bed particles of the back half (y > box/2) as small
spheres of their radius, coloured by speed (or by the magnitude of --particle-color: fluid_force or
contact_force, written with output.particle_forces = true); the box outline; and a note with t, d_s and
rho_s / rho_b (rho_b = --rho-b, default the bed's measured bulk density from summary.json, with
the nominal ratio of bed.nominal_bulk_density beside it).
Default label: the middle snapshot of fields.pvd (final if there is only one); default out:
RUN_DIR/render.png. Prints what it read, and says so when a file or array is missing.
"""
import argparse
import glob
import json
import math
import os
import xml.etree.ElementTree as ET

from paraview.simple import *  # noqa: F401,F403

ap = argparse.ArgumentParser(description="render one coupled run folder to a PNG")
ap.add_argument("run_dir")
ap.add_argument("--label", help="snapshot label: NNNN or final (default: middle of fields.pvd)")
ap.add_argument("--out", help="PNG path (default RUN_DIR/render.png)")
ap.add_argument("--size", type=int, nargs=2, default=[1200, 900], metavar=("W", "H"))
ap.add_argument("--sphere-opacity", type=float, default=0.35,
                help="below 1 so that the trajectory inside the sphere shows")
ap.add_argument("--particle-color", default="velocity",
                help="particles.vtp point array whose magnitude colours the bed (velocity, "
                     "fluid_force or contact_force; the forces need output.particle_forces = true)")
ap.add_argument("--rho-b", type=float, help="bed bulk density (kg/m^3) for the note (default: summary.json's)")
args = ap.parse_args()
run = os.path.abspath(args.run_dir)
out = args.out or os.path.join(run, "render.png")


def pvd_entries(name):
    """(label, time) of each DataSet in RUN_DIR/name, in file order; [] if absent."""
    path = os.path.join(run, name)
    if not os.path.exists(path):
        return []
    rows = []
    for ds in ET.parse(path).getroot().iter("DataSet"):
        stem = os.path.splitext(ds.get("file"))[0]
        rows.append((stem.rsplit("_", 1)[-1], float(ds.get("timestep", "nan"))))
    return rows


entries = pvd_entries("fields.pvd")
if args.label:
    label = args.label
elif len(entries) > 1:
    label = entries[(len(entries) - 1) // 2][0]
else:
    label = "final"
t = dict(entries).get(label, float("nan"))
summary = {}
if os.path.exists(os.path.join(run, "summary.json")):
    with open(os.path.join(run, "summary.json")) as f:
        summary = json.load(f)
par = summary.get("parameters", {})
print(f"run {run}: label {label}, t = {t:g} s, {len(entries)} snapshots in fields.pvd")


def reader(name, cls):
    """XML reader of RUN_DIR/name, or None (with a note) if the file is missing."""
    path = os.path.join(run, name)
    if not os.path.exists(path):
        print("missing:", name)
        return None
    r = cls(FileName=[path])
    r.UpdatePipeline()
    info = r.GetDataInformation()
    arrays = [a.Name for a in r.PointData] + [a.Name for a in r.CellData]
    print(f"read {name}: {info.GetNumberOfPoints()} points, {info.GetNumberOfCells()} cells, arrays {arrays}")
    return r


def has(src, array):
    ok = src is not None and array in src.PointData.keys()
    if src is not None and not ok:
        print(f"array '{array}' missing in", src.FileName[0])
    return ok


fields = reader(f"fields_{label}.vti", XMLImageDataReader)
iso = reader(f"void_iso_{label}.vtp", XMLPolyDataReader)
parts = reader(f"particles_{label}.vtp", XMLPolyDataReader)
spheres = reader(f"spheres_{label}.vtp", XMLPolyDataReader)
trajs = [reader(os.path.basename(p), XMLPolyDataReader)
         for p in sorted(glob.glob(os.path.join(run, "trajectory_sphere*.vtp")))]

# box: the fields' bounds, else grid.box from summary.json
if fields is not None:
    box = fields.GetDataInformation().GetBounds()
else:
    b = par.get("grid.box", [0.08, 0.08, 0.2])
    box = (0, b[0], 0, b[1], 0, b[2])
lx, ly, lz = box[1] - box[0], box[3] - box[2], box[5] - box[4]
ymid = 0.5 * (box[2] + box[3])

view = CreateRenderView()
view.ViewSize = list(args.size)
view.OrientationAxesVisibility = 0
view.Background = [1, 1, 1]
try:
    view.UseColorPaletteForBackground = 0  # 5.11: else the palette overrides Background
except AttributeError:
    pass
view.EnableRenderOnInteraction = 0

if fields is not None:
    o = Show(Outline(Input=fields), view)
    o.DiffuseColor = o.AmbientColor = [0.2, 0.2, 0.2]
    o.LineWidth = 1.5

# bed particles (kind 0), back half only, as spheres of their radius coloured by |velocity|
if parts is not None:
    bed = parts
    if has(parts, "kind"):
        bed = Threshold(Input=parts, Scalars=["POINTS", "kind"], LowerThreshold=-0.5, UpperThreshold=0.5)
    back = Clip(Input=bed, ClipType="Plane", Invert=0)  # Invert=0 keeps n.(x - o) > 0
    back.ClipType.Origin = [0.5 * (box[0] + box[1]), ymid, 0.5 * (box[4] + box[5])]
    back.ClipType.Normal = [0, 1, 0]
    pd = Show(back, view)
    pd.SetRepresentationType("Point Gaussian")
    pd.ShaderPreset = "Sphere"
    if has(parts, "radius"):
        pd.ScaleByArray = 1
        pd.SetScaleArray = ["POINTS", "radius"]
        pd.UseScaleFunction = 0  # radius array used as is (m)
        pd.GaussianRadius = 1.0
    else:
        pd.GaussianRadius = 0.5 * par.get("bed.particle_diameter", 0.002)
    colour = args.particle_color
    if colour != "velocity" and not has(parts, colour):
        print(f"colouring by velocity instead of {colour} (run with --set output.particle_forces=true)")
        colour = "velocity"
    if colour != "velocity":
        ColorBy(pd, ("POINTS", colour, "Magnitude"))
        flut = GetColorTransferFunction(colour)
        flut.ApplyPreset("Inferno (matplotlib)", True)
        pd.SetScalarBarVisibility(view, True)
        fbar = GetScalarBar(flut, view)
        fbar.Title = f"|{colour}| (N)"
        fbar.ComponentTitle = ""
        fbar.WindowLocation = "Any Location"
        fbar.Position = [0.89, 0.08]
        fbar.ScalarBarLength = 0.33
        fbar.TitleColor = fbar.LabelColor = [0, 0, 0]
        fbar.RangeLabelFormat = fbar.LabelFormat = "%-#.1e"
    elif has(parts, "velocity"):
        ColorBy(pd, ("POINTS", "velocity", "Magnitude"))
        vlut = GetColorTransferFunction("velocity")
        vlut.ApplyPreset("Grayscale", True)  # grey bed, darker = slower
        vlut.RescaleTransferFunction(0.0, 0.5)
        vlut.AutomaticRescaleRangeMode = "Never"
        vlut.RGBPoints = [0.0, 0.45, 0.45, 0.45, 0.5, 0.95, 0.85, 0.6]  # grey -> sand
        pd.SetScalarBarVisibility(view, True)
        vbar = GetScalarBar(vlut, view)
        vbar.Title = "particle speed (m/s)"
        vbar.ComponentTitle = ""
        vbar.WindowLocation = "Any Location"
        vbar.Position = [0.89, 0.08]
        vbar.ScalarBarLength = 0.33
        vbar.TitleColor = vbar.LabelColor = [0, 0, 0]
        vbar.RangeLabelFormat = vbar.LabelFormat = "%-#.2f"
    else:
        pd.ColorArrayName = ["POINTS", ""]
        pd.DiffuseColor = pd.AmbientColor = [0.6, 0.6, 0.6]

# spheres: true diameter (Glyph sphere source has radius 0.5, so scale by "diameter")
centres = []
if spheres is not None:
    ss = spheres
    if has(spheres, "diameter"):
        g = Glyph(Input=spheres, GlyphType="Sphere")
        g.ScaleArray = ["POINTS", "diameter"]
        g.ScaleFactor = 1.0
        g.OrientationArray = ["POINTS", "No orientation array"]
        g.GlyphMode = "All Points"
        g.GlyphType.ThetaResolution = 64
        g.GlyphType.PhiResolution = 64
        ss = g
    sd = Show(ss, view)
    sd.ColorArrayName = ["POINTS", ""]
    sd.DiffuseColor = sd.AmbientColor = [0.95, 0.55, 0.45]
    sd.Specular = 0.4
    sd.Opacity = args.sphere_opacity
    if ss is spheres:
        sd.SetRepresentationType("Points")
        sd.PointSize = 20
        sd.RenderPointsAsSpheres = 1
    b = spheres.GetDataInformation().GetBounds()
    centres = [0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])]

# eps = 0.8 isosurface (bubbles, bed surface)
if iso is not None and iso.GetDataInformation().GetNumberOfPoints() > 0:
    isd = Show(iso, view)
    isd.ColorArrayName = ["POINTS", ""]
    isd.DiffuseColor = isd.AmbientColor = [0.2, 0.5, 0.9]
    isd.Opacity = 0.35
    isd.Specular = 0.3

# trajectories coloured by time
for tr in [x for x in trajs if x is not None]:
    td = Show(tr, view)
    td.LineWidth = 7.0
    td.RenderLinesAsTubes = 1
    if has(tr, "time"):
        ColorBy(td, ("POINTS", "time"))
        tlut = GetColorTransferFunction("time")
        tlut.ApplyPreset("Viridis (matplotlib)", True)
        td.SetScalarBarVisibility(view, True)
        tbar = GetScalarBar(tlut, view)
        tbar.Title = "trajectory time (s)"
        tbar.ComponentTitle = ""
        tbar.WindowLocation = "Any Location"
        tbar.Position = [0.89, 0.55]
        tbar.ScalarBarLength = 0.33
        tbar.TitleColor = tbar.LabelColor = [0, 0, 0]
        tbar.RangeLabelFormat = tbar.LabelFormat = "%-#.2f"
    else:
        td.ColorArrayName = ["POINTS", ""]
        td.DiffuseColor = [0.1, 0.1, 0.1]

# note: t, sphere diameter and density ratio
lines = [f"t = {t:.3f} s" if not math.isnan(t) else f"snapshot {label}"]
rho_s = par.get("sphere.density")
rho_b = args.rho_b or summary.get("bulk_density_kg_m3")  # measured from the loaded bed
rho_b_nominal = summary.get("nominal_bulk_density_kg_m3", par.get("bed.nominal_bulk_density"))
if rho_s is not None and rho_b:
    nominal = f" (nominal {rho_s / rho_b_nominal:.2f})" if rho_b_nominal and not args.rho_b else ""
    lines.append(f"$d_s$ = {1000 * par.get('sphere.diameter', float('nan')):.1f} mm,  "
                 f"$\\rho_s/\\rho_b$ = {rho_s:g}/{rho_b:.0f} = {rho_s / rho_b:.2f}{nominal}")
else:
    print("summary.json: no parameters['sphere.density'] or bulk_density_kg_m3 (give --rho-b)")
if "gas.superficial_velocity" in par:
    lines.append(f"$U$ = {par['gas.superficial_velocity']:g} m/s,  $d_p$ = {1000 * par.get('bed.particle_diameter', 0):g} mm")
lines.append(f"{summary.get('scene', os.path.basename(run))}, label {label}")
note = Text(Text="\n".join(lines))
nd = Show(note, view)
nd.WindowLocation = "Upper Left Corner"
nd.FontSize = 22
nd.Justification = "Left"
nd.Color = [0, 0, 0]

# camera: oblique from the front (-y), a little above, on the lower part of the box
zt = min(box[5], max(centres[2] + 0.04 if centres else 0, 1.5 * lx))
focal = [0.5 * (box[0] + box[1]), ymid, box[4] + 0.5 * (zt - box[4])]
d = [0.55, -1.0, 0.45]
n = math.sqrt(sum(c * c for c in d))
dist = 2.5 * max(zt - box[4], lx)
Render(view)  # the first Render resets the camera, so set it afterwards
view.CameraFocalPoint = focal
view.CameraPosition = [focal[i] + dist * d[i] / n for i in range(3)]
view.CameraViewUp = [0, 0, 1]
view.CameraViewAngle = 30
Render(view)
SaveScreenshot(out, view, ImageResolution=list(args.size), TransparentBackground=0)
print("wrote", out)
