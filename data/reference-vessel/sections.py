#!/usr/bin/env python3
"""Sectional (strip) table of the reference vessel's heave radiation and wave-excitation loads, Capytaine 3.0.0.

    python3 -m venv /tmp/capy/venv && /tmp/capy/venv/bin/pip install capytaine==3.0.0 netCDF4
    cd data/reference-vessel && nice /tmp/capy/venv/bin/python sections.py        # writes sections.csv

Options: --omegas 0.3,0.6 (a subset, for a quick look; default: generate.OMEGAS, all 41 database frequencies),
--out FILE (default sections.csv).

The mesh and the body are those of generate.py (its functions are imported, not copied). Per frequency one fresh
solver solves heave and pitch radiation and diffraction at headings 0 and 180 deg (keep_details=True, so the
per-panel pressure is kept), and the hull-panel pressures are integrated over strips along x: one strip per
column of hull panels (generate.N_X = 90 columns between the transom and the stem). The end caps (flat, normal
+-x) have n_z = 0: they carry no vertical force and belong to no strip (their heave contribution is printed).

Per strip s of length dx_s (Capytaine's own integration: one value per panel, F = -sum p n_z dS, n outward):
  heave radiation   F_s = -sum_{panels in s} p_rad n_z dS, split as Capytaine splits the global force:
                    a33 = Re(F_s) / (omega^2 dx_s), b33 = Im(F_s) / (omega dx_s)
                    (real quantities, independent of the time convention)
  excitation        f3 = conj(-sum (p_FK + p_diffraction) n_z dS) / dx_s, per metre of wave amplitude,
                    p_FK = capytaine.bem.airy_waves.airy_waves_pressure at the panel centres (as Capytaine's
                    froude_krylov_force); conj: Capytaine's e^{-i w t} -> the project's e^{+i w t}; phase
                    relative to the incident crest at x = y = 0 (Capytaine's incident wave is e^{i k x cos beta}).
The pitch radiation is solved only for the checks (strip moments of a33/b33 against A35, A55, B35, B55).

Checks printed per frequency: the strip sums against Capytaine's global forces of the same solve and against the
committed database mc_like.json (A33, B33, X3 in the project convention), and the strip moments
-sum x_mid a33 dx, sum x_mid^2 a33 dx, -sum x_mid f3 dx against A35, A55 and X5.
"""
import argparse
import datetime
import gc
import json
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import capytaine as cpt  # noqa: E402
from capytaine.bem.airy_waves import airy_waves_pressure, froude_krylov_force  # noqa: E402

import generate  # noqa: E402
import hull  # noqa: E402

RHO, G = hull.RHO, hull.G
HEADINGS_DEG = [0.0, 180.0]


def build_body():
    """The body of generate.py (same mesh, lid and DOFs); mass properties are not needed for the loads."""
    mesh = cpt.ReflectionSymmetricMesh(half=generate.half_hull(), plane="xOz")
    lid = cpt.ReflectionSymmetricMesh(half=generate.half_lid(), plane="xOz")
    return cpt.FloatingBody(mesh=mesh, lid_mesh=lid,
                            dofs=cpt.rigid_body_dofs(only=generate.DOFS, rotation_center=(0, 0, 0)), name="mc_like")


def strip_map(body):
    """Strip index of every hull panel (-1 for the end caps) and the strip edges."""
    edges = np.linspace(hull.X_AFT, hull.X_FWD, generate.N_X + 1)  # the column edges of generate.half_hull
    c = body.mesh.faces_centers
    n = body.mesh.faces_normals
    cap = np.abs(n[:, 0]) > 0.999
    idx = np.searchsorted(edges, c[:, 0]) - 1
    idx[cap] = -1
    shell = ~cap
    if np.any(idx[shell] < 0) or np.any(idx[shell] >= generate.N_X):
        raise RuntimeError("a shell panel lies outside the strip edges")
    # each shell panel must lie inside its column: all its vertices on the two edges of the strip
    v = body.mesh.vertices[body.mesh.faces]  # (nfaces, 4, 3)
    lo, hi = edges[np.maximum(idx, 0)], edges[np.maximum(idx, 0) + 1]
    tol = 1e-9 * hull.L
    inside = np.all((v[:, :, 0] >= lo[:, None] - tol) & (v[:, :, 0] <= hi[:, None] + tol), axis=1)
    if not np.all(inside[shell]):
        raise RuntimeError("a shell panel spans more than one column")
    counts = np.bincount(idx[shell], minlength=generate.N_X)
    return idx, edges, cap, counts


