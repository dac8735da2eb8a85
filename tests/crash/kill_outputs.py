#!/usr/bin/python3
# Crash safety of a run's output files (issue 17): runs a deck whose output is heavy and written every
# step (tests/crash/heavy-output.deck), kills it with SIGKILL at a random moment, and checks what the
# kill left, several times over:
#   - history.csv parses: every line has the header's number of columns, every number is finite, the
#     file ends with a whole line;
#   - every .pvd is well-formed XML and every file it lists exists;
#   - every file under a visible name (.vtp, .png, .csv) is complete and readable: the .vtp files are
#     well-formed XML and VTK's reader gets the point count and arrays their header states, the PNGs
#     end with their IEND chunk and VTK's reader decodes them; temporaries are hidden (.NAME.tmp);
#   - the newest checkpoint (.h5, one every step) restarts: `adaptsph run --restart` exits 0 and
#     history.csv goes on from the checkpoint's step (then the directory is put back as killed);
#   - with --pvbatch, ParaView opens every .pvd as a user would (open_in_paraview.py: PVDReader,
#     UpdatePipeline at every time step).
# Before the kills, a sub-test truncates files of a finished output on purpose and requires these
# checks (and pvbatch) to report each of them, so the test is known to catch a half-written file.
#
#   /usr/bin/python3 kill_outputs.py --exe build/bin/adaptsph --deck tests/crash/heavy-output.deck \
#       --out /tmp/kills [--runs 8] [--seed N] [--pvbatch pvbatch --pvbatch-pythonpath DIR]
#
# Needs Debian's python3 with vtkmodules (python3-vtk9, which libvtk9-dev brings). The seed is printed;
# --seed (or ADAPTSPH_CRASH_SEED) repeats the same delays.
import argparse
import math
import os
import random
import shutil
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

from vtkmodules.vtkCommonCore import vtkOutputWindow, vtkStringOutputWindow
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

HERE = Path(__file__).resolve().parent
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
PNG_END = b"\x00\x00\x00\x00IEND\xaeB`\x82"  # the IEND chunk, the last 12 bytes of every PNG

# VTK's errors (a reader meeting a truncated file) are collected here instead of printed.
vtk_messages = vtkStringOutputWindow()
vtkOutputWindow.SetInstance(vtk_messages)


vtk_seen = 0


def vtk_errors():
    """What VTK reported since the last call."""
    global vtk_seen
    text = vtk_messages.GetOutput()
    new, vtk_seen = text[vtk_seen:], len(text)
    return new.strip()


def check_vtp(path):
    try:
        root = ET.parse(path).getroot()  # inline base64 data: a whole .vtp is well-formed XML
    except ET.ParseError as e:
        return ["not well-formed XML (%s): a partial file" % e]
    piece = root.find("PolyData/Piece")
    if root.tag != "VTKFile" or piece is None:
        return ["not a VTK PolyData file"]
    points = int(piece.get("NumberOfPoints"))
    arrays = [a.get("Name") for a in piece.findall("PointData/DataArray")]
    vtk_errors()
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(str(path))
    reader.Update()
    problems = []
    errors = vtk_errors()
    if errors:
        problems.append("VTK's reader: %s" % errors.splitlines()[0])
    data = reader.GetOutput()
    if points == 0 or data.GetNumberOfPoints() != points:
        problems.append("%d points read, the header says %d" % (data.GetNumberOfPoints(), points))
    for name in arrays:
        a = data.GetPointData().GetArray(name)
        if a is None or a.GetNumberOfTuples() != points:
            problems.append("array %s: %s" % (name, "missing" if a is None else "%d tuples" % a.GetNumberOfTuples()))
    return problems


