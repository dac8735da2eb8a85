#!/usr/bin/python3
"""Finite-element reference for the double-edge notched tensile specimen (docs/notched-test.md).

Gmsh meshes the 2D specimen (6-node triangles, refined at the two notch roots), CalculiX (ccx)
solves it in plane strain (CPE6), and this script reads ccx's .frd/.dat and writes CSV files:
an elastic load case (Kt), an elastic-plastic one just past first yield (plastic zone), for a
sequence of meshes (convergence, Richardson estimate of the finest mesh's error).

Units: mm, N, MPa (so forces per unit thickness are N/mm, stresses MPa).

    /usr/bin/python3 tools/fe/notched_reference.py --out decks/notched/fe-reference
    /usr/bin/python3 tools/fe/notched_reference.py --check decks/notched/fe-reference --meshes 0.2,0.1
    /usr/bin/python3 tools/fe/notched_reference.py --vtu decks/notched/fe-reference/elastic/field.vtu --meshes 0.1

--vtu writes the elastic case of one mesh (the last of --meshes) as a VTK unstructured grid, for
pictures (tools/plot/notched_figures.py): the quadratic triangles and the nodal von Mises and
stress components; the field data `delta_mm` is the top displacement it was solved at.

Only the standard library is used. Exit code 77 with --check when gmsh or ccx is missing (CTest's
SKIP_RETURN_CODE).
"""
import argparse
import csv
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

# --- the specimen (the paper's, as in decks/notched) -------------------------------------------
WIDTH = 10.0      # x in [0, WIDTH]
LENGTH = 13.4     # y in [0, LENGTH]
NOTCH_R = 1.5     # notch radius
NOTCH_C = 0.2     # notch centres lie NOTCH_C outside the long sides: (-0.2, 6.7), (10.2, 6.7)
Y_NOTCH = LENGTH / 2
ROOT_L = NOTCH_R - NOTCH_C          # left root x = 1.3
ROOT_R = WIDTH - ROOT_L             # right root x = 8.7
NOTCH_T = ROOT_L                    # notch depth t = 1.3
NET_WIDTH = ROOT_R - ROOT_L         # ligament d = 7.4

def set_length(length):
    """Another specimen length, notches still halfway (for comparisons with handbook values)."""
    global LENGTH, Y_NOTCH
    LENGTH, Y_NOTCH = length, length / 2


# the programs, from PATH unless --gmsh / --ccx name them
TOOLS = {"gmsh": "gmsh", "ccx": "ccx"}

# --- steel C45E ---------------------------------------------------------------------------------
E_MOD = 210000.0   # MPa
NU = 0.3
DENSITY = 7.7e-9   # t/mm^3 (7700 kg/m^3); unused by a static step, kept so the deck is complete
YIELD = 711.0      # MPa, perfectly plastic von Mises

# Nodal PEEQ (extrapolated from integration points) above this counts as plastic: 1e-3 of the
# yield strain 711/210000 = 3.4e-3, well above round-off, well below any real plastic strain.
PEEQ_PLASTIC = 1e-3 * YIELD / E_MOD


def peterson_kt(t, r, D):
    """Kt (net section) for a flat tension bar with opposite U-shaped notches: the curve fit of
    Peterson's Stress Concentration Factors (Pilkey, chart 2.4; from photoelastic data), for
    0.1 <= t/r <= 2, plane stress."""
    q, s = t / r, math.sqrt(t / r)
    c = (0.955 + 2.169 * s - 0.081 * q, -1.557 - 4.046 * s + 1.032 * q,
         4.013 + 0.424 * s - 0.748 * q, -2.461 + 1.538 * s - 0.236 * q)
    x = 2 * t / D
    return sum(ci * x ** i for i, ci in enumerate(c))


def roark_kt(t, r, D):
    """The same from Roark's Formulas for Stress and Strain, table 17.1 case 2a (two U-notches,
    axial tension), 0.1 <= h/r <= 2. At t = r it agrees to 0.3 % with Peterson's series for
    opposite semicircular notches, 3.065 - 3.472x + 1.009x^2 + 0.405x^3; the U-notch fit above is
    7 % lower there. (Coefficients as transcribed; check them against the books.)"""
    q, s = t / r, math.sqrt(t / r)
    c = (0.850 + 2.628 * s - 0.413 * q, -1.119 - 4.826 * s + 2.575 * q,
         3.563 - 0.514 * s - 2.402 * q, -2.294 + 2.713 * s + 0.240 * q)
    x = 2 * t / D
    return sum(ci * x ** i for i, ci in enumerate(c))


