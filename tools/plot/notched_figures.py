"""The notched specimen's pictures of the paper (Sect. 4.2, Figs. 7, 8, 10 and 11) from a finished
run of decks/notched/notched.study, rendered by ParaView's pvbatch (docs/notched-test.md, "Pictures"):

  notched-fig7.png   von Mises stress: adaptive SPH (cubical, 160 MPa), uniform SPH 0.115 mm, FE
  notched-fig8.png   three stages of the adaptive run's refinement (t = 10, 15, 20 us)
  notched-fig10.png  von Mises at the end, cubical / hexagonal / triangular patterns at 160 MPa
  notched-fig11.png  the refined particles of the same three runs

Run it headless under xvfb-run (about 20 s):

  xvfb-run -a pvbatch tools/plot/notched_figures.py STUDY_DIR docs/images

pvbatch needs ParaView's Python modules (python3-paraview). On Debian 12 that package conflicts with
python3-vtk9, so tools/setup.sh unpacks it into the checkout's .cache/ without installing it, and
records the path as ADAPTSPH_PARAVIEW_PYTHONPATH in build/CMakeCache.txt. Plain pvbatch does not
find it there. This script looks in .cache/ and build/ of this checkout, and of the main checkout
when this is a git worktree, which has neither. Elsewhere, set the path explicitly:

  PYTHONPATH=/work/main/.cache/python3-paraview/usr/lib/python3/dist-packages \\
    xvfb-run -a pvbatch tools/plot/notched_figures.py /tmp/notched-study docs/images

Labels use DejaVu Sans for the Greek letters; without it they fall back to ASCII.

STUDY_DIR holds cases/<case>/output/particles.pvd. The FE field is the stored
decks/notched/fe-reference/elastic/field-h0.1.vtu (tools/fe/notched_reference.py --vtu, solved at
a top displacement of 1 um); it is linear, so it is scaled to the runs' grip displacement.
"""
import os
import subprocess
import sys
from paraview_view import white

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
PV_SUBDIR = os.path.join(".cache", "python3-paraview", "usr", "lib", "python3", "dist-packages")


def paraview_path_candidates():
    roots = [REPO]
    try:   # a git worktree: tools/setup.sh ran in the main checkout
        common = subprocess.run(["git", "-C", REPO, "rev-parse", "--path-format=absolute", "--git-common-dir"],
                                capture_output=True, text=True).stdout.strip()
        if common:
            roots.append(os.path.dirname(common))
    except OSError:
        pass
    paths = [os.path.join(r, PV_SUBDIR) for r in roots]
    for r in roots:
        cache = os.path.join(r, "build", "CMakeCache.txt")
        if os.path.exists(cache):
            for line in open(cache):
                if line.startswith("ADAPTSPH_PARAVIEW_PYTHONPATH:") and line.strip().split("=", 1)[1]:
                    paths.append(line.strip().split("=", 1)[1])
    return paths


try:
    from paraview import simple as pv
except ImportError:
    for p in paraview_path_candidates():
        if os.path.isdir(os.path.join(p, "paraview")):
            sys.path.insert(0, p)
            break
    from paraview import simple as pv
from paraview import servermanager

# the specimen (decks/notched/notched.deck), metres
W, L = 10e-3, 13.4e-3
GRIP_DISPLACEMENT = 0.01   # mm, the runs' stretch at their last output
FE_VTU = os.path.join(REPO, "decks", "notched", "fe-reference", "elastic", "field-h0.1.vtu")

ADAPTIVE = "cubical.threshold=160MPa"
UNIFORM_FINE = "uniform.cells=87"
PATTERNS = [("cubical.threshold=160MPa", "cubical, \u03b5 = 0.5, \u03b1 = 0.85"),
            ("hexagonal", "hexagonal + centre, \u03b5 = 2/3, \u03b1 = 0.95"),
            ("triangular", "triangular + centre, \u03b5 = 2/3, \u03b1 = 0.95")]

VM = "von_mises_MPa"
VM_RANGE = (0.0, 400.0)    # MPa: the FE peak at 0.01 mm is 390 MPa
FULL = (0.0, W, 0.0, L)    # the specimen without its grip rows
NOTCH = (0.0, 0.55 * W, 0.5 * L - 2.6e-3, 0.5 * L + 2.6e-3)   # the left notch and the ligament's left half
LIGAMENT = (0.0, W, 0.5 * L - 4.0e-3, 0.5 * L + 4.0e-3)        # the refined ring about the ligament
SIZE = (1600, 600)
TITLE_PX, LABEL_PX, BAR_PX = 40, 58, 74
FONT = 17
# VTK's built-in font has no Greek letters or arrows
FONT_FILE = next((f for f in ("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
                              "/usr/share/fonts/TTF/DejaVuSans.ttf") if os.path.exists(f)), None)
