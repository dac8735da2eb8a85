#!/usr/bin/python3
"""A checkpoint read as docs/checkpoint.md tells a user to read it, with h5py: the layout it
documents, and values that must agree with the run that wrote it.

usage: read_with_h5py.py --exe build/bin/adaptsph --deck DECK --out DIR
Exit 0 when every check passes, 1 with the failures listed, 77 without h5py.
"""
import argparse
import os
import shutil
import subprocess
import sys

try:
    import h5py
except ImportError:
    print("SKIP: no h5py (Debian: python3-h5py, in tools/setup.sh)")
    sys.exit(77)

STEPS = 50

a = argparse.ArgumentParser()
a.add_argument("--exe", required=True)
a.add_argument("--deck", required=True)
a.add_argument("--out", required=True)
args = a.parse_args()
shutil.rmtree(args.out, ignore_errors=True)
run = subprocess.run([args.exe, "run", args.deck, "dx=2mm", f"Problem/output_directory={args.out}",
                      f"Problem/max_steps={STEPS}", "Outputs/checkpoint/type=hdf5_checkpoint"],
                     capture_output=True, text=True)
if run.returncode != 0:
    sys.exit(f"the run failed ({run.returncode}):\n{run.stdout}{run.stderr}")

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


path = os.path.join(args.out, f"checkpoint-{STEPS:09d}.h5")
check(os.path.exists(path), f"no {path}")
f = h5py.File(path, "r")
text = lambda name: f[name][()].decode()  # noqa: E731
check(text("format") == "adaptsph checkpoint", "format: " + text("format"))
check(f["version"][()][0] == 1, f"version {f['version'][()]}")
check(f["step"][()][0] == STEPS, f"step {f['step'][()]}")
check(f["time"][()][0] > 0 and f["dt"][()][0] > 0, "time and dt")
check(f["dimension"][()][0] == 2, "dimension")
n = len(f["particles/id"])
check(n > 0, "no particles")
names = text("particles/field_names").split("\n")[:-1]
check(sorted(names) == sorted(f["particles/fields"].keys()), f"field_names {names} against {list(f['particles/fields'])}")
check(f["particles/fields/position"].shape == (n, 2), f"position {f['particles/fields/position'].shape}, {n} particles")
check(f["particles/fields/mass"].shape == (n, 1), f"mass {f['particles/fields/mass'].shape}")
for key in ("origin", "level", "group"):
    check(len(f["particles/" + key]) == n, key)
check(f["particles/next_id"][()][0] >= n, "next_id")
keys = text("settings/names").split("\n")[:-1]
values = text("settings/values").split("\n")[:-1]
check(len(keys) == len(values), "settings names and values")
settings = dict(zip(keys, values))
check(float(settings.get("Materials/steel/youngs_modulus", "nan")) == 200e9,
      "Materials/steel/youngs_modulus: " + settings.get("Materials/steel/youngs_modulus", "missing"))
check("[Materials]" in text("deck") and "Outputs/checkpoint/type=hdf5_checkpoint" in text("deck"), "deck text")
monitors = text("monitors/names").split("\n")[:-1]
check(len(monitors) == len(f["monitors/values"]) and "Conditions/fixed_grip/force_x" in monitors, f"monitors {monitors}")
# The history's length at the checkpoint: the whole file, as the run ended there.
history = os.path.getsize(os.path.join(args.out, "history.csv"))
check(f["modules/Outputs/history/bytes"][()][0] <= history, "history bytes")

for fail in failures:
    print("FAIL:", fail)
print(f"{path}: {n} particles, {len(names)} fields, {len(keys)} settings; "
      f"{'all checks passed' if not failures else str(len(failures)) + ' failed'}")
sys.exit(1 if failures else 0)