# --- geometry and mesh --------------------------------------------------------------------------
def geo_text(h_root, h_far, dist_min, dist_max):
    """Gmsh .geo: two surfaces (below and above y = 6.7) sharing the ligament line, so that the
    ligament has nodes; sizes from a threshold on the distance to the two roots."""
    return f"""// Double-edge notched specimen, written by tools/fe/notched_reference.py. Units mm.
W = {WIDTH}; L = {LENGTH}; r = {NOTCH_R}; c = {NOTCH_C}; yn = {Y_NOTCH};
hr = {h_root};   // element size at the notch roots
hf = {h_far};    // element size far from them
a = Sqrt(r^2 - c^2);   // half the notch mouth on the long sides
Point(1) = {{0, 0, 0}};        Point(2) = {{W, 0, 0}};
Point(3) = {{W, yn - a, 0}};   Point(4) = {{W - (r - c), yn, 0}};   // right root
Point(5) = {{W, yn + a, 0}};   Point(6) = {{W, L, 0}};
Point(7) = {{0, L, 0}};        Point(8) = {{0, yn + a, 0}};
Point(9) = {{r - c, yn, 0}};   Point(10) = {{0, yn - a, 0}};        // left root
Point(11) = {{-c, yn, 0}};     Point(12) = {{W + c, yn, 0}};       // notch centres
Line(1) = {{1, 2}};  Line(2) = {{2, 3}};
Circle(3) = {{3, 12, 4}};  Circle(4) = {{4, 12, 5}};
Line(5) = {{5, 6}};  Line(6) = {{6, 7}};  Line(7) = {{7, 8}};
Circle(8) = {{8, 11, 9}};  Circle(9) = {{9, 11, 10}};
Line(10) = {{10, 1}};
Line(11) = {{9, 4}};   // the ligament, y = yn
Curve Loop(1) = {{1, 2, 3, -11, 9, 10}};  Plane Surface(1) = {{1}};
Curve Loop(2) = {{11, 4, 5, 6, 7, 8}};    Plane Surface(2) = {{2}};
Physical Surface("SOLID", 1) = {{1, 2}};
Physical Curve("BOTTOM", 11) = {{1}};
Physical Curve("TOP", 12) = {{6}};
Physical Curve("LIGAMENT", 13) = {{11}};
Physical Curve("NOTCHL", 14) = {{8, 9}};
Physical Curve("NOTCHR", 15) = {{3, 4}};
Field[1] = Distance;  Field[1].PointsList = {{4, 9}};
Field[2] = Threshold; Field[2].InField = 1;
Field[2].SizeMin = hr; Field[2].SizeMax = hf;
Field[2].DistMin = {dist_min}; Field[2].DistMax = {dist_max};
Background Field = 2;
Mesh.MeshSizeFromPoints = 0; Mesh.MeshSizeFromCurvature = 0; Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeMax = hf;
Mesh.Algorithm = 6;          // Frontal-Delaunay
Mesh.ElementOrder = 2;       // 6-node triangles, mid-side nodes on the notch arcs
Mesh.SecondOrderLinear = 0;
General.NumThreads = 1;
"""


def read_msh2(path):
    """Nodes {id: (x, y)}, 6-node triangles [(n1..n6)], node sets {physical tag: set(ids)}."""
    nodes, tris, sets = {}, [], {}
    with open(path) as f:
        lines = iter(f.read().split("\n"))
    for line in lines:
        if line == "$Nodes":
            for _ in range(int(next(lines))):
                p = next(lines).split()
                nodes[int(p[0])] = (float(p[1]), float(p[2]))
        elif line == "$Elements":
            for _ in range(int(next(lines))):
                p = [int(v) for v in next(lines).split()]
                etype, ntags = p[1], p[2]
                phys, conn = p[3], p[3 + ntags:]
                if etype == 9:            # 6-node triangle: Gmsh's and ccx's node order agree
                    tris.append(conn)
                elif etype == 8:          # 3-node line of a physical curve: a node set
                    sets.setdefault(phys, set()).update(conn)
    return nodes, tris, sets


def orient(nodes, tri):
    """ccx needs counter-clockwise 2D elements."""
    (x1, y1), (x2, y2), (x3, y3) = (nodes[n] for n in tri[:3])
    if (x2 - x1) * (y3 - y1) - (x3 - x1) * (y2 - y1) > 0:
        return tri
    return [tri[0], tri[2], tri[1], tri[5], tri[4], tri[3]]