def check_png(path):
    data = path.read_bytes()
    if not data.startswith(PNG_SIGNATURE):
        return ["no PNG signature (%d bytes)" % len(data)]
    if not data.endswith(PNG_END):
        return ["no IEND chunk at the end (%d bytes): a partial file" % len(data)]
    vtk_errors()
    reader = vtkPNGReader()
    reader.SetFileName(str(path))
    reader.Update()
    errors = vtk_errors()
    dims = reader.GetOutput().GetDimensions()
    if errors or dims[0] <= 0 or dims[1] <= 0:
        return ["VTK's PNG reader: %s (%d x %d)" % (errors.splitlines()[0] if errors else "no image", dims[0], dims[1])]
    return []


def check_csv(path):
    """Problems, and the number of data rows. An empty file is a history opened before its first row."""
    text = path.read_bytes().decode("utf-8", errors="replace")
    if not text:
        return [], 0
    if not text.endswith("\n"):
        return ["the last line is not whole: %r" % text.splitlines()[-1][-80:]], 0
    lines = text.split("\n")[:-1]
    header = lines[0].split(",")
    problems = []
    for k, line in enumerate(lines[1:], start=2):
        cells = line.split(",")
        if len(cells) != len(header):
            problems.append("line %d: %d columns, the header has %d" % (k, len(cells), len(header)))
            continue
        for name, cell in zip(header, cells):
            try:
                ok = math.isfinite(float(cell))
            except ValueError:
                ok = False
            if not ok and name != "module" and name != "stage":  # timing.csv's two text columns
                problems.append("line %d: %s = %r is not a finite number" % (k, name, cell))
                break
    return problems, len(lines) - 1


def check_pvd(path):
    """Problems, and the files the collection lists."""
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        return ["not well-formed XML (%s)" % e], []
    if root.tag != "VTKFile" or root.get("type") != "Collection":
        return ["not a VTK collection"], []
    sets = root.findall("Collection/DataSet")
    problems = [] if sets else ["lists no file"]
    times = [float(s.get("timestep")) for s in sets]
    if any(b <= a for a, b in zip(times, times[1:])):
        problems.append("time steps do not increase: %s" % times)
    files = [s.get("file") for s in sets]
    for f in files:
        if f.startswith(".") or not (path.parent / f).is_file():
            problems.append("lists %s, which does not exist" % f)
    return problems, files


def check_directory(out):
    """Every problem in one output directory, as 'file: problem'; and a summary of what is there."""
    problems, listed, temporaries, rows = [], [], [], None
    for path in sorted(out.iterdir()):
        name = path.name
        if name.startswith("."):
            if not name.endswith(".tmp"):
                problems.append("%s: an unexpected hidden file" % name)
            temporaries.append(name)
            continue
        if name.endswith(".vtp"):
            found = check_vtp(path)
        elif name.endswith(".png"):
            found = check_png(path)
        elif name.endswith(".pvd"):
            found, files = check_pvd(path)
            listed += files
        elif name.endswith(".csv"):
            found, n = check_csv(path)
            if name == "history.csv":
                rows = n
        elif name.endswith(".tmp"):
            found = ["a temporary file under a visible name"]
        else:
            found = []
        problems += ["%s: %s" % (name, p) for p in found]
    if rows is None:
        problems.append("history.csv: missing")
    summary = "%d files listed by the .pvd, %s history rows, temporaries in flight: %s" % (
        len(listed), rows, ", ".join(temporaries) or "none")
    return problems, summary


