"""Top view of the torus-membrane run (decks/contact/torus-membrane*.deck), the paper's Fig. 12b and
12c: the membrane's particles seen from above, each a sphere of its level's spacing,
coloured by a point array (default: mass; blue light, red heavy, as in the paper), with the torus's
outline at the same time. Run with ParaView's pvbatch (it needs a display: xvfb-run on a headless
machine):

  PYTHONPATH=.cache/python3-paraview/usr/lib/python3/dist-packages xvfb-run -a pvbatch \\
      tools/plot/torus_membrane.py OUTPUT_DIR TIME OUT.png [ARRAY [MIN MAX]]

TIME in seconds (the nearest output time is drawn), OUTPUT_DIR holding particles.pvd and
meshes_torus.pvd. MIN MAX fix the colour range (default: the data's range at that time). The
environment variables DX and SIDE (metres) give the deck's base spacing and the membrane's side
(default 1e-3 and 42e-3).
"""
import os
import sys

from paraview.simple import (ColorBy, GetActiveViewOrCreate, GetColorTransferFunction,
                             GetScalarBar, PVDReader, SaveScreenshot, Show, Text, Threshold)

from paraview_view import white


def nearest_time(reader, t):
    times = list(reader.TimestepValues) if hasattr(reader.TimestepValues, "__len__") else [reader.TimestepValues]
    return min(times, key=lambda s: abs(float(s) - t))


def main(argv):
    if len(argv) < 4:
        sys.exit(__doc__)
    out_dir, t, png = argv[1], float(argv[2]), argv[3]
    array = argv[4] if len(argv) > 4 else "mass"
    fixed_range = [float(argv[5]), float(argv[6])] if len(argv) > 6 else None
    dx = float(os.environ.get("DX", "1e-3"))      # the base spacing of the deck
    side = float(os.environ.get("SIDE", "42e-3"))  # the membrane's side

    particles = PVDReader(FileName=os.path.join(out_dir, "particles.pvd"))
    shown_time = nearest_time(particles, t)
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [1200, 1300]
    view.ViewTime = shown_time
    white(view)

    # Each refinement level as spheres of its own spacing dx 2^-level (points drawn as spheres keep
    # the depth order, so the top layer hides the ones below it). The camera shows `extent` metres
    # across the view's height, which fixes the pixels per metre.
    extent = 1.15 * side
    pixels_per_metre = view.ViewSize[1] / extent
    lut = GetColorTransferFunction(array)
    lut.ApplyPreset("Cool to Warm", True)  # blue: low, red: high, as in the paper
    first = None
    for level in (-1, 0, 1, 2, 3):
        part = Threshold(Input=particles, Scalars=["POINTS", "level"], LowerThreshold=level - 0.5,
                         UpperThreshold=level + 0.5)
        shown = Show(part, view)
        shown.SetRepresentationType("Points")
        shown.RenderPointsAsSpheres = 1
        shown.PointSize = max(1.0, 1.3 * dx * 2.0 ** -level * pixels_per_metre)  # overlapping: no gaps
        ColorBy(shown, ("POINTS", array))
        first = first or shown
    particles.UpdatePipeline(shown_time)
    lut.RescaleTransferFunction(*(fixed_range or particles.PointData[array].GetRange()))
    first.SetScalarBarVisibility(view, True)
    bar = GetScalarBar(lut, view)
    bar.Title = array + (" [kg]" if array == "mass" else "")
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0, 0, 0]
    bar.Orientation = "Horizontal"
    bar.WindowLocation = "Lower Center"

    # The torus, drawn as its wireframe above the membrane (the camera looks down the z axis).
    meshes = os.path.join(out_dir, "meshes_torus.pvd")
    if os.path.exists(meshes):
        torus = Show(PVDReader(FileName=meshes), view)
        torus.SetRepresentationType("Wireframe")
        torus.AmbientColor = torus.DiffuseColor = [0.1, 0.1, 0.1]
        torus.Opacity = 0.25
        torus.LineWidth = 1.0

    label = Text(Text="t = %.2f ms" % (1e3 * float(shown_time)))
    label_shown = Show(label, view)
    label_shown.Color = [0, 0, 0]
    label_shown.WindowLocation = "Upper Left Corner"

    view.InteractionMode = "2D"
    view.CameraParallelProjection = 1
    view.CameraPosition = [0, 0, 1]
    view.CameraFocalPoint = [0, 0, 0]
    view.CameraViewUp = [0, 1, 0]
    view.CameraParallelScale = extent / 2
    SaveScreenshot(png, view, ImageResolution=view.ViewSize)
    print("wrote %s (t = %g s)" % (png, float(shown_time)))


if __name__ == "__main__":
    main(sys.argv)
