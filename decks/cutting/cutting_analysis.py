"""Measures a finished run of orthogonal-cutting.deck: cutting and thrust force, chip thickness and
chip ratio, shear angle, chip temperature, and the classical orthogonal-cutting theory for the same
rake angle, friction coefficient and flow stress.

  /usr/bin/python3 decks/cutting/cutting_analysis.py OUTPUT_DIR [--deck-vars 'dx=0.05mm ...']
      [--steady-from 1.0] [--plots DIR] [--json FILE]
  /usr/bin/python3 decks/cutting/cutting_analysis.py --compare PNG OUTPUT_DIR:label ...
      (the cutting and thrust force of several runs against the tool travel, in one plot)

OUTPUT_DIR holds history.csv, particles_*.vtp and meshes_tool_*.vtp. The geometry is the deck's
default (the variables below); pass the overrides the run had with --deck-vars (lengths in mm,
angles in deg, speeds in m/s, as 'name=value' words), e.g. --deck-vars 'depth=0.3'.

Definitions (the steady window is the tool travel from --steady-from mm to the end):
  Fc, Ft     the force the workpiece exerts on the tool along x (cutting) and y (thrust), per unit
             width, mean and standard deviation over the window.
  t_c        chip thickness: the chip particles (the removed layer, plastic strain > 0.3) along the
             rake face between the height of the uncut surface and 1.5 t above it, their extent
             across the chip's own axis (principal axis of their positions) plus one particle
             spacing; median over the window's snapshots.
  r          chip thickness ratio t / t_c; r_v = V_chip / V from the chip particles' mean speed
             relative to the tool (mass conservation in steady plane flow).
  phi        shear angle from the ratio, tan phi = r cos(gamma) / (1 - r sin(gamma)); phi_zone from
             the primary shear zone itself: the principal axis of the particles ahead of the edge,
             between the cut line and the surface, weighted by their plastic strain rate above
             half the largest (at 0.05-0.1 mm it scatters by 10-40 deg between snapshots:
             the zone is a few particles wide; the angle from the ratio is the one to quote).
  Theory     k = sigma_y / sqrt(3) (von Mises, plane strain), beta = atan(mu):
             Merchant (1945):   phi = 45 deg + gamma / 2 - beta / 2
             Lee-Shaffer (1951): phi = 45 deg + gamma - beta
             r = sin(phi) / cos(phi - gamma), Fc = k t cos(beta - gamma) / (sin(phi) cos(phi + beta - gamma)),
             Ft = Fc tan(beta - gamma); the same formulas at the measured phi give the force the
             measured shear angle implies. The apparent rake-face friction from the measured forces is
             mu_app = (Ft + Fc tan(gamma)) / (Fc - Ft tan(gamma)).
  Heating    adiabatic: dT = beta_TQ sigma_y ep / (rho c_p); shear strain of the primary zone
             gamma_s = cos(gamma) / (sin(phi) cos(phi - gamma)), ep = gamma_s / sqrt(3).
"""
import argparse
import glob
import json
import math
import os
import sys

import numpy as np

DECK = {  # orthogonal-cutting.deck's defaults (mm, deg, m/s, SI)
    "dx": 0.1, "length": 4.0, "height": 1.2, "depth": 0.4, "parting_width": 0.2, "v_cut": 10.0,
    "t_ramp_us": 10.0, "rake": 10.0, "clearance": 7.0, "edge_radius": 0.05, "mu": 0.3, "sigma_y": 711e6,
    "rho0": 7700.0, "specific_heat": 486.0, "taylor_quinney": 0.9,
}


def read_history(path):
    with open(path) as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {n: data[:, i] for i, n in enumerate(names)}


def read_vtp(path):
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    o = r.GetOutput()
    d = {"points": vtk_to_numpy(o.GetPoints().GetData())[:, :2].copy()}
    pd = o.GetPointData()
    for i in range(pd.GetNumberOfArrays()):
        d[pd.GetArrayName(i)] = vtk_to_numpy(pd.GetArray(i)).copy()
    return d


def pvd_times(path):
    import xml.etree.ElementTree as ET
    return [(float(e.get("timestep")), os.path.join(os.path.dirname(path), e.get("file")))
            for e in ET.parse(path).getroot().iter("DataSet")]


def geometry(v):
    g, a = math.radians(v["rake"]), math.radians(v["clearance"])
    bx, by = math.sin(g) + math.cos(a), math.cos(g) + math.sin(a)
    half = (math.pi / 2 - g - a) / 2
    lift = v["edge_radius"] * (by / math.hypot(bx, by) / math.sin(half) - 1)
    y_cut = v["height"] - v["depth"]
    tip = np.array([v["length"] + 0.6 * v["dx"], y_cut - lift]) * 1e-3
    return g, tip, y_cut * 1e-3