def strip_sum(values, idx):
    """Sum of per-panel values into the strips (end caps, idx = -1, excluded)."""
    m = idx >= 0
    return np.bincount(idx[m], weights=values[m].real, minlength=generate.N_X) + \
        1j * np.bincount(idx[m], weights=values[m].imag, minlength=generate.N_X)


def load_database():
    with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "mc_like.json")) as fh:
        return json.load(fh)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--omegas", help="comma-separated subset of frequencies, rad/s (default: all of generate.OMEGAS)")
    ap.add_argument("--out", default="sections.csv")
    args = ap.parse_args(argv)
    omegas = generate.OMEGAS if args.omegas is None else np.array(sorted(float(w) for w in args.omegas.split(",")))

    t0 = time.time()
    body = build_body()
    idx, edges, cap, counts = strip_map(body)
    dx = np.diff(edges)
    xmid = 0.5 * (edges[:-1] + edges[1:])
    nz, area = body.mesh.faces_normals[:, 2], body.mesh.faces_areas
    ndS = -nz * area  # Capytaine's heave "normal dof amplitude" times area: F3 = sum p (-n_z) dS
    xc, zc, nx = body.mesh.faces_centers[:, 0], body.mesh.faces_centers[:, 2], body.mesh.faces_normals[:, 0]
    print(f"hull panels {body.mesh.nb_faces} (shell {int((~cap).sum())}, end caps {int(cap.sum())}), "
          f"lid {body.lid_mesh.nb_faces}; {generate.N_X} strips, panels per strip {counts.min()}..{counts.max()}, "
          f"dx {dx.min():.4f}..{dx.max():.4f} m; end caps: max |n_z| = {np.abs(nz[cap]).max():.3e}", flush=True)
    db = load_database()
    db_om = np.array(db["omega"])

    rows = []      # (omega, heading_deg, strip, a33, b33, f3)
    checks = []
    for omega in omegas:
        t = time.time()
        solver = cpt.BEMSolver()  # fresh solver per frequency: its matrix cache goes with it
        pbs = [cpt.RadiationProblem(body=body, radiating_dof=d, omega=omega, rho=RHO, g=G) for d in ("Heave", "Pitch")]
        pbs += [cpt.DiffractionProblem(body=body, wave_direction=np.radians(h), omega=omega, rho=RHO, g=G)
                for h in HEADINGS_DEG]
        res = solver.solve_all(pbs, keep_details=True, progress_bar=False)
        rad_h, rad_p, difs = res[0], res[1], res[2:]
        hm = body.hull_mask

        # --- heave radiation -----------------------------------------------------------------------------------
        p = np.asarray(rad_h.pressure)[hm]
        Fp = p * ndS                                  # per-panel heave force per unit heave motion (Capytaine)
        Fs = strip_sum(Fp, idx)
        w2 = rad_h.encounter_omega ** 2
        a33 = Fs.real / w2 / dx
        b33 = Fs.imag / rad_h.encounter_omega / dx
        A33c, B33c = rad_h.added_mass["Heave"], rad_h.radiation_damping["Heave"]
        A53c, B53c = rad_h.added_mass["Pitch"], rad_h.radiation_damping["Pitch"]
        A35c, B35c = rad_p.added_mass["Heave"], rad_p.radiation_damping["Heave"]
        A55c, B55c = rad_p.added_mass["Pitch"], rad_p.radiation_damping["Pitch"]
        cap_rad = abs(np.sum(Fp[cap])) / abs(np.sum(Fp))
        k = int(np.argmin(np.abs(db_om - omega)))
        have_db = abs(db_om[k] - omega) < 1e-9
        c = dict(omega=omega, A33s=np.sum(a33 * dx), B33s=np.sum(b33 * dx), A33c=A33c, B33c=B33c,
                 A35s=-np.sum(xmid * a33 * dx), A55s=np.sum(xmid ** 2 * a33 * dx),
                 B35s=-np.sum(xmid * b33 * dx), B55s=np.sum(xmid ** 2 * b33 * dx),
                 A35c=A35c, A53c=A53c, A55c=A55c, B35c=B35c, B53c=B53c, B55c=B55c,
                 # the heave-radiation pitch moment split panel by panel: -x (vertical force) + the n_x z part
                 A53_xnz=float(np.real(np.sum(-xc * Fp))) / w2,
                 A53_znx=float(np.real(np.sum(p * (-nx * zc) * area))) / w2,
                 cap_rad=cap_rad, have_db=have_db)
        if have_db:
            c.update(A33db=db["added_mass"][k][1][1], B33db=db["damping"][k][1][1],
                     A35db=db["added_mass"][k][1][2], A55db=db["added_mass"][k][2][2])

        # --- diffraction + Froude-Krylov -----------------------------------------------------------------------
        f3 = []
        for h, r in zip(HEADINGS_DEG, difs):
            pb = r.problem
            p_fk = airy_waves_pressure(body.mesh.faces_centers, pb)
            p_d = np.asarray(r.pressure)[hm]
            Xp = (p_fk + p_d) * ndS
            X3c = r.forces["Heave"] + froude_krylov_force(pb)["Heave"]       # Capytaine's global (e^{-iwt})
            X5c = r.forces["Pitch"] + froude_krylov_force(pb)["Pitch"]
            fs = np.conj(strip_sum(Xp, idx)) / dx                              # project convention e^{+iwt}
            f3.append(fs)
            e = dict(X3s=np.sum(fs * dx), X5s=-np.sum(xmid * fs * dx), X3c=np.conj(X3c), X5c=np.conj(X5c),
                     X5_xnz=np.conj(np.sum(-xc * Xp)), X5_znx=np.conj(np.sum((p_fk + p_d) * (-nx * zc) * area)),
                     cap=abs(np.sum(Xp[cap])) / abs(np.sum(Xp)))
            if have_db:
                j = HEADINGS_DEG.index(h)
                e.update(X3db=complex(db["excitation"]["re"][j][k][1], db["excitation"]["im"][j][k][1]),
                         X5db=complex(db["excitation"]["re"][j][k][2], db["excitation"]["im"][j][k][2]))
            c[f"exc{int(h)}"] = e
        checks.append(c)
        for hi, h in enumerate(HEADINGS_DEG):
            for s in range(generate.N_X):
                rows.append((omega, h, s, a33[s], b33[s], f3[hi][s]))
        del solver, res, rad_h, rad_p, difs, pbs
        gc.collect()
        e0, e1 = c["exc0"], c["exc180"]
        rel = lambda a, b: abs(a - b) / abs(b)  # noqa: E731
        msg = (f"omega {omega:.3f}: {time.time() - t:5.1f} s | A33 strips/Capytaine-1 {c['A33s'] / A33c - 1:+.1e} "
               f"B33 {c['B33s'] / B33c - 1:+.1e} | X3 strips vs Capytaine {rel(e0['X3s'], e0['X3c']):.1e} "
               f"{rel(e1['X3s'], e1['X3c']):.1e}")
        if have_db:
            msg += (f" | vs mc_like.json: A33 {c['A33s'] / c['A33db'] - 1:+.1e} B33 {c['B33s'] / c['B33db'] - 1:+.1e} "
                    f"X3(0) {rel(e0['X3s'], e0['X3db']):.1e} X3(180) {rel(e1['X3s'], e1['X3db']):.1e}")
        print(msg, flush=True)
    run_time = time.time() - t0
    print(f"total run time {run_time:.1f} s ({len(omegas)} frequencies)", flush=True)

    report(checks)
    write_csv(args.out, rows, edges, omegas, run_time, body, checks)


