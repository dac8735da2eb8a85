"""Screenshot of a 2D run's particles at its last output time, coloured by a point array (paper
Fig. 4b: by mass). Run with ParaView's pvbatch; it needs a display, so on a headless machine wrap it
in xvfb-run:

  PYTHONPATH=.cache/python3-paraview/usr/lib/python3/dist-packages \\
    xvfb-run -a pvbatch tools/plot/render_particles.py RUN/vtk.pvd OUT.png [ARRAY] [POINT_SIZE]

ARRAY defaults to mass, POINT_SIZE (pixels) to 5.
"""
import sys

from paraview.simple import (ColorBy, GetActiveViewOrCreate, GetColorTransferFunction, GetScalarBar,
                             PVDReader, ResetCamera, SaveScreenshot, Show)

from paraview_view import white


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    pvd, png = argv[1], argv[2]
    array = argv[3] if len(argv) > 3 else "mass"
    point_size = float(argv[4]) if len(argv) > 4 else 5.0

    reader = PVDReader(FileName=pvd)
    times = list(reader.TimestepValues) if hasattr(reader.TimestepValues, "__len__") else [reader.TimestepValues]
    last = float(times[-1])
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [1600, 560]
    view.ViewTime = last
    white(view)
    shown = Show(reader, view)
    shown.SetRepresentationType("Points")
    shown.PointSize = point_size
    ColorBy(shown, ("POINTS", array))
    shown.RescaleTransferFunctionToDataRange(True, False)
    lut = GetColorTransferFunction(array)
    lut.ApplyPreset("Cool to Warm", True)  # blue: low, red: high, as in the paper
    shown.SetScalarBarVisibility(view, True)
    bar = GetScalarBar(lut, view)
    bar.Title = array
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0, 0, 0]
    bar.Orientation = "Horizontal"
    bar.WindowLocation = "Lower Center"
    view.InteractionMode = "2D"
    view.CameraParallelProjection = 1
    ResetCamera(view)
    view.CameraParallelScale *= 0.62
    SaveScreenshot(png, view, ImageResolution=view.ViewSize)
    print(f"{png}: {array} at t = {last:g} s")


if __name__ == "__main__":
    main(sys.argv)