def write_inp(path, nodes, tris, sets, delta, plastic, increments, element="CPE6"):
    out = ["*HEADING", "Double-edge notched specimen, plane strain (tools/fe/notched_reference.py)",
           "*NODE, NSET=NALL"]
    out += [f"{n}, {x:.12g}, {y:.12g}" for n, (x, y) in sorted(nodes.items())]
    out.append(f"*ELEMENT, TYPE={element}, ELSET=SOLID")
    out += [f"{i}, " + ", ".join(str(n) for n in orient(nodes, t)) for i, t in enumerate(tris, 1)]
    for name, tag in (("BOTTOM", 11), ("TOP", 12)):
        ids = sorted(sets[tag])
        out.append(f"*NSET, NSET={name}")
        out += [", ".join(str(n) for n in ids[i:i + 12]) for i in range(0, len(ids), 12)]
    out += ["*MATERIAL, NAME=C45E", "*ELASTIC", f"{E_MOD}, {NU}", "*DENSITY", f"{DENSITY}"]
    if plastic:
        out += ["*PLASTIC", f"{YIELD}, 0."]          # perfectly plastic
    out += ["*SOLID SECTION, ELSET=SOLID, MATERIAL=C45E", "1.",   # thickness 1 mm
            "*STEP, INC=1000", "*STATIC"]
    if plastic:
        # fixed increments so that every mesh is loaded along the same path
        out.append(f"{1.0 / increments}, 1.0, {1e-3 / increments}, {1.0 / increments}")
    out += ["*BOUNDARY", "BOTTOM, 1, 2, 0.", "TOP, 1, 1, 0.", f"TOP, 2, 2, {delta:.12g}",
            "*NODE PRINT, NSET=TOP, TOTALS=ONLY", "RF",
            "*NODE FILE, FREQUENCY=1000", "U", "*EL FILE, FREQUENCY=1000", "S, PEEQ" if plastic else "S", "*END STEP"]
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def read_frd(path):
    """Last block of each result in a ccx .frd: {name: {node: [values]}} (fixed-width E12.5)."""
    results, name, block = {}, None, None
    with open(path) as f:
        for line in f:
            if line.startswith(" -4"):
                name, block = line.split()[1], {}
            elif line.startswith(" -1") and block is not None:
                vals = [float(line[13 + 12 * i:25 + 12 * i]) for i in range((len(line.rstrip("\n")) - 13) // 12)]
                block[int(line[3:13])] = vals
            elif line.startswith(" -3") and block is not None:
                results[name] = block
                block = None
    return results


def read_total_rf(path):
    """Last 'total force' of set TOP in a ccx .dat."""
    with open(path) as f:
        lines = f.readlines()
    last = None
    for i, line in enumerate(lines):
        if line.strip().startswith("total force"):
            j = i + 1
            while not lines[j].strip():
                j += 1
            last = [float(v) for v in lines[j].split()]
    if last is None:
        raise RuntimeError(f"no reaction-force totals in {path}")
    return last


def von_mises(s):
    sxx, syy, szz, sxy, syz, szx = s
    return math.sqrt(0.5 * ((sxx - syy) ** 2 + (syy - szz) ** 2 + (szz - sxx) ** 2)
                     + 3 * (sxy ** 2 + syz ** 2 + szx ** 2))


def run(cmd, cwd, log):
    env = dict(os.environ, OMP_NUM_THREADS="1", CCX_NPROC_STIFFNESS="1",
               CCX_NPROC_RESULTS="1", CCX_NPROC_EQUATION_SOLVER="1")
    with open(os.path.join(cwd, log), "w") as f:
        r = subprocess.run(cmd, cwd=cwd, stdout=f, stderr=subprocess.STDOUT, env=env)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed (exit {r.returncode}); see {os.path.join(cwd, log)}")


class Mesh:
    def __init__(self, work, h_root, h_far, dist_min, dist_max):
        os.makedirs(work, exist_ok=True)
        self.work, self.h_root, self.h_far = work, h_root, h_far
        self.geo = geo_text(h_root, h_far, dist_min, dist_max)
        with open(os.path.join(work, "notched.geo"), "w") as f:
            f.write(self.geo)
        run([TOOLS["gmsh"], "notched.geo", "-2", "-nt", "1", "-format", "msh22", "-o", "notched.msh"], work, "gmsh.log")
        self.nodes, self.tris, self.sets = read_msh2(os.path.join(work, "notched.msh"))

    def solve(self, job, delta, plastic=False, increments=4, element="CPE6"):
        """Runs ccx; returns the load case's fields and measures."""
        self.element = element
        write_inp(os.path.join(self.work, job + ".inp"), self.nodes, self.tris, self.sets,
                  delta, plastic, increments, element)
        run([TOOLS["ccx"], "-i", job], self.work, job + ".log")
        frd = read_frd(os.path.join(self.work, job + ".frd"))
        stress = frd["STRESS"]
        peeq = frd.get("PE", {})
        fy = read_total_rf(os.path.join(self.work, job + ".dat"))[1]
        return Case(self, delta, plastic, stress, peeq, fy)


class Case:
    def __init__(self, mesh, delta, plastic, stress, peeq, fy):
        self.mesh, self.delta, self.plastic = mesh, delta, plastic
        nodes = mesh.nodes
        self.vm = {n: von_mises(s) for n, s in stress.items()}
        self.stress, self.peeq = stress, peeq
        self.force = fy                                   # N per mm of thickness
        self.sigma_net = fy / NET_WIDTH                   # MPa
        near = lambda p: min(nodes, key=lambda n: (nodes[n][0] - p[0]) ** 2 + (nodes[n][1] - p[1]) ** 2)
        self.root_l, self.root_r = near((ROOT_L, Y_NOTCH)), near((ROOT_R, Y_NOTCH))
        self.syy_root = stress[self.root_l][1]
        self.vm_root = self.vm[self.root_l]
        self.syy_root_r = stress[self.root_r][1]
        self.vm_max_node = max(self.vm, key=self.vm.get)  # first yield is where von Mises peaks
        self.vm_max = self.vm[self.vm_max_node]
        lig = sorted(mesh.sets[13], key=lambda n: nodes[n][0])
        self.ligament = [n for n in lig if nodes[n][0] <= WIDTH / 2 + 1e-9]
        # the ligament's own resultant: a check of the reaction force (trapezoidal rule over nodes)
        xs = [nodes[n][0] for n in lig]
        ys = [stress[n][1] for n in lig]
        self.ligament_force = sum(0.5 * (ys[i] + ys[i + 1]) * (xs[i + 1] - xs[i]) for i in range(len(xs) - 1))
        self.plastic_zone = self._plastic_zone() if plastic else 0.0

    def _plastic_zone(self):
        """Distance from the left root along the ligament to where nodal PEEQ drops below
        PEEQ_PLASTIC (linear interpolation between the last plastic and first elastic node)."""
        nodes, prev = self.mesh.nodes, None
        for n in self.ligament:
            x, p = nodes[n][0], self.peeq.get(n, [0.0])[0]
            if p < PEEQ_PLASTIC:
                if prev is None:
                    return 0.0
                x0, p0 = prev
                return x0 + (p0 - PEEQ_PLASTIC) / (p0 - p) * (x - x0) - ROOT_L
            prev = (x, p)
        return WIDTH / 2 - ROOT_L

    def write(self, folder, extra):
        os.makedirs(folder, exist_ok=True)
        nodes = self.mesh.nodes
        with open(os.path.join(folder, "ligament.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["x_mm", "von_mises_MPa", "sigma_yy_MPa", "sigma_xx_MPa", "sigma_zz_MPa", "peeq"])
            for n in self.ligament:
                s = self.stress[n]
                w.writerow([f"{nodes[n][0]:.6f}", f"{self.vm[n]:.4f}", f"{s[1]:.4f}", f"{s[0]:.4f}",
                            f"{s[2]:.4f}", f"{self.peeq.get(n, [0.0])[0]:.4e}"])
        # left notch: angle from the root seen from its centre, positive upwards (y > 6.7)
        rows = []
        for n in self.mesh.sets[14]:
            x, y = nodes[n]
            th = math.atan2(y - Y_NOTCH, x + NOTCH_C)
            sxx, syy, _, sxy = self.stress[n][:4]
            stt = sxx * math.sin(th) ** 2 - 2 * sxy * math.sin(th) * math.cos(th) + syy * math.cos(th) ** 2
            rows.append((th, n, stt))
        rows.sort()
        with open(os.path.join(folder, "notch.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["angle_deg", "arc_mm", "x_mm", "y_mm", "von_mises_MPa", "sigma_tangential_MPa", "peeq"])
            for th, n, stt in rows:
                w.writerow([f"{math.degrees(th):.4f}", f"{NOTCH_R * th:.6f}", f"{nodes[n][0]:.6f}",
                            f"{nodes[n][1]:.6f}", f"{self.vm[n]:.4f}", f"{stt:.4f}",
                            f"{self.peeq.get(n, [0.0])[0]:.4e}"])
        x, y = nodes[self.vm_max_node]
        summary = [
            ("load_case", "elastic-plastic" if self.plastic else "elastic", ""),
            ("h_root", self.mesh.h_root, "mm"), ("h_far", self.mesh.h_far, "mm"),
            ("elements", len(self.mesh.tris), self.mesh.element), ("nodes", len(nodes), ""),
            ("delta", f"{self.delta:.6e}", "mm"),
            ("reaction_force_F", f"{self.force:.6f}", "N/mm (per mm of thickness)"),
            ("ligament_resultant", f"{self.ligament_force:.6f}", "N/mm (integral of sigma_yy on y=6.7; checks F)"),
            ("sigma_net", f"{self.sigma_net:.6f}", "MPa (F / 7.4 mm)"),
            ("sigma_yy_root", f"{self.syy_root:.4f}", "MPa (left root node)"),
            ("sigma_yy_root_right", f"{self.syy_root_r:.4f}", "MPa (right root node; symmetry check)"),
            ("von_mises_root", f"{self.vm_root:.4f}", "MPa"),
            ("von_mises_max", f"{self.vm_max:.4f}", f"MPa (at x={x:.4f} y={y:.4f})"),
            ("Kt", f"{self.syy_root / self.sigma_net:.5f}", "sigma_yy_root / sigma_net"),
            ("Kvm", f"{self.vm_root / self.sigma_net:.5f}", "von_mises_root / sigma_net"),
        ] + extra
        if self.plastic:
            summary.append(("plastic_zone_ligament", f"{self.plastic_zone:.5f}",
                            f"mm from the root along y=6.7 (nodal PEEQ > {PEEQ_PLASTIC:.2e})"))
            summary.append(("peeq_root", f"{self.peeq.get(self.root_l, [0.0])[0]:.4e}", ""))
        with open(os.path.join(folder, "summary.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["key", "value", "unit_or_note"])
            w.writerows(summary)


def write_vtu(path, case):
    """The case's mesh and nodal stresses as an ASCII .vtu (VTK_QUADRATIC_TRIANGLE cells), in mm
    and MPa; only the nodes of the triangles (Gmsh may keep unconnected geometry points)."""
    mesh = case.mesh
    tris = [orient(mesh.nodes, t) for t in mesh.tris]
    used = sorted({n for t in tris for n in t})
    index = {n: i for i, n in enumerate(used)}
    fields = [("von_mises", lambda n: case.vm[n])] + [
        (name, lambda n, k=k: case.stress[n][k])
        for k, name in ((0, "sigma_xx"), (1, "sigma_yy"), (2, "sigma_zz"), (3, "sigma_xy"))]
    out = ['<?xml version="1.0"?>',
           '<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">',
           "<UnstructuredGrid>",
           "<FieldData>",
           f'<DataArray type="Float64" Name="delta_mm" NumberOfTuples="1" format="ascii">{case.delta:.9g}</DataArray>',
           f'<DataArray type="Float64" Name="h_root_mm" NumberOfTuples="1" format="ascii">{mesh.h_root:.9g}</DataArray>',
           "</FieldData>",
           f'<Piece NumberOfPoints="{len(used)}" NumberOfCells="{len(tris)}">',
           "<PointData>"]
    for name, value in fields:
        out.append(f'<DataArray type="Float32" Name="{name}" format="ascii">')
        out += [" ".join(f"{value(n):.6g}" for n in used[i:i + 8]) for i in range(0, len(used), 8)]
        out.append("</DataArray>")
    out += ["</PointData>", "<Points>", '<DataArray type="Float32" NumberOfComponents="3" format="ascii">']
    out += [" ".join(f"{mesh.nodes[n][0]:.7g} {mesh.nodes[n][1]:.7g} 0" for n in used[i:i + 4])
            for i in range(0, len(used), 4)]
    out += ["</DataArray>", "</Points>", "<Cells>", '<DataArray type="Int32" Name="connectivity" format="ascii">']
    out += [" ".join(str(index[n]) for n in t) for t in tris]
    out += ["</DataArray>", '<DataArray type="Int32" Name="offsets" format="ascii">']
    out += [" ".join(str(6 * (i + j + 1)) for j in range(min(16, len(tris) - i))) for i in range(0, len(tris), 16)]
    out += ["</DataArray>", '<DataArray type="UInt8" Name="types" format="ascii">']
    out += [" ".join(["22"] * min(32, len(tris) - i)) for i in range(0, len(tris), 32)]   # quadratic triangle
    out += ["</DataArray>", "</Cells>", "</Piece>", "</UnstructuredGrid>", "</VTKFile>"]
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def vtu(args):
    """Meshes and solves the elastic case of the last of --meshes only; writes it to args.vtu."""
    h = args.meshes[-1]
    work = args.keep or tempfile.mkdtemp(prefix="notched-fe-")
    try:
        case = Mesh(os.path.join(work, f"h{h:g}"), h, h * args.far_ratio, args.dist_min,
                    args.dist_max).solve("elastic", args.delta_elastic, element=args.element)
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    os.makedirs(os.path.dirname(os.path.abspath(args.vtu)), exist_ok=True)
    write_vtu(args.vtu, case)
    print(f"{args.vtu}: h_root={h:g} mm, {len(case.mesh.tris)} elements, delta={case.delta:g} mm, "
          f"von Mises max {case.vm_max:.3f} MPa, Kt={case.syy_root / case.sigma_net:.4f}")


def richardson(f1, f2, f3, ratio):
    """Observed order and extrapolated value from three meshes refined by `ratio`; None when
    the differences do not shrink monotonically (no asymptotic range)."""
    d1, d2 = f1 - f2, f2 - f3
    if d2 == 0 or d1 / d2 <= 1:
        return None, None
    p = math.log(d1 / d2) / math.log(ratio)
    return p, f3 - d2 / (ratio ** p - 1)


def compute(args, out, work):
    """All meshes, both load cases; returns the convergence rows."""
    rows, meshes = [], []
    for h in args.meshes:
        m = Mesh(os.path.join(work, f"h{h:g}"), h, h * args.far_ratio, args.dist_min, args.dist_max)
        t0 = time.time()
        el = m.solve("elastic", args.delta_elastic, element=args.element)
        if el.vm_max >= YIELD:
            raise RuntimeError(f"delta {args.delta_elastic} mm yields (von Mises {el.vm_max:.1f} MPa): not elastic")
        meshes.append((m, el, time.time() - t0))
    # Onset of yield from the finest mesh (elasticity is linear: stresses scale with delta),
    # the elastic-plastic case a little past it, the same delta on every mesh.
    finest = meshes[-1][1]
    delta_yield = args.delta_elastic * YIELD / finest.vm_max
    delta_pl = args.delta_plastic if args.delta_plastic else args.onset_factor * delta_yield
    kt_book = (peterson_kt(NOTCH_T, NOTCH_R, WIDTH), roark_kt(NOTCH_T, NOTCH_R, WIDTH))
    for i, (m, el, t_el) in enumerate(meshes):
        t0 = time.time()
        pl = m.solve("plastic", delta_pl, plastic=True, increments=args.increments, element=args.element)
        rows.append({
            "h_root_mm": m.h_root, "h_far_mm": m.h_far, "elements": len(m.tris), "nodes": len(m.nodes),
            "F_per_delta_N_per_mm2": el.force / el.delta,
            "sigma_net_MPa": el.sigma_net, "sigma_yy_root_MPa": el.syy_root, "von_mises_root_MPa": el.vm_root,
            "Kt": el.syy_root / el.sigma_net, "Kvm": el.vm_root / el.sigma_net,
            "Kvm_max": el.vm_max / el.sigma_net,
            "delta_yield_mm": el.delta * YIELD / el.vm_max,
            "F_plastic_N_per_mm": pl.force, "von_mises_root_plastic_MPa": pl.vm_root,
            "plastic_zone_mm": pl.plastic_zone,
            # equilibrium: the ligament's resultant against the reaction at the top
            "equilibrium_rel": (el.ligament_force - el.force) / el.force,
            "seconds": t_el + time.time() - t0,
        })
        if i == len(meshes) - 1 and out:
            common = [("delta_yield_onset", f"{delta_yield:.6e}", "mm (finest mesh: delta_elastic * 711 / von_mises_max)"),
                      ("Kt_peterson_chart_2_4", f"{kt_book[0]:.4f}", "opposite U-notches, t/r=0.867, 2t/D=0.26, plane stress"),
                      ("Kt_roark_table_17_1_2a", f"{kt_book[1]:.4f}", "the same, Roark's fit")]
            el.write(os.path.join(out, "elastic"), common + [
                ("sigma_net_at_yield_onset", f"{el.sigma_net * YIELD / el.vm_max:.4f}", "MPa")])
            pl.write(os.path.join(out, "plastic"), common + [
                ("onset_factor", f"{delta_pl / delta_yield:.4f}", "delta / delta_yield_onset")])
            with open(os.path.join(out, "notched.geo"), "w") as f:
                f.write(m.geo)
    return rows, delta_yield, delta_pl, kt_book


# per mesh; the elastic case's stresses are at delta_elastic (inputs.csv), the plastic ones at delta_plastic
COLUMNS = ["h_root_mm", "h_far_mm", "elements", "nodes", "F_per_delta_N_per_mm2", "sigma_net_MPa",
           "sigma_yy_root_MPa", "von_mises_root_MPa", "Kt", "Kvm", "Kvm_max", "delta_yield_mm",
           "F_plastic_N_per_mm", "von_mises_root_plastic_MPa", "plastic_zone_mm", "equilibrium_rel"]
# quantities whose convergence is estimated
ESTIMATED = ["F_per_delta_N_per_mm2", "sigma_yy_root_MPa", "von_mises_root_MPa", "Kt", "Kvm", "Kvm_max",
             "delta_yield_mm", "F_plastic_N_per_mm", "plastic_zone_mm"]


def write_convergence(out, rows, args, delta_pl, kt_book):
    with open(os.path.join(out, "convergence.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        for r in rows:
            w.writerow([r[c] if isinstance(r[c], int) else f"{r[c]:.6g}" for c in COLUMNS])
    with open(os.path.join(out, "convergence-estimate.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["quantity", "finest", "difference_two_finest", "observed_order", "richardson",
                    "estimated_error_finest", "relative_error_finest"])
        for q in ESTIMATED:
            v = [r[q] for r in rows]
            diff = v[-1] - v[-2] if len(v) > 1 else float("nan")
            p, ext = richardson(*v[-3:], rows[-2]["h_root_mm"] / rows[-1]["h_root_mm"]) if len(v) > 2 else (None, None)
            err = abs(v[-1] - ext) if ext is not None else abs(diff)   # no asymptotic range: the difference
            w.writerow([q, f"{v[-1]:.6g}", f"{diff:.3g}", f"{p:.3g}" if p else "", f"{ext:.6g}" if ext else "",
                        f"{err:.3g}", f"{err / abs(v[-1]):.3g}" if v[-1] else ""])
    with open(os.path.join(out, "inputs.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["key", "value"])
        w.writerows([("meshes", ",".join(f"{h:g}" for h in args.meshes)), ("far_ratio", args.far_ratio),
                     ("dist_min", args.dist_min), ("dist_max", args.dist_max),
                     ("delta_elastic", args.delta_elastic), ("delta_plastic", f"{delta_pl:.6e}"),
                     ("increments", args.increments), ("element", args.element), ("length", LENGTH),
                     ("gmsh", gmsh_version()),
                     ("ccx", ccx_version())])


def gmsh_version():
    r = subprocess.run([TOOLS["gmsh"], "--version"], capture_output=True, text=True)
    return (r.stdout + r.stderr).strip()


def ccx_version():
    r = subprocess.run([TOOLS["ccx"], "-v"], capture_output=True, text=True)
    return " ".join((r.stdout + r.stderr).split()).replace("This is ", "")


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


# Tolerances of --check, relative to the stored value of the same mesh. The meshes are Gmsh's:
# another Gmsh version may place the nodes differently, which moves a result by about that mesh's
# discretisation error. So a quantity may differ from the stored one by its stored change from that
# mesh to the finest (its discretisation error, bounded above) or by FLOOR, whichever is larger.
# FLOOR is about the 0.2 mm mesh's own error against the 0.05 mm one (Kt 0.44 %, von Mises
# 0.84 %, F 0.05 %: convergence.csv), so it does not hide a change of model. With the same
# Gmsh and ccx the results agree to the printed digits.
FLOOR = {"Kt": 0.005, "Kvm": 0.007, "Kvm_max": 0.007, "F_per_delta_N_per_mm2": 0.002,
         "delta_yield_mm": 0.005, "F_plastic_N_per_mm": 0.002}
# The plastic zone's edge is where nodal PEEQ (extrapolated, averaged) crosses a threshold between
# two ligament nodes: a re-mesh moves that crossing by a fraction of the root element; a quarter.
ZONE_FLOOR_ELEMENTS = 0.25
# Equilibrium, independent of the stored values: the trapezoidal integral of nodal sigma_yy along the
# ligament matches the top's reaction to 0.1 % on the 0.2 mm mesh; 1 % flags a real inconsistency.
EQUILIBRIUM_TOL = 0.01


def check(args):
    for tool, path in TOOLS.items():
        if not shutil.which(path):
            print(f"SKIP: {tool} not found ({path}); Debian: apt-get install calculix-ccx gmsh (tools/setup.sh does)")
            return 77
    ref = args.check
    inputs = {r["key"]: r["value"] for r in read_csv(os.path.join(ref, "inputs.csv"))}
    stored = read_csv(os.path.join(ref, "convergence.csv"))
    finest = stored[-1]
    args.far_ratio, args.dist_min, args.dist_max = (float(inputs[k]) for k in ("far_ratio", "dist_min", "dist_max"))
    args.delta_elastic, args.delta_plastic = float(inputs["delta_elastic"]), float(inputs["delta_plastic"])
    args.increments, args.element = int(inputs["increments"]), inputs.get("element", "CPE6")
    set_length(float(inputs.get("length", LENGTH)))
    print(f"stored: gmsh {inputs['gmsh']}, ccx {inputs['ccx']}; here: gmsh {gmsh_version()}, ccx {ccx_version()}")
    with tempfile.TemporaryDirectory(prefix="notched-fe-") as work:
        rows, _, _, _ = compute(args, None, work)
    failed = 0
    for r in rows:
        s = next((x for x in stored if math.isclose(float(x["h_root_mm"]), r["h_root_mm"])), None)
        if s is None:
            print(f"FAIL: no stored mesh h_root={r['h_root_mm']}")
            failed += 1
            continue
        for q, floor in list(FLOOR.items()) + [("plastic_zone_mm", None)]:
            got, want, best = r[q], float(s[q]), float(finest[q])
            if floor is None:
                tol = max(abs(want - best), ZONE_FLOOR_ELEMENTS * r["h_root_mm"])
            else:
                tol = max(abs(want - best), floor * abs(want))
            ok = abs(got - want) <= tol
            failed += not ok
            print(f"{'ok  ' if ok else 'FAIL'} h_root={r['h_root_mm']:g} {q}: {got:.6g} stored {want:.6g} "
                  f"(|diff| {abs(got - want):.3g} <= tol {tol:.3g})  [{r['seconds']:.1f} s]")
        ok = abs(r["equilibrium_rel"]) <= EQUILIBRIUM_TOL
        failed += not ok
        print(f"{'ok  ' if ok else 'FAIL'} h_root={r['h_root_mm']:g} equilibrium: ligament resultant / reaction - 1 = "
              f"{r['equilibrium_rel']:.2e} (|.| <= {EQUILIBRIUM_TOL})")
    print(f"notched FE reference: {len(rows) * (len(FLOOR) + 2) - failed} checks within tolerance, {failed} outside")
    return 1 if failed else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", help="folder for the CSV files (e.g. decks/notched/fe-reference)")
    ap.add_argument("--check", metavar="REFDIR", help="recompute --meshes and compare with the stored REFDIR")
    ap.add_argument("--meshes", default="0.2,0.1,0.05", help="element sizes at the notch roots, mm, coarse to fine")
    ap.add_argument("--far-ratio", type=float, default=5.0, help="far-field size / root size (same for every mesh)")
    ap.add_argument("--dist-min", type=float, default=0.3, help="distance from a root within which size = h_root, mm")
    ap.add_argument("--dist-max", type=float, default=4.0, help="distance beyond which size = h_far, mm")
    ap.add_argument("--delta-elastic", type=float, default=1e-3, help="top displacement of the elastic case, mm")
    ap.add_argument("--onset-factor", type=float, default=1.2,
                    help="elastic-plastic case: delta = factor * delta at first yield (finest mesh)")
    ap.add_argument("--delta-plastic", type=float, default=None, help="override the elastic-plastic delta, mm")
    # 2 and 10 fixed increments give the same results to 1e-5 (proportional loading, small plastic
    # zone); each increment costs a few Newton iterations of the expanded 3D model
    ap.add_argument("--increments", type=int, default=4, help="fixed increments of the elastic-plastic step")
    ap.add_argument("--plane-stress", action="store_true",
                    help="CPS6 instead of CPE6 (to compare with plane-stress handbook values)")
    ap.add_argument("--length", type=float, default=LENGTH,
                    help="specimen length, mm (the handbook comparison uses a long bar, clamps far away)")
    ap.add_argument("--gmsh", default="gmsh", help="the gmsh program")
    ap.add_argument("--ccx", default="ccx", help="the CalculiX ccx program")
    ap.add_argument("--keep", metavar="DIR", help="keep the Gmsh/ccx files in DIR")
    ap.add_argument("--vtu", metavar="PATH",
                    help="write the elastic case of the last of --meshes as a .vtu (mesh, nodal stresses); "
                         "with --out the CSV files are written too")
    args = ap.parse_args()
    args.meshes = [float(h) for h in args.meshes.split(",")]
    args.element = "CPS6" if args.plane_stress else "CPE6"
    TOOLS.update(gmsh=args.gmsh, ccx=args.ccx)
    set_length(args.length)
    if args.check:
        sys.exit(check(args))
    if args.vtu:
        vtu(args)
        if not args.out:
            return
    if not args.out:
        ap.error("--out, --check or --vtu is needed")
    os.makedirs(args.out, exist_ok=True)
    work = args.keep or tempfile.mkdtemp(prefix="notched-fe-")
    try:
        rows, delta_yield, delta_pl, kt_book = compute(args, args.out, work)
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    write_convergence(args.out, rows, args, delta_pl, kt_book)
    for r in rows:
        print(f"h_root={r['h_root_mm']:g} mm: {r['elements']} elements, Kt={r['Kt']:.4f}, Kvm={r['Kvm']:.4f}, "
              f"delta_yield={r['delta_yield_mm']:.4e} mm, plastic zone {r['plastic_zone_mm']:.4f} mm "
              f"[{r['seconds']:.1f} s]")
    print(f"delta_yield (finest) {delta_yield:.4e} mm, elastic-plastic delta {delta_pl:.4e} mm, "
          f"handbook Kt: Peterson chart 2.4 {kt_book[0]:.4f}, Roark 17.1-2a {kt_book[1]:.4f}")


if __name__ == "__main__":
    main()