ASCII = {"\u2192": "->", "\u03b4": "delta", "\u03b5": "eps", "\u03b1": "alpha", "\u00d7": "x"}


def legible(string):
    if FONT_FILE:
        return string
    for u, a in ASCII.items():
        string = string.replace(u, a)
    return string


def font(display, *prefixes):
    if FONT_FILE:
        for p in prefixes:
            setattr(display, p + "FontFamily", "File")
            setattr(display, p + "FontFile", FONT_FILE)


def text(view, string, location, size=FONT, bold=False):
    t = pv.Text(Text=legible(string))
    d = pv.Show(t, view)
    d.WindowLocation = location
    d.FontSize = size
    font(d, "")
    d.Bold = int(bold)
    d.Color = [0, 0, 0]
    if bold and FONT_FILE and os.path.exists(FONT_FILE.replace(".ttf", "-Bold.ttf")):
        d.FontFile = FONT_FILE.replace(".ttf", "-Bold.ttf")
    return d


def nearest(values, t):
    return min(values, key=lambda v: abs(v - t))


class Run:
    """One case's particles at one output time, in the specimen (grip rows cut off), with the
    von Mises stress in MPa and a radius of half the particle spacing sqrt(m / rho), so that the
    parents touch and the children of one split are drawn at their smaller size."""

    def __init__(self, study, case, time=None, box=FULL):
        pvd = os.path.join(study, "cases", case, "output", "particles.pvd")
        if not os.path.exists(pvd):
            sys.exit(f"no {pvd}: run decks/notched/notched.study first")
        self.reader = pv.PVDReader(FileName=pvd)
        times = list(self.reader.TimestepValues)
        self.time = times[-1] if time is None else nearest(times, time)
        self.initial = self._count(times[0])
        self.count = self._count(self.time)
        at = pv.ForceTime(Input=self.reader, ForcedTime=self.time, IgnorePipelineTime=1)
        vm = pv.Calculator(Input=at, ResultArrayName=VM, Function="von_mises * 1e-6")
        radius = pv.Calculator(Input=vm, ResultArrayName="radius", Function="0.5 * sqrt(mass / density)")
        # cut to the picture's box, which is inside the specimen: the grip rows and, in a zoom,
        # the particles that would be drawn over the labels and the colour bar
        x = pv.Calculator(Input=radius, ResultArrayName="x", Function="coordsX")
        y = pv.Calculator(Input=x, ResultArrayName="y", Function="coordsY")
        in_x = pv.Threshold(Input=y, Scalars=["POINTS", "x"])
        in_x.LowerThreshold, in_x.UpperThreshold = box[0], box[1]
        self.source = pv.Threshold(Input=in_x, Scalars=["POINTS", "y"])
        self.source.LowerThreshold, self.source.UpperThreshold = box[2], box[3]
        self.parents = pv.Threshold(Input=self.source, Scalars=["POINTS", "level"])
        self.parents.LowerThreshold, self.parents.UpperThreshold = -1.0, 0.5
        self.children = pv.Threshold(Input=self.source, Scalars=["POINTS", "level"])
        self.children.LowerThreshold, self.children.UpperThreshold = 0.5, 100.0

    def _count(self, t):
        self.reader.UpdatePipeline(t)
        return servermanager.Fetch(self.reader).GetNumberOfPoints()

    def us(self):
        return f"{self.time * 1e6:.0f} \u00b5s"

    def particles(self):
        return f"{self.initial} particles" if self.count == self.initial else f"{self.initial} \u2192 {self.count} particles"

    def show(self, view, array=VM, source=None, shader="Plain circle", scale=1.0):
        d = pv.Show(source or self.source, view)
        d.SetRepresentationType("Point Gaussian")
        d.ShaderPreset = shader
        d.ScaleByArray = 1
        d.SetScaleArray = ["POINTS", "radius"]
        d.UseScaleFunction = 0
        d.GaussianRadius = scale
        pv.ColorBy(d, ("POINTS", array))
        return d