def newest_checkpoint_restarts(exe, deck, out, every=1):
    """The third check of issue 17. Problems, as check_directory() gives them (none when the newest
    checkpoint a killed run left in `out` restarts, that is `adaptsph run --restart` from it exits 0
    and history.csv keeps the killed run's rows up to the checkpoint's step and goes on from there,
    one row a step), and a note of what was done. The restart runs in `out` itself (a restart keeps
    its checkpoint's output directory), and `out` is then put back as the kill left it, for pvbatch.
    `every`: the deck's steps between checkpoints; a run killed before its first one has none."""
    rows = (out / "history.csv").read_text().split("\n")[:-1] if (out / "history.csv").exists() else []
    checkpoints = sorted(p for p in out.glob("checkpoint-*.h5"))  # the names hold the step in 9 digits
    if not checkpoints:
        # The first is written after step `every`'s outputs; the kill may land in it, or in the next step.
        if len(rows) - 2 <= every + 1:
            return [], "no checkpoint yet"
        return ["checkpoint: none, after %d steps" % (len(rows) - 2)], ""
    name = checkpoints[-1].name
    step = int(checkpoints[-1].stem.rsplit("-", 1)[1])
    end = step + 3  # three steps of 1 ms
    as_killed = out.parent / (out.name + "-as-killed")
    shutil.rmtree(as_killed, ignore_errors=True)
    shutil.copytree(out, as_killed)
    try:
        cmd = [exe, "run", deck, "Problem/output_directory=%s" % out, "Problem/end_time=%d ms" % end,
               "--restart", str(out)]
        r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120)
        if r.returncode != 0:
            return ["%s: the restart exited %d: %s" % (name, r.returncode, r.stdout.strip().splitlines()[-3:])], ""
        if ("Restarted" not in r.stdout or "from %s at step %d," % (out / name, step) not in r.stdout):
            return ["%s: the restart's log does not say it continued from it" % name], ""
        problems = ["history.csv: " + p for p in check_csv(out / "history.csv")[0]]
        after = (out / "history.csv").read_text().split("\n")[:-1]
        # The header, steps 0..step as the killed run wrote them, then step + 1 .. end.
        if after[:step + 2] != rows[:step + 2]:
            problems.append("history.csv's rows up to step %d are not the killed run's" % step)
        steps = [int(line.split(",")[1]) for line in after[step + 2:]]
        if steps != list(range(step + 1, end + 1)):
            problems.append("history.csv after the restart has steps %s, not %d..%d" % (steps, step + 1, end))
        return ["restart from %s: %s" % (name, p) for p in problems], "restarted from step %d to %d" % (step, end)
    finally:
        shutil.rmtree(out)
        as_killed.rename(out)


def open_in_paraview(args, pvds):
    """pvbatch's verdict per .pvd: {path: problem or ''}."""
    env = dict(os.environ)
    env.pop("DISPLAY", None)  # as on a headless machine
    if args.pvbatch_pythonpath:
        env["PYTHONPATH"] = args.pvbatch_pythonpath
    cmd = [args.pvbatch, "--force-offscreen-rendering", str(HERE / "open_in_paraview.py")] + [str(p) for p in pvds]
    r = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=300)
    verdict = {}
    for line in r.stdout.splitlines():
        for tag in ("OK ", "BAD "):
            if line.startswith(tag):
                path, _, why = line[len(tag):].partition(": ")
                verdict[path] = "" if tag == "OK " else why or "bad"
    missing = [p for p in pvds if str(p) not in verdict]
    if r.returncode != 0 or missing:
        print(r.stdout)
        sys.exit("FAIL: pvbatch exited %d without a verdict on %s" % (r.returncode, ", ".join(map(str, missing))))
    return verdict


def run_deck(args, out, extra=()):
    shutil.rmtree(out, ignore_errors=True)
    log = open(str(out) + ".log", "w")
    cmd = [args.exe, "run", args.deck, "Problem/output_directory=%s" % out] + list(extra)
    return subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT)


