#!/usr/bin/env python3
"""Write stations.csv for the reference vessel (numpy only).

Columns (SI):  x_m, breadth_m, draught_m, lightship_kg_per_m, deadweight_kg_per_m, ei_n_m2, ga_n
  x              station position, forward positive, midships origin (same axes as the panel mesh)
  breadth        waterplane breadth b(x) (wall-sided sections, hull.py)
  draught        local draught d(x) = depth of the flat bottom below the waterline
  lightship      assumed lightship mass per metre (shape below), total = rho V - deadweight
  deadweight     deadweight (cargo, ballast, fuel) per metre, taken proportional to the section area b d
  EI, GA         assumed bending and shear stiffness distributions scaled from the thesis' midship values

Assumed shapes (the thesis gives only I_mid, A_mid and figure E.23, not the curves):
  strength shape s(x) = 1 over the central half of the length, linear down to S_END at both ends;
  EI = E I_mid s(x), GA = G * (SHEAR_AREA_FRACTION * A_mid) * s(x), G = E / (2 (1 + nu)).
  lightship shape w(x) = trapezoid (1 over |x| <= 0.3 L, linear to 0.8 at the transom, 0.5 at the stem)
  times (1 + t x / (L/2)), with t solved so that the lightship LCG equals the LCB; the deadweight is
  proportional to the section area, so its LCG is the LCB too: the loaded vessel floats at even keel and the
  station masses integrate (trapezoid over the stations) to rho V exactly.
"""
import numpy as np

import hull

N_STATIONS = 41
DEADWEIGHT = 20675e3            # kg, thesis Table 1.1
I_MID, A_MID = 103.8, 4.78      # m^4, m^2 (thesis Table E.7)
E, NU = 205e9, 0.3
S_END = 0.25
SHEAR_AREA_FRACTION = 0.25      # vertical shear area (side shells + longitudinal bulkheads) / A_mid


def table():
    x = np.linspace(hull.X_AFT, hull.X_FWD, N_STATIONS)
    b, d = hull.breadth(x), hull.draught(x)
    S = b * d
    V = np.trapezoid(S, x)           # station-consistent volume
    displacement = hull.RHO * V
    lcb = np.trapezoid(S * x, x) / V
    half = hull.L / 2
    # strength shape
    ax = np.abs(x) / half
    s = np.where(ax <= 0.5, 1.0, 1.0 - (1.0 - S_END) * (ax - 0.5) / 0.5)
    # lightship shape
    w0 = np.where(np.abs(x) <= 0.3 * hull.L, 1.0,
                  np.where(x < 0, 1.0 - 0.2 * (-x - 0.3 * hull.L) / (0.2 * hull.L),
                           1.0 - 0.5 * (x - 0.3 * hull.L) / (0.2 * hull.L)))
    # (1 + t x / half): solve int w0 (1 + t x/h) (x - lcb) dx = 0 for t
    t = -np.trapezoid(w0 * (x - lcb), x) / np.trapezoid(w0 * x / half * (x - lcb), x)
    w = w0 * (1 + t * x / half)
    lightship_total = displacement - DEADWEIGHT
    ls = lightship_total * w / np.trapezoid(w, x)
    dw = DEADWEIGHT * S / V
    G = E / (2 * (1 + NU))
    return dict(x=x, breadth=b, draught=d, lightship_mass_per_m=ls, deadweight_mass_per_m=dw,
                ei=E * I_MID * s, ga=G * SHEAR_AREA_FRACTION * A_MID * s,
                displacement=displacement, lcb=lcb, lightship_total=lightship_total, t=t)


def main():
    tab = table()
    cols = ["x", "breadth", "draught", "lightship_mass_per_m", "deadweight_mass_per_m", "ei", "ga"]
    with open("stations.csv", "w") as fh:
        fh.write("# shipcargo station table, MC-class-like reference vessel (data/reference-vessel, stations.py)\n")
        fh.write(f"# rho = {hull.RHO} kg/m3; station displacement {tab['displacement']:.1f} kg; LCB {tab['lcb']:.4f} m\n")
        fh.write("x_m,breadth_m,draught_m,lightship_kg_per_m,deadweight_kg_per_m,ei_n_m2,ga_n\n")
        for i in range(len(tab["x"])):
            fh.write(",".join(f"{tab[c][i]:.6g}" if c != "x" else f"{tab[c][i]:.4f}" for c in cols) + "\n")
    m = tab["lightship_mass_per_m"] + tab["deadweight_mass_per_m"]
    x = tab["x"]
    print(f"displacement {tab['displacement']:.1f} kg, mass {np.trapezoid(m, x):.1f} kg, LCG {np.trapezoid(m * x, x) / np.trapezoid(m, x):.4f}"
          f" LCB {tab['lcb']:.4f}, lightship {tab['lightship_total']:.1f} kg, t = {tab['t']:.4f}, min ls {tab['lightship_mass_per_m'].min():.1f}")


if __name__ == "__main__":
    main()