def fe_field():
    """The FE von Mises field at the runs' grip displacement, in metres like the particles."""
    reader = pv.XMLUnstructuredGridReader(FileName=FE_VTU)
    reader.UpdatePipeline()
    data = servermanager.Fetch(reader)
    delta = data.GetFieldData().GetArray("delta_mm").GetValue(0)
    h_root = data.GetFieldData().GetArray("h_root_mm").GetValue(0)
    scale = GRIP_DISPLACEMENT / delta
    vm = pv.Calculator(Input=reader, ResultArrayName=VM, Function=f"von_mises * {scale:.12g}")
    metres = pv.Transform(Input=vm)
    metres.Transform.Scale = [1e-3, 1e-3, 1e-3]
    return metres, delta, scale, h_root, data.GetNumberOfCells()


def frame(view, box, size, top, bottom):
    """Parallel camera fitting box (x0, x1, y0, y1) into the view between `top` and `bottom`
    pixels; equal boxes and view sizes give the panels one scale."""
    x0, x1, y0, y1 = box
    w, h = size
    k = min(0.97 * w / (x1 - x0), (h - top - bottom) / (y1 - y0))   # pixels per metre
    fx = 0.5 * (x0 + x1)
    fy = 0.5 * (y0 + y1) - (bottom + 0.5 * (h - top - bottom) - 0.5 * h) / k
    view.InteractionMode = "2D"
    view.CameraParallelProjection = 1
    view.CameraPosition = [fx, fy, 1.0]
    view.CameraFocalPoint = [fx, fy, 0.0]
    view.CameraViewUp = [0, 1, 0]
    view.CameraParallelScale = 0.5 * h / k


def von_mises_lut():
    lut = pv.GetColorTransferFunction(VM)
    lut.ApplyPreset("Turbo", True)   # blue: low, red: high, as in the paper
    lut.RescaleTransferFunction(*VM_RANGE)
    lut.AutomaticRescaleRangeMode = "Never"
    pv.GetOpacityTransferFunction(VM).RescaleTransferFunction(*VM_RANGE)
    return lut


def level_lut():
    lut = pv.GetColorTransferFunction("level")
    lut.InterpretValuesAsCategories = 1
    lut.Annotations = ["0", "parent (level 0)", "1", "child (level 1)"]
    lut.IndexedColors = [0.78, 0.80, 0.84, 0.80, 0.10, 0.10]
    return lut


def colour_bar(lut, view, title):
    bar = pv.GetScalarBar(lut, view)
    bar.Title = legible(title)
    font(bar, "Title", "Label")
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0, 0, 0]
    bar.TitleFontSize = bar.LabelFontSize = FONT - 2
    bar.Orientation = "Horizontal"
    bar.WindowLocation = "Lower Center"
    bar.ScalarBarLength = 0.8
    bar.ScalarBarThickness = 14
    bar.AddRangeLabels = 0
    if not lut.InterpretValuesAsCategories:
        bar.UseCustomLabels = 1
        bar.CustomLabels = [VM_RANGE[0] + i * (VM_RANGE[1] - VM_RANGE[0]) / 8 for i in range(9)]
    bar.Visibility = 1
    return bar


def split(layout, cell, n, horizontal):
    """Splits a layout cell into n equal parts; returns their cells."""
    cells = []
    for i in range(n - 1):
        (layout.SplitHorizontal if horizontal else layout.SplitVertical)(cell, 1.0 / (n - i))
        cells.append(2 * cell + 1)
        cell = 2 * cell + 2
    return cells + [cell]


