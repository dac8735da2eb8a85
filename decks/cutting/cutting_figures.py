"""The cutting scene's pictures (paper Fig. 13) from finished runs of orthogonal-cutting.deck,
rendered by ParaView's pvbatch:

  cutting-fig13a.png        uniform run: von Mises stress (blue low, red high)
  cutting-fig13b.png        adaptive run: particle mass (blue low: refined, red high: base lattice)
  cutting-temperature.png   adaptive run: temperature from the plastic work, 293-700 K

  PYTHONPATH=/path/to/python3-paraview/usr/lib/python3/dist-packages \\
    xvfb-run -a pvbatch decks/cutting/cutting_figures.py UNIFORM_OUT ADAPTIVE_OUT OUT_DIR [TIME_US]

UNIFORM_OUT and ADAPTIVE_OUT are the runs' output directories (particles.pvd, meshes_tool.pvd);
TIME_US picks the output time nearest to it (default: the last). The tool is drawn as its outline,
the mesh cut by the plane z = 0 (a 2D tool is a prism across z = 0). Each particle is a disc of
half its spacing at the reference density, sqrt(m / rho0) / 2.
"""
import os
import sys

from paraview import simple as pv
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "plot"))
from paraview_view import white  # noqa: E402

SIZE = (1400, 760)
RHO0 = 7700.0   # kg/m^3, orthogonal-cutting.deck


def nearest(values, t):
    return min(values, key=lambda v: abs(v - t))


def picture(out, array, title, png, time_us=None, unit_scale=1.0, label=None, value_range=None):
    particles = pv.PVDReader(FileName=os.path.join(out, "particles.pvd"))
    times = list(particles.TimestepValues)
    time = times[-1] if time_us is None else nearest(times, time_us * 1e-6)
    at = pv.ForceTime(Input=particles, ForcedTime=time, IgnorePipelineTime=1)
    field = pv.Calculator(Input=at, ResultArrayName="shown", Function=f"{array} * {unit_scale:.12g}")
    # the size a particle has at the reference density: failed particles, which carry no tension,
    # expand and would be drawn as large discs
    radius = pv.Calculator(Input=field, ResultArrayName="radius", Function=f"0.5 * sqrt(mass / {RHO0})")
    tool = pv.PVDReader(FileName=os.path.join(out, "meshes_tool.pvd"))
    tool_at = pv.ForceTime(Input=tool, ForcedTime=nearest(list(tool.TimestepValues), time), IgnorePipelineTime=1)
    outline = pv.Slice(Input=tool_at)
    outline.SliceType = "Plane"
    outline.SliceType.Origin = [0, 0, 0]
    outline.SliceType.Normal = [0, 0, 1]

    view = pv.CreateView("RenderView")
    view.ViewSize = list(SIZE)
    white(view)
    d = pv.Show(radius, view)
    d.SetRepresentationType("Point Gaussian")
    d.ShaderPreset = "Plain circle"
    d.ScaleByArray = 1
    d.SetScaleArray = ["POINTS", "radius"]
    d.UseScaleFunction = 0
    d.GaussianRadius = 1.0
    pv.ColorBy(d, ("POINTS", "shown"))
    lut = pv.GetColorTransferFunction("shown")
    lut.ApplyPreset("Cool to Warm", True)   # red: high, blue: low, as in the paper
    if value_range:
        lut.RescaleTransferFunction(*value_range)
        lut.AutomaticRescaleRangeMode = "Never"
    else:
        d.RescaleTransferFunctionToDataRange(False, True)
    bar = pv.GetScalarBar(lut, view)
    bar.Title = label or array
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0, 0, 0]
    bar.Orientation = "Horizontal"
    bar.WindowLocation = "Lower Center"
    bar.ScalarBarLength = 0.6
    bar.Visibility = 1
    t = pv.Show(outline, view)
    t.DiffuseColor = t.AmbientColor = [0.1, 0.1, 0.1]
    t.LineWidth = 3
    t.ColorArrayName = [None, ""]
    txt = pv.Text(Text=f"{title}, t = {time * 1e6:.0f} us")
    td = pv.Show(txt, view)
    td.WindowLocation = "Upper Left Corner"
    td.Color = [0, 0, 0]
    td.FontSize = 18
    view.InteractionMode = "2D"
    view.CameraParallelProjection = 1
    pv.ResetCamera(view)
    # frame the workpiece and the chip, not the long rake face of the tool
    particles_bounds = radius.GetDataInformation().GetBounds()
    x0, x1, y0, y1 = particles_bounds[0], particles_bounds[1], particles_bounds[2], particles_bounds[3]
    fx, fy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
    view.CameraPosition = [fx, fy - 0.04 * (y1 - y0), 1.0]
    view.CameraFocalPoint = [fx, fy - 0.04 * (y1 - y0), 0.0]
    view.CameraViewUp = [0, 1, 0]
    view.CameraParallelScale = 0.62 * max(y1 - y0, (x1 - x0) * SIZE[1] / SIZE[0])
    pv.SaveScreenshot(png, view, ImageResolution=list(SIZE))
    print(f"{png}: {array} at t = {time * 1e6:.1f} us")
    pv.Delete(view)


def main(argv):
    if len(argv) < 4:
        sys.exit(__doc__)
    uniform, adaptive, out_dir = argv[1:4]
    time_us = float(argv[4]) if len(argv) > 4 else None
    os.makedirs(out_dir, exist_ok=True)
    picture(uniform, "von_mises", "uniform SPH: von Mises stress", os.path.join(out_dir, "cutting-fig13a.png"),
            time_us, 1e-6, "von Mises stress [MPa]")
    picture(adaptive, "mass", "adaptive SPH: particle mass", os.path.join(out_dir, "cutting-fig13b.png"),
            time_us, 1e6, "mass per unit width [mg/m]")
    picture(adaptive, "temperature", "adaptive SPH: temperature", os.path.join(out_dir, "cutting-temperature.png"),
            time_us, 1.0, "temperature [K]", (293.0, 700.0))


if __name__ == "__main__":
    main(sys.argv)