def report(checks):
    print("\nStrip moments of the heave radiation vs the pitch radiation (kg m, kg m^2; x_mid = strip centre)")
    print(" omega   A33 strips     A33 Capyt.    | -int x a33     A35 (pitch rad)  A53 (heave rad) "
          "[-x n_z part  z n_x part] | int x^2 a33    A55 (pitch rad)  ratio-1")
    for c in checks:
        print(f"{c['omega']:6.3f} {c['A33s']:13.6e} {c['A33c']:13.6e} | {c['A35s']:13.6e} {c['A35c']:13.6e} "
              f"{c['A53c']:13.6e} [{c['A53_xnz']:13.6e} {c['A53_znx']:12.4e}] | {c['A55s']:13.6e} {c['A55c']:13.6e} "
              f"{c['A55s'] / c['A55c'] - 1:+.4f}  (A35 {c['A35s'] / c['A35c'] - 1:+.4f})")
    print("\n omega   B33 strips     B33 Capyt.    | -int x b33     B35            | int x^2 b33    B55")
    for c in checks:
        print(f"{c['omega']:6.3f} {c['B33s']:13.6e} {c['B33c']:13.6e} | {c['B35s']:13.6e} {c['B35c']:13.6e} | "
              f"{c['B55s']:13.6e} {c['B55c']:13.6e}")
    for h in HEADINGS_DEG:
        key = f"exc{int(h)}"
        print(f"\nExcitation, heading {h:.0f} deg (project convention e^{{+iwt}}, N/m and N m/m)")
        print(" omega   sum f3 dx                       |rel diff| vs Capytaine, vs mc_like.json | "
              "-int x f3 dx                    X5 (Capytaine)                 |ratio|-1  dphase deg | X5 = -x n_z part + z n_x part")
        for c in checks:
            e = c[key]
            dbrel = f"{abs(e['X3s'] - e['X3db']) / abs(e['X3db']):.1e}" if c["have_db"] else "   -   "
            print(f"{c['omega']:6.3f} {e['X3s'].real:+.6e}{e['X3s'].imag:+.6e}i {abs(e['X3s'] - e['X3c']) / abs(e['X3c']):.1e} "
                  f"{dbrel} | {e['X5s'].real:+.6e}{e['X5s'].imag:+.6e}i {e['X5c'].real:+.6e}{e['X5c'].imag:+.6e}i "
                  f"{abs(e['X5s']) / abs(e['X5c']) - 1:+.4f} {np.degrees(np.angle(e['X5s'] / e['X5c'])):+7.2f} | "
                  f"{e['X5_xnz'].real:+.4e}{e['X5_xnz'].imag:+.4e}i {e['X5_znx'].real:+.4e}{e['X5_znx'].imag:+.4e}i")
    caps = max(max(c["cap_rad"], c["exc0"]["cap"], c["exc180"]["cap"]) for c in checks)
    print(f"\nend caps: largest |heave force on the caps| / |total| = {caps:.1e}")