def figure(png, title, rows, box, size=SIZE):
    """A title band over rows of equal views; a row is a list of panels (label, fill(view)), and
    the fill of a row's middle panel draws that row's colour bar."""
    layout = pv.CreateLayout(os.path.basename(png))
    layout.SplitVertical(0, TITLE_PX / size[1])
    head = pv.CreateRenderView()
    white(head)
    text(head, title, "Upper Center", FONT + 3, bold=True)
    pv.AssignViewToLayout(view=head, layout=layout, hint=1)
    row_cells = split(layout, 2, len(rows), horizontal=False)
    for panels, row_cell in zip(rows, row_cells):
        panel_size = (size[0] // len(panels), (size[1] - TITLE_PX) // len(rows))
        for (label, fill), cell in zip(panels, split(layout, row_cell, len(panels), horizontal=True)):
            view = pv.CreateRenderView()
            white(view)
            pv.AssignViewToLayout(view=view, layout=layout, hint=cell)
            fill(view)
            text(view, label, "Upper Center")
            frame(view, box, panel_size, LABEL_PX, BAR_PX)
    # showing a new array's representation may have rescaled the shared scale
    von_mises_lut()
    layout.SetSize(*size)
    pv.SaveScreenshot(png, layout, SaveAllViews=1, ImageResolution=list(size), SeparatorWidth=0,
                      CompressionLevel="9")
    print(png)


def line(view, y, colour=(0, 0, 0)):
    src = pv.Line(Point1=[-0.5e-3, y, 0.01], Point2=[W + 0.5e-3, y, 0.01])
    d = pv.Show(src, view)
    d.AmbientColor = d.DiffuseColor = list(colour)
    d.LineWidth = 1.5
    return d


def fig7(study, out):
    lut = von_mises_lut()
    adaptive, uniform = Run(study, ADAPTIVE), Run(study, UNIFORM_FINE)
    fe, delta, scale, h_root, elements = fe_field()

    def sph(run, bar=False):
        def fill(view):
            d = run.show(view)
            if bar:
                d.SetScalarBarVisibility(view, True)
                colour_bar(lut, view, "von Mises stress (MPa)")
        return fill

    def fem(view):
        d = pv.Show(fe, view)
        d.SetRepresentationType("Surface")
        pv.ColorBy(d, ("POINTS", VM))

    figure(os.path.join(out, "notched-fig7.png"),
           f"Fig. 7: von Mises stress at a grip displacement of {GRIP_DISPLACEMENT:g} mm (SPH at t = {adaptive.us()})",
           [[(f"(a) adaptive SPH, 0.233 mm, cubical above 160 MPa\n{adaptive.particles()}", sph(adaptive)),
            (f"(b) SPH, uniform 0.115 mm\n{uniform.particles()}", sph(uniform, bar=True)),
            (f"(c) FE, CalculiX, {elements} CPE6, h_root = {h_root:g} mm\n"
             f"solved at \u03b4 = {delta * 1e3:g} \u00b5m, stress \u00d7 {scale:g} (linear)", fem)]],
           FULL)


def fig8(study, out):
    vm_lut, lv_lut = von_mises_lut(), level_lut()
    stages = [Run(study, ADAPTIVE, t, LIGAMENT) for t in (10e-6, 15e-6, 20e-6)]

    def fill(run, array, bar):
        def f(view):
            d = run.show(view, array=array)
            if bar:
                d.SetScalarBarVisibility(view, True)
                colour_bar(vm_lut if array == VM else lv_lut, view,
                           "von Mises stress (MPa)" if array == VM else "")
        return f

    def label(i, r):
        grip = GRIP_DISPLACEMENT * r.time / stages[-1].time
        return f"({'abc'[i]}) t = {r.us()}, grip {grip:.2g} mm\n{r.particles()}"

    figure(os.path.join(out, "notched-fig8.png"),
           "Fig. 8: refinement of the adaptive SPH model (cubical pattern, von Mises above 160 MPa; ligament region)",
           [[(label(i, r), fill(r, VM, i == 1)) for i, r in enumerate(stages)],
            [(f"({'def'[i]}) the refined particles at {r.us()}", fill(r, "level", i == 1))
             for i, r in enumerate(stages)]],
           LIGAMENT, size=(1500, 920))


def fig10(study, out):
    lut = von_mises_lut()
    runs = [(Run(study, case, box=NOTCH), name) for case, name in PATTERNS]

    def fill(run, bar):
        def f(view):
            d = run.show(view)
            if bar:
                d.SetScalarBarVisibility(view, True)
                colour_bar(lut, view, "von Mises stress (MPa)")
        return f

    figure(os.path.join(out, "notched-fig10.png"),
           f"Fig. 10: refinement patterns at 160 MPa, von Mises stress at t = {runs[0][0].us()} (left notch)",
           [[(f"({'abc'[i]}) {name}\n{r.particles()}", fill(r, i == 1)) for i, (r, name) in enumerate(runs)]],
           NOTCH)


def fig11(study, out):
    lut = level_lut()
    runs = [(Run(study, case), name) for case, name in PATTERNS]

    def fill(run, bar):
        def f(view):
            d = run.show(view, array="level")
            line(view, L / 2)
            if bar:
                d.SetScalarBarVisibility(view, True)
                colour_bar(lut, view, "")
        return f

    figure(os.path.join(out, "notched-fig11.png"),
           f"Fig. 11: refined particles of the three patterns at t = {runs[0][0].us()} (line: y = L/2)",
           [[(f"({'abc'[i]}) {name}\n{r.particles()}", fill(r, i == 1)) for i, (r, name) in enumerate(runs)]],
           FULL)


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    study, out = argv[1], argv[2]
    os.makedirs(out, exist_ok=True)
    for fig in (fig7, fig8, fig10, fig11):
        fig(study, out)


if __name__ == "__main__":
    main(sys.argv)