def theory(phi, gamma, beta, k, t):
    r = math.sin(phi) / math.cos(phi - gamma)
    fc = k * t * math.cos(beta - gamma) / (math.sin(phi) * math.cos(phi + beta - gamma))
    return {"phi_deg": math.degrees(phi), "r": r, "t_c_mm": t / r * 1e3, "Fc_kN_per_m": fc / 1e3,
            "Ft_kN_per_m": fc * math.tan(beta - gamma) / 1e3,
            "ep_shear": math.cos(gamma) / (math.sin(phi) * math.cos(phi - gamma)) / math.sqrt(3)}


def principal_axis(p, w=None):
    w = np.ones(len(p)) if w is None else w
    c = (p * w[:, None]).sum(0) / w.sum()
    q = p - c
    cov = (q * w[:, None]).T @ q / w.sum()
    vals, vecs = np.linalg.eigh(cov)
    return c, vecs[:, 1], vecs[:, 0]


def measure(out, v, steady_from_mm):
    h = read_history(os.path.join(out, "history.csv"))
    gamma, tip0, y_cut = geometry(v)
    t = v["depth"] * 1e-3
    V = v["v_cut"]
    travel = -h["Bodies/tool/displacement_x"]
    win = travel >= steady_from_mm * 1e-3
    fc, ft = h["Bodies/tool/force_x"][win], h["Bodies/tool/force_y"][win]
    res = {"Fc_kN_per_m": fc.mean() / 1e3, "Fc_std": fc.std() / 1e3, "Ft_kN_per_m": ft.mean() / 1e3, "Ft_std": ft.std() / 1e3,
           "steps": int(h["step"][-1]), "particles_final": int(h["particles"][-1]),
           "particles_peak": int(h["particles"].max())}
    res["mu_apparent"] = (res["Ft_kN_per_m"] + res["Fc_kN_per_m"] * math.tan(gamma)) / (res["Fc_kN_per_m"] - res["Ft_kN_per_m"] * math.tan(gamma))
    hot = "mean:temperature:chip:plastic_strain>0.3"
    if hot in h:
        res["T_chip_K"] = float(np.mean(h[hot][win]))
        res["T_max_K"] = float(h["max:temperature:chip"][-1])

    snaps = pvd_times(os.path.join(out, "particles.pvd"))
    tools = dict(pvd_times(os.path.join(out, "meshes_tool.pvd")))
    n_rake = np.array([-math.cos(gamma), math.sin(gamma)])   # away from the rake face, into the chip
    d_rake = np.array([math.sin(gamma), math.cos(gamma)])    # up the rake face
    first = read_vtp(snaps[0][1])
    chip_group = int(first["group"][np.argmax(first["points"][:, 1])])
    height = v["height"] * 1e-3
    tcs, rvs, phis, eps = [], [], [], []
    for time, f in snaps:
        disp = np.interp(time, h["time"], h["Bodies/tool/displacement_x"])
        if -disp < steady_from_mm * 1e-3:
            continue
        p = read_vtp(f)
        x = p["points"]
        tip = tip0 + np.array([disp, 0.0])
        rel = x - tip
        s, dn = rel @ d_rake, rel @ n_rake
        spacing = np.sqrt(p["mass"] / p["density"])
        s_surf = (height - tip[1]) / math.cos(gamma)
        chip = (p["group"] == chip_group) & (p["plastic_strain"] > 0.3)
        band = chip & (s > s_surf) & (s < s_surf + 1.5 * t / math.cos(gamma)) & (dn > 0)
        if band.sum() >= 4:
            _, axis, across = principal_axis(x[band])
            w = x[band] @ across
            tcs.append(w.max() - w.min() + np.median(spacing[band]))
            vel = p["velocity"][band, :2] - np.array([-V, 0.0])
            rvs.append(np.linalg.norm(vel.mean(0)) / V)
            eps.append(np.median(p["plastic_strain"][band]))
        # primary shear zone: ahead of the edge, between the cut line and the uncut surface
        rate = p.get("plastic_strain_rate")
        if rate is not None:
            zone = (x[:, 1] > y_cut) & (x[:, 1] < height) & (x[:, 0] < tip[0]) & (x[:, 0] > tip[0] - 3 * t) & (p["group"] == chip_group)
            if zone.sum() >= 4 and rate[zone].max() > 0:
                hi = zone & (rate > 0.5 * rate[zone].max())
                if hi.sum() >= 3:
                    _, axis, _ = principal_axis(x[hi], rate[hi])
                    if axis[1] < 0:
                        axis = -axis
                    phis.append(math.degrees(math.atan2(axis[1], -axis[0])))
    if tcs:
        res["t_c_mm"] = float(np.median(tcs)) * 1e3
        res["t_c_spread_mm"] = float(np.std(tcs)) * 1e3
        res["r"] = t / (res["t_c_mm"] * 1e-3)
        res["r_velocity"] = float(np.median(rvs))
        r = res["r"]
        res["phi_from_r_deg"] = math.degrees(math.atan(r * math.cos(gamma) / (1 - r * math.sin(gamma))))
        res["ep_chip"] = float(np.median(eps))
    if phis:
        res["phi_zone_deg"] = float(np.median(phis))
        res["phi_zone_spread_deg"] = float(np.std(phis))
    res["snapshots"] = len(tcs)
    return h, res