def self_test(args, base):
    """A finished run's files, truncated on purpose: the checks must report each of them."""
    out = base / "truncated"
    proc = run_deck(args, out, ["Problem/end_time=3 ms"])
    if proc.wait(timeout=120) != 0:
        sys.exit("FAIL: the short run for the self-test failed (%s.log)" % out)
    problems, _ = check_directory(out)
    if problems:
        sys.exit("FAIL: a finished run's output does not pass the checks:\n  " + "\n  ".join(problems))
    vtp = out / "particles_000002.vtp"
    png = out / "picture-0001.png"
    for path in (vtp, png):
        os.truncate(path, path.stat().st_size // 2)
    with open(out / "history.csv", "a") as f:
        f.write("0.004,4,0.001")  # half a row
    problems, _ = check_directory(out)
    for name in (vtp.name, png.name, "history.csv"):
        if not any(p.startswith(name + ":") for p in problems):
            sys.exit("FAIL: the checks miss the truncated %s (they found: %s)" % (name, problems))
    print("self-test: the checks report the truncated files:\n  " + "\n  ".join(problems))
    return out / "particles.pvd"


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--exe", required=True)
    parser.add_argument("--deck", required=True)
    parser.add_argument("--out", required=True, type=Path)
    parser.add_argument("--runs", type=int, default=8)
    parser.add_argument("--max-delay", type=float, default=1.5, help="seconds after the first .pvd")
    parser.add_argument("--seed", type=int, default=int(os.environ.get("ADAPTSPH_CRASH_SEED", "-1")))
    parser.add_argument("--pvbatch")
    parser.add_argument("--pvbatch-pythonpath")
    args = parser.parse_args()
    seed = args.seed if args.seed >= 0 else random.randrange(2 ** 31)
    print("seed %d (repeat with --seed %d or ADAPTSPH_CRASH_SEED=%d)" % (seed, seed, seed), flush=True)
    rng = random.Random(seed)
    started = time.monotonic()
    args.out.mkdir(parents=True, exist_ok=True)

    truncated_pvd = self_test(args, args.out)

    failures, pvds = [], []
    for k in range(args.runs):
        out = args.out / ("kill-%d" % k)
        proc = run_deck(args, out)
        # Set-up (loading modules, building the block) writes nothing; the first collection means
        # output is under way, and from then on the run is nearly all writing.
        t0 = time.monotonic()
        while not (out / "particles.pvd").exists():
            if proc.poll() is not None or time.monotonic() - t0 > 120:
                proc.kill()
                sys.exit("FAIL: run %d wrote no particles.pvd (%s.log)" % (k, out))
            time.sleep(0.002)
        delay = rng.uniform(0, args.max_delay)
        time.sleep(delay)
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        if proc.returncode != -signal.SIGKILL:
            failures.append("kill-%d: the run ended (exit %s) before it was killed" % (k, proc.returncode))
        problems, summary = check_directory(out)
        restart_problems, restarted = newest_checkpoint_restarts(args.exe, args.deck, out)
        problems += restart_problems
        print("kill %d after %.3f s: %s; %s%s" % (k, delay, summary, restarted, "" if problems else ": ok"), flush=True)
        for p in problems:
            print("  FAIL", p)
            failures.append("kill-%d/%s" % (k, p))
        pvds.append(out / "particles.pvd")

    if args.pvbatch:
        verdict = open_in_paraview(args, pvds + [truncated_pvd])
        if not verdict[str(truncated_pvd)]:
            failures.append("pvbatch opened %s, whose newest .vtp is truncated, without complaint" % truncated_pvd)
        else:
            print("pvbatch reports the truncated .vtp: %s" % verdict[str(truncated_pvd)])
        for p in pvds:
            print("pvbatch %s: %s" % (p, verdict[str(p)] or "ok"))
            if verdict[str(p)]:
                failures.append("pvbatch %s: %s" % (p, verdict[str(p)]))
    else:
        print("pvbatch part skipped: no pvbatch with ParaView's Python (see tests/paraview/CMakeLists.txt); "
              "the files were checked with VTK's readers only")

    print("%.1f s" % (time.monotonic() - started))
    if failures:
        print("%d failure(s), seed %d" % (len(failures), seed))
        sys.exit(1)
    shutil.rmtree(args.out, ignore_errors=True)
    print("ok: %d kills, every file complete and readable" % args.runs)


if __name__ == "__main__":
    main()
