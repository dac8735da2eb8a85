#!/usr/bin/env python3
"""The Taylor bar's measured quantities from a run of decks/taylor-bar/taylor-bar*.deck.

usage: taylor_bar.py OUTPUT_DIR [--dx 0.0008] [--rho0 7830]   (base spacing in m)

From the last row of history.csv: final length L_f, impact-face diameter D_f, undeformed length X
(plastic strain > 1 %), plastic strain and temperature at the face centre, particle counts. Each
outermost particle centre lies half its own spacing inside the surface; a particle's spacing is
(m / rho0)^(1/3), read from the min:mass:face / min:mass:rod columns, so the corrections hold for
refined impact ends (taylor-bar.deck adds dx, which holds for one particle size only).

From the last particles_*.vtp (when it has plastic_strain and temperature): the face-centre
sample like a uniform run at the finest spacing, the 4 particles of group 'centre' nearest the
axis, of those the lower layer (in a refined run 'centre' holds the children of the 4 base particles).
"""
import base64, csv, glob, math, os, re, struct, sys, zlib


def history(out):
    with open(os.path.join(out, "history.csv")) as f:
        rows = list(csv.reader(f))
    names = rows[0]
    data = [[float(v) for v in r] for r in rows[1:]]
    col = lambda n: [r[names.index(n)] for r in data]
    return col, data[-1], names


def vtp_arrays(path):
    text = open(path).read()
    arrays = {}
    for m in re.finditer(r'<DataArray type="(\w+)" Name="(\w+)"(?: NumberOfComponents="(\d+)")?[^>]*>\s*([^<]*)<', text):
        kind, name, ncomp, payload = m.group(1), m.group(2), int(m.group(3) or 1), m.group(4).strip()
        if name in arrays or not payload:
            continue
        first = base64.b64decode(payload[:16])
        nblocks = struct.unpack("<I", first[:4])[0]
        hlen = 4 * math.ceil((3 + nblocks) * 4 / 3)
        header = struct.unpack("<%dI" % (3 + nblocks), base64.b64decode(payload[:hlen])[: 4 * (3 + nblocks)])
        raw = base64.b64decode(payload[hlen:])
        blob, pos = b"", 0
        for size in header[3:]:
            blob += zlib.decompress(raw[pos:pos + size])
            pos += size
        fmt = {"Float64": "d", "Int32": "i", "Int64": "q"}[kind]
        values = struct.unpack("<%d%s" % (len(blob) // struct.calcsize(fmt), fmt), blob)
        arrays[name] = [values[i:i + ncomp] for i in range(0, len(values), ncomp)] if ncomp > 1 else list(values)
    return arrays


def main():
    args = sys.argv[1:]
    out = args[0]
    dx = float(args[args.index("--dx") + 1]) if "--dx" in args else 0.8e-3
    rho0 = float(args[args.index("--rho0") + 1]) if "--rho0" in args else 7830.0
    col, last, names = history(out)
    spacing = lambda m: (m / rho0) ** (1 / 3)
    s_face = spacing(last[names.index("min:mass:face")]) if "min:mass:face" in names else dx
    top, bottom = last[names.index("max:position_z:rod")], min(last[names.index("min:position_z:face")],
                                                               last[names.index("min:position_z:centre")])
    Lf = top - bottom + dx / 2 + s_face / 2
    D = max(last[names.index("max:position_x:face")] - last[names.index("min:position_x:face")],
            last[names.index("max:position_y:face")] - last[names.index("min:position_y:face")]) + s_face
    X = top - last[names.index("max:position_z:rod:plastic_strain>0.01")]
    # The lattice's own length: the box rounds length / dx to whole cells (32.0 mm at 0.8 mm).
    first = [r[0] for r in [col(c) for c in names]]
    L0 = first[names.index("max:position_z:rod")] - min(first[names.index("min:position_z:face")],
                                                        first[names.index("min:position_z:centre")]) + dx
    # Taylor (1948): sigma = rho v0^2 (L0 - X) / (2 (L0 - L_f) ln(L0 / X)).
    sigma = rho0 * 287.0 ** 2 * (L0 - X) / (2 * (L0 - Lf) * math.log(L0 / X))
    n = col("particles")
    K, U = col("kinetic_energy"), col("internal_energy")
    Ec, Wd = col("Contact/wall/potential_energy"), col("Contact/wall/dissipated_energy")
    E = [(k + u + c + w) / K[0] for k, u, c, w in zip(K, U, Ec, Wd)]
    pz, Iz = col("momentum_z"), col("Bodies/wall/impulse_z")
    dP = max(abs(p + i - pz[0]) for p, i in zip(pz, Iz)) / abs(pz[0])
    print("particles start/peak/end %d/%d/%d, steps %d, face spacing %.3g mm" % (n[0], max(n), n[-1], last[names.index("step")], 1e3 * s_face))
    print("L0 %.2f mm, L_f %.2f mm (L_f/L0 %.3f), D_f %.2f mm, X %.2f mm (X/L0 %.3f), Taylor sigma %.0f MPa, "
          "centre (history) ep %.2f T %.0f K" % (
        1e3 * L0, 1e3 * Lf, Lf / L0, 1e3 * D, 1e3 * X, X / L0, 1e-6 * sigma, last[names.index("mean:plastic_strain:centre")],
        last[names.index("mean:temperature:centre")]))
    print("energy end %.4f (range %.4f-%.4f), |P + I - P0| <= %.1e |P0|, closest %.2f of R" % (
        E[-1], min(E), max(E), dP,
        min(col("Contact/wall/min_distance_fraction")) if "Contact/wall/min_distance_fraction" in names else float("nan")))
    files = sorted(glob.glob(os.path.join(out, "particles_*.vtp")))
    if files:
        a = vtp_arrays(files[-1])
        if "plastic_strain" in a and "group" in a:
            centre = 2  # groups in deck order: rod, face, centre
            idx = [i for i, g in enumerate(a["group"]) if g == centre]
            idx.sort(key=lambda i: a["Points"][i][0] ** 2 + a["Points"][i][1] ** 2)
            inner = idx[:8] if len(idx) > 4 else idx
            inner.sort(key=lambda i: a["Points"][i][2])
            lower = inner[:4]
            T = ("temperature %.0f K" % (sum(a["temperature"][i] for i in lower) / 4)) if "temperature" in a else ""
            print("centre, 4 nearest the axis, lower layer (%s): ep %.2f %s" % (
                os.path.basename(files[-1]), sum(a["plastic_strain"][i] for i in lower) / 4, T))


main()
