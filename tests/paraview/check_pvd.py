# Opens an AdaptSPH .pvd collection in ParaView the way a user would (run with pvbatch) and checks
# it: time steps, point-data array names, number of points, and values of the ballistic
# thrown-block run (no particle interaction, uniform gravity, leapfrog: exact to round-off).
#
#   pvbatch --force-offscreen-rendering check_pvd.py --pvd out/particles.pvd --end-time 0.1 ...
#   pvbatch check_pvd.py --probe      # only checks that paraview.simple imports
import argparse
import math
import sys

parser = argparse.ArgumentParser()
parser.add_argument("--probe", action="store_true")
parser.add_argument("--pvd")
parser.add_argument("--end-time", type=float)
parser.add_argument("--interval", type=float)
parser.add_argument("--spacing", type=float)
parser.add_argument("--density", type=float)
parser.add_argument("--gravity", type=float)
parser.add_argument("--smoothing-length-factor", type=float)
parser.add_argument("--points", type=int)
parser.add_argument("--arrays", nargs="+")
args = parser.parse_args()

from paraview.simple import *  # noqa: E402,F401,F403
from paraview import servermanager  # noqa: E402

if args.probe:
    print("paraview.simple ok", GetParaViewVersion())
    sys.exit(0)

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


def close(a, b, tol):
    return abs(a - b) <= tol


reader = PVDReader(FileName=args.pvd)
times = list(reader.TimestepValues)
count = int(round(args.end_time / args.interval))
expected_times = [k * args.interval for k in range(count + 1)]
check(len(times) == len(expected_times), "time steps: %d, expected %d (%s)" % (len(times), len(expected_times), times))
for t, e in zip(times, expected_times):
    check(close(t, e, 1e-9), "time step %.17g, expected %.17g" % (t, e))

# Array names as the user sees them in the Properties panel, and on the fetched data.
reader.UpdatePipeline(times[0])
names = sorted(reader.PointData.keys())
check(names == sorted(args.arrays), "point-data arrays %s, expected %s" % (names, sorted(args.arrays)))


def fetch(t):
    reader.UpdatePipeline(t)
    data = servermanager.Fetch(reader)
    if data.IsA("vtkMultiBlockDataSet"):
        data = data.GetBlock(0)
    return data


def array(data, name):
    a = data.GetPointData().GetArray(name)
    if a is None:
        return None
    n, c = a.GetNumberOfTuples(), a.GetNumberOfComponents()
    return [a.GetTuple(i) if c > 1 else a.GetTuple1(i) for i in range(n)]


first = None
mass_expected = args.density * args.spacing ** 2
h_expected = args.smoothing_length_factor * args.spacing
for step, t in enumerate(times):
    data = fetch(t)
    n = data.GetNumberOfPoints()
    check(n == args.points, "t = %g: %d points, expected %d" % (t, n, args.points))
    pd = data.GetPointData()
    fetched = sorted(pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays()))
    check(fetched == sorted(args.arrays), "t = %g: fetched arrays %s" % (t, fetched))
    # The run stores its particles in cell order, so points come in any order: match them by id.
    ids = array(data, "id")
    check(sorted(ids) == [float(i) for i in range(n)] or sorted(ids) == list(range(n)),
          "t = %g: ids are not 0..%d" % (t, n - 1))
    by_id = sorted(range(n), key=lambda i: ids[i])
    mass = array(data, "mass")
    check(all(close(m, mass_expected, 1e-12 * mass_expected) for m in mass),
          "t = %g: mass differs from density*spacing^2 = %g (%g..%g)" % (t, mass_expected, min(mass), max(mass)))
    check(all(close(r, args.density, 1e-9) for r in array(data, "density")), "t = %g: density" % t)
    check(all(close(h, h_expected, 1e-15) for h in array(data, "h")), "t = %g: h" % t)
    check(all(v == 0 for v in array(data, "level")), "t = %g: level" % t)
    check(all(v == 0 for v in array(data, "group")), "t = %g: group" % t)
    vel = array(data, "velocity")
    vel = [vel[i] for i in by_id]
    pos = [data.GetPoint(i) for i in by_id]
    if first is None:
        first = (pos, vel)
        continue
    # Ballistic: v = v0 - g t in y, constant in x; x = x0 + v0 t - g t^2 / 2.
    pos0, vel0 = first
    g = args.gravity
    bad_v = [i for i in range(n)
             if not (close(vel[i][1], vel0[i][1] - g * t, 1e-9) and close(vel[i][0], vel0[i][0], 1e-9)
                     and vel[i][2] == 0)]
    check(not bad_v, "t = %g: %d particles with v != v0 - g t (first: id %s, v %s, v0 %s)" %
          (t, len(bad_v), bad_v[0] if bad_v else "", vel[bad_v[0]] if bad_v else "", vel0[bad_v[0]] if bad_v else ""))
    bad_x = [i for i in range(n)
             if not (close(pos[i][0], pos0[i][0] + vel0[i][0] * t, 1e-9)
                     and close(pos[i][1], pos0[i][1] + vel0[i][1] * t - 0.5 * g * t * t, 1e-9))]
    check(not bad_x, "t = %g: %d particles off the ballistic path" % (t, len(bad_x)))
    if step == len(times) - 1:
        print("last step t = %g: v_y of id 0 = %.15g, v0_y - g t = %.15g" %
              (t, vel[0][1], vel0[0][1] - g * t))

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("ok: %d time steps, %d points, arrays %s" % (len(times), args.points, ", ".join(names)))