def write_csv(path, rows, edges, omegas, run_time, body, checks):
    def g(v):
        return f"{v:.10g}"

    worst = max(max(abs(c['A33s'] / c['A33c'] - 1), abs(c['B33s'] / c['B33c'] - 1)) for c in checks)
    worst_x = max(abs(c[k]['X3s'] - c[k]['X3c']) / abs(c[k]['X3c']) for c in checks for k in ("exc0", "exc180"))
    with open(path, "w") as fh:
        fh.write("# shipcargo reference vessel (data/reference-vessel, sections.py): sectional heave radiation and "
                 "wave-excitation loads, strip integrals of Capytaine panel pressures\n")
        fh.write(f"# Capytaine {cpt.__version__}, infinite depth, rho = {RHO} kg/m3, g = {G} m/s2; mesh of generate.py "
                 f"({body.mesh.nb_faces} hull panels, lid at z = {generate.LID_Z} m with {body.lid_mesh.nb_faces} panels); "
                 f"written {datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')}, "
                 f"run time {run_time:.0f} s, {len(omegas)} frequencies\n")
        fh.write("# axes: x in database axes (origin midships at the waterline, bow at +x), z up; one strip per column "
                 f"of hull panels ({generate.N_X} strips, transom x = {hull.X_AFT} to stem x = {hull.X_FWD}); "
                 "end caps (n_z = 0) carry no vertical force\n")
        fh.write("# per metre of hull = strip integral / (x_to_m - x_from_m); vertical force = -int p n_z dS, n outward "
                 "(Capytaine); heading_deg = direction the waves travel (180 = head seas)\n")
        fh.write("# a33_kg_per_m, b33_n_s_per_m2: heave radiation added mass and damping per metre, the strip's vertical "
                 "force per unit heave split as Capytaine splits its global A33, B33 (a33 = Re F / omega^2, "
                 "b33 = Im F / omega); independent of heading (repeated)\n")
        fh.write("# f3_re_n_per_m2, f3_im_n_per_m2: vertical wave force (Froude-Krylov + diffraction) per metre of hull "
                 "per metre of wave amplitude, phase relative to the incident crest at x = y = 0\n")
        fh.write(f"# checks: sum over strips = Capytaine global A33/B33 within {worst:.0e} relative, X3 within "
                 f"{worst_x:.0e} (see README.md)\n")
        fh.write("# convention: exp(+iwt)\n")
        fh.write("omega_rad_s,x_from_m,x_to_m,heading_deg,a33_kg_per_m,b33_n_s_per_m2,f3_re_n_per_m2,f3_im_n_per_m2\n")
        for omega, h, s, a, b, f in rows:
            fh.write(",".join([g(omega), g(edges[s]), g(edges[s + 1]), g(h), g(a), g(b), g(f.real), g(f.imag)]) + "\n")
    print(f"wrote {path}: {len(rows)} rows", flush=True)


if __name__ == "__main__":
    sys.exit(main())