def theories(v, res):
    gamma, _, _ = geometry(v)
    beta = math.atan(v["mu"])
    k = v["sigma_y"] / math.sqrt(3)
    t = v["depth"] * 1e-3
    out = {"Merchant": theory(math.radians(45) + gamma / 2 - beta / 2, gamma, beta, k, t),
           "Lee-Shaffer": theory(math.radians(45) + gamma - beta, gamma, beta, k, t)}
    if "phi_from_r_deg" in res:
        out["measured phi"] = theory(math.radians(res["phi_from_r_deg"]), gamma, beta, k, t)
        # the same with the friction the forces show
        out["measured phi, mu_app"] = theory(math.radians(res["phi_from_r_deg"]), gamma, math.atan(res["mu_apparent"]), k, t)
    dT = v["taylor_quinney"] * v["sigma_y"] / (v["rho0"] * v["specific_heat"])
    for name, th in out.items():
        th["dT_K"] = dT * th["ep_shear"]
    return out


def plots(h, v, out, plot_dir, label):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    os.makedirs(plot_dir, exist_ok=True)
    fig, ax = plt.subplots(figsize=(7, 3.6))
    travel = -h["Bodies/tool/displacement_x"] * 1e3
    ax.plot(travel, h["Bodies/tool/force_x"] / 1e3, label="cutting force $F_c$")
    ax.plot(travel, h["Bodies/tool/force_y"] / 1e3, label="thrust force $F_t$")
    ax.set_xlabel("tool travel [mm]")
    ax.set_ylabel("force per unit width [kN/m]")
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title(label)
    fig.tight_layout()
    fig.savefig(os.path.join(plot_dir, "forces.png"), dpi=130)


def compare(png, runs):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(2, 1, figsize=(7.5, 5.6), sharex=True)
    for run in runs:
        out, label = run.split(":", 1)
        h = read_history(os.path.join(out, "history.csv"))
        travel = -h["Bodies/tool/displacement_x"] * 1e3
        a.plot(travel, h["Bodies/tool/force_x"] / 1e3, lw=1, label=label)
        b.plot(travel, h["Bodies/tool/force_y"] / 1e3, lw=1, label=label)
    a.set_ylabel("cutting force $F_c$ [kN/m]")
    b.set_ylabel("thrust force $F_t$ [kN/m]")
    b.set_xlabel("tool travel [mm]")
    for ax in (a, b):
        ax.grid(alpha=0.3)
    a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=130)
    print(png)


def main():
    if len(sys.argv) > 2 and sys.argv[1] == "--compare":
        compare(sys.argv[2], sys.argv[3:])
        return
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--deck-vars", default="")
    ap.add_argument("--steady-from", type=float, default=1.0, help="tool travel (mm) where the steady window starts")
    ap.add_argument("--plots")
    ap.add_argument("--json")
    a = ap.parse_args()
    v = dict(DECK)
    for word in a.deck_vars.split():
        key, value = word.split("=")
        v[key] = float(value.rstrip("mdegs/"))
    h, res = measure(a.out, v, a.steady_from)
    th = theories(v, res)
    print(f"{a.out}: window travel >= {a.steady_from} mm, {res['snapshots']} snapshots")
    for key, val in res.items():
        print(f"  {key:22s} {val:.4g}" if isinstance(val, float) else f"  {key:22s} {val}")
    print("  theory (k = sigma_y / sqrt(3), beta = atan(mu)):")
    for name, t in th.items():
        print(f"    {name:22s} phi {t['phi_deg']:5.1f} deg  r {t['r']:.3f}  t_c {t['t_c_mm']:.3f} mm  Fc {t['Fc_kN_per_m']:6.1f}  "
              f"Ft {t['Ft_kN_per_m']:6.1f} kN/m  ep {t['ep_shear']:.2f}  dT {t['dT_K']:.0f} K")
    for name in ("Merchant", "Lee-Shaffer"):
        t = th[name]
        dev = {q: (res[q] / t[q] - 1) * 100 for q in ("Fc_kN_per_m", "r") if q in res}
        if "phi_from_r_deg" in res:
            dev["phi"] = (res["phi_from_r_deg"] / t["phi_deg"] - 1) * 100
        print(f"  deviation from {name}: " + ", ".join(f"{q} {d:+.1f} %" for q, d in dev.items()))
    if a.plots:
        plots(h, v, a.out, a.plots, os.path.basename(os.path.normpath(a.out)))
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"measured": res, "theory": th, "deck": v}, f, indent=1)


if __name__ == "__main__":
    main()
