#!/usr/bin/env python3
"""Regenerate the reference-vessel hydrodynamic database with Capytaine 3.0.0.

    python3 -m venv /tmp/capy/venv && /tmp/capy/venv/bin/pip install capytaine==3.0.0 netCDF4
    cd data/reference-vessel && nice /tmp/capy/venv/bin/python generate.py

Writes (all in this folder):
  mc_like.1 / .3 / .hst   WAMIT-format numeric output, WAMIT's own definitions (see README.md)
  mc_like.gdf             the panel mesh (half hull, ISY = 1), WAMIT GDF format, ULEN = 1
  mc_like.nc              Capytaine dataset (complex values split into a 'complex' dimension as Capytaine does,
                          Capytaine's e^{-i w t} convention untouched)
  mc_like.json            dimensional arrays from the same solve in the PROJECT convention (e^{+i w t}),
                          for Rust tests that must not need a NetCDF reader
  stations.csv is written by stations.py (no Capytaine needed).
"""
import json
import time
import sys

import numpy as np
import capytaine as cpt
from capytaine.io.xarray import separate_complex_values

import hull

PREFIX = "mc_like"
RHO, G = hull.RHO, hull.G
KG = 9.5                        # assumed vertical centre of gravity above the keel (loaded, deck cargo), m
Z_G = KG - hull.T               # z of the centre of gravity, waterline = 0
LID_Z = -0.5                    # interior lid against irregular frequencies (see README)
N_X, N_BOTTOM, N_SIDE = 90, 8, 5  # panels along the length, over the half bottom, up the side
DOFS = ["Surge", "Heave", "Pitch"]
WAMIT_INDEX = {"Surge": 1, "Sway": 2, "Heave": 3, "Roll": 4, "Pitch": 5, "Yaw": 6}
HEADINGS = [0.0, np.pi]         # following and head seas (direction the waves travel, bow at +x)
OMEGAS = np.unique(np.round(np.concatenate([np.arange(0.10, 2.0001, 0.05), [0.12, 1.12]]), 6))


def section_points(x):
    """Half section from the keel centreline to the waterline at y = +b/2 (y to port)."""
    b, d = float(hull.breadth(x)), float(hull.draught(x))
    pts = [(x, b / 2 * i / N_BOTTOM, -d) for i in range(N_BOTTOM + 1)]
    pts += [(x, b / 2, -d + d * j / N_SIDE) for j in range(1, N_SIDE + 1)]
    return pts


def end_cap(x):
    b, d = float(hull.breadth(x)), float(hull.draught(x))
    verts = [(x, b / 2 * i / N_BOTTOM, -d + d * j / N_SIDE) for j in range(N_SIDE + 1) for i in range(N_BOTTOM + 1)]
    faces = []
    for j in range(N_SIDE):
        for i in range(N_BOTTOM):
            a = j * (N_BOTTOM + 1) + i
            faces.append([a, a + 1, a + N_BOTTOM + 2, a + N_BOTTOM + 1])
    return np.array(verts), np.array(faces)


def orient(verts, faces, outward):
    """Flip every face whose normal does not point along `outward(center)`."""
    out = []
    for f in faces:
        p = verts[f]
        n = np.cross(p[2] - p[0], p[3] - p[1])
        c = p.mean(axis=0)
        out.append(f if np.dot(n, outward(c)) > 0 else f[::-1])
    return np.array(out)


def half_hull():
    xs = np.linspace(hull.X_AFT, hull.X_FWD, N_X + 1)
    rows = [section_points(x) for x in xs]
    npt = len(rows[0])
    verts = np.array([p for r in rows for p in r])
    faces = []
    for i in range(N_X):
        for j in range(npt - 1):
            a, c = i * npt + j, (i + 1) * npt + j
            faces.append([a, c, c + 1, a + 1])
    faces = np.array(faces)

    def outward_shell(c):
        # bottom panels point down, side panels point to +y (the half hull is y >= 0)
        return np.array([0.0, 0.0, -1.0]) if c[1] < 0.999 * float(hull.breadth(c[0])) / 2 else np.array([0.0, 1.0, 0.0])

    faces = orient(verts, faces, outward_shell)
    allv, allf = [verts], [faces]
    off = len(verts)
    for x, sign in ((hull.X_AFT, -1.0), (hull.X_FWD, 1.0)):
        v, f = end_cap(x)
        f = orient(v, f, lambda c, s=sign: np.array([s, 0.0, 0.0]))
        allv.append(v)
        allf.append(f + off)
        off += len(v)
    return cpt.Mesh(np.vstack(allv), np.vstack(allf), name="mc_like_half")


def half_lid():
    xs = np.linspace(hull.X_AFT, hull.X_FWD, N_X + 1)
    verts = np.array([(x, float(hull.breadth(x)) / 2 * i / N_BOTTOM, LID_Z) for x in xs for i in range(N_BOTTOM + 1)])
    faces = []
    for i in range(N_X):
        for j in range(N_BOTTOM):
            a, c = i * (N_BOTTOM + 1) + j, (i + 1) * (N_BOTTOM + 1) + j
            faces.append([a, a + 1, c + 1, c])
    return cpt.Mesh(verts, np.array(faces), name="mc_like_lid_half")


def write_gdf(path, mesh_half):
    v = mesh_half.vertices
    with open(path, "w") as fh:
        fh.write("MC-class-like reference hull, half (y >= 0), x forward, z up, waterline z = 0 (shipcargo)\n")
        fh.write(f"{1.0:.1f} {G:.2f}  ULEN GRAV\n0 1  ISX ISY\n{mesh_half.nb_faces}  NPAN\n")
        for f in mesh_half.faces:
            for k in f:
                fh.write(f"{v[k, 0]:14.6f} {v[k, 1]:14.6f} {v[k, 2]:14.6f}\n")


def main():
    t0 = time.time()
    hmesh = half_hull()
    mesh = cpt.ReflectionSymmetricMesh(half=hmesh, plane="xOz")
    lid = cpt.ReflectionSymmetricMesh(half=half_lid(), plane="xOz")
    ref = hull.integrals()
    body0 = cpt.FloatingBody(mesh=mesh, lid_mesh=lid, dofs=cpt.rigid_body_dofs(only=DOFS, rotation_center=(0, 0, 0)),
                             name="mc_like")
    volume = float(body0.volume)
    cob = np.asarray(body0.center_of_buoyancy)
    mass = RHO * volume
    cog = np.array([cob[0], 0.0, Z_G])  # LCG = LCB: floats at even keel
    body = cpt.FloatingBody(mesh=mesh, lid_mesh=lid, dofs=cpt.rigid_body_dofs(only=DOFS, rotation_center=(0, 0, 0)),
                            center_of_mass=cog, mass=mass, name="mc_like")
    print(f"panels: hull {mesh.nb_faces}, lid {lid.nb_faces}; volume mesh {volume:.1f} m3 vs analytic {ref['volume']:.1f}; "
          f"COB {cob}", flush=True)
    hydrostatic = body.compute_hydrostatic_stiffness(rho=RHO, g=G)

    results = []
    for omega in OMEGAS:
        t = time.time()
        solver = cpt.BEMSolver()  # a fresh solver per frequency: its matrix cache is dropped with it
        problems = [cpt.RadiationProblem(body=body, radiating_dof=d, omega=omega, rho=RHO, g=G) for d in DOFS]
        problems += [cpt.DiffractionProblem(body=body, wave_direction=h, omega=omega, rho=RHO, g=G) for h in HEADINGS]
        results += solver.solve_all(problems, keep_details=False, progress_bar=False)
        del solver
        print(f"omega {omega:.3f} rad/s solved in {time.time() - t:.1f} s", flush=True)
    limits = []
    for omega in (0.0, np.inf):
        try:
            solver = cpt.BEMSolver()
            limits += solver.solve_all([cpt.RadiationProblem(body=body, radiating_dof=d, omega=omega, rho=RHO, g=G)
                                        for d in DOFS], keep_details=False, progress_bar=False)
            print(f"omega {omega} solved", flush=True)
        except Exception as exc:  # the limits are optional extras
            print(f"omega {omega} not solved: {exc}", flush=True)
    ds = cpt.assemble_dataset(results, hydrostatics=False)
    run_time = time.time() - t0
    print(f"total solve time {run_time:.1f} s", flush=True)

    # --- Capytaine NetCDF, untouched apart from the complex split -----------------------------------------------
    ds_nc = ds.copy()
    ds_nc["hydrostatic_stiffness"] = hydrostatic
    ds_nc.attrs.update(dict(rho=RHO, g=G, water_depth="infinite", hull_panels=int(mesh.nb_faces),
                            lid_panels=int(lid.nb_faces), lid_z=LID_Z, mass=mass,
                            center_of_mass=list(map(float, cog)), rotation_center=[0.0, 0.0, 0.0],
                            convention="Capytaine: complex amplitudes with e^{-i omega t}"))
    for k in list(ds_nc.attrs):
        if isinstance(ds_nc.attrs[k], (bool, dict)):
            ds_nc.attrs[k] = str(ds_nc.attrs[k])
    separate_complex_values(ds_nc).to_netcdf(f"{PREFIX}.nc")

    # --- arrays in WAMIT's index definition: A[i, j] = force i due to motion j -----------------------------------
    def mat(var, omega):
        da = ds[var].sel(omega=omega)
        return np.array([[float(da.sel(influenced_dof=di, radiating_dof=dj)) for dj in DOFS] for di in DOFS])

    def exc(var, omega, beta):
        da = ds[var].sel(omega=omega, wave_direction=beta)
        # Capytaine e^{-i w t} -> project/WAMIT e^{+i w t}: complex conjugate
        return np.array([np.conj(complex(da.sel(influenced_dof=d))) for d in DOFS])

    C = np.array([[float(hydrostatic.sel(influenced_dof=di, radiating_dof=dj)) for dj in DOFS] for di in DOFS])
    wi = [WAMIT_INDEX[d] for d in DOFS]

    def k_exp(i, j):  # WAMIT non-dimensionalisation exponents (ULEN = 1 makes them inert, kept for clarity)
        return 3 + (i > 3) + (j > 3)

    ulen = 1.0
    with open(f"{PREFIX}.1", "w") as fh:
        lim = {}
        if limits:
            dsl = cpt.assemble_dataset(limits, hydrostatics=False)
            for om, per in ((0.0, -1.0), (np.inf, 0.0)):
                if om in dsl.omega.values:
                    lim[per] = dsl["added_mass"].sel(omega=om)
        for per, da in lim.items():  # WAMIT: PER = -1 infinite period (omega = 0), PER = 0 zero period (omega = inf)
            for a, di in enumerate(DOFS):
                for b, dj in enumerate(DOFS):
                    v = float(da.sel(influenced_dof=di, radiating_dof=dj)) / (RHO * ulen ** k_exp(wi[a], wi[b]))
                    fh.write(f"{per:17.9E} {wi[a]:5d} {wi[b]:5d} {v:17.9E}\n")
        for omega in OMEGAS[::-1]:  # WAMIT lists periods; ascending period here
            A, Bm = mat("added_mass", omega), mat("radiation_damping", omega)
            per = 2 * np.pi / omega
            for a in range(3):
                for b in range(3):
                    s = RHO * ulen ** k_exp(wi[a], wi[b])
                    fh.write(f"{per:17.9E} {wi[a]:5d} {wi[b]:5d} {A[a, b] / s:17.9E} {Bm[a, b] / (s * omega):17.9E}\n")
    with open(f"{PREFIX}.3", "w") as fh:
        for omega in OMEGAS[::-1]:
            per = 2 * np.pi / omega
            for beta in HEADINGS:
                X = exc("excitation_force", omega, beta)
                for a in range(3):
                    s = RHO * G * ulen ** (2 + (wi[a] > 3))
                    x = X[a] / s
                    fh.write(f"{per:17.9E} {np.degrees(beta):10.4f} {wi[a]:5d} {abs(x):17.9E} "
                             f"{np.degrees(np.angle(x)):15.8f} {x.real:17.9E} {x.imag:17.9E}\n")
    with open(f"{PREFIX}.hst", "w") as fh:
        for a in range(3):
            for b in range(3):
                s = RHO * G * ulen ** (k_exp(wi[a], wi[b]) - 1)
                fh.write(f"{wi[a]:5d} {wi[b]:5d} {C[a, b] / s:17.9E}\n")
    write_gdf(f"{PREFIX}.gdf", hmesh)

    # --- plain JSON dump in the project convention --------------------------------------------------------------
    iyy_origin = mass_properties(mass, cog)
    M = np.zeros((3, 3))
    M[0, 0] = M[1, 1] = mass
    M[0, 2] = M[2, 0] = mass * cog[2]      # surge-pitch: pitch about the origin moves a raised CG aft-forward
    M[1, 2] = M[2, 1] = -mass * cog[0]     # heave at x due to pitch is -x theta
    M[2, 2] = iyy_origin
    dump = dict(
        description="MC-class-like reference vessel, Capytaine 3.0.0, project convention: q = Re(Q e^{+i w t}), "
                    "A[i][j] = force i due to motion j, heading = direction the waves travel (pi = head seas), "
                    "excitation per unit wave amplitude with the phase of the incident elevation at the origin",
        dofs=DOFS, rho=RHO, g=G, water_depth=None, reference_point=[0.0, 0.0, 0.0],
        hull_panels=int(mesh.nb_faces), lid_panels=int(lid.nb_faces), solve_time_s=run_time,
        mass=mass, center_of_gravity=list(map(float, cog)), mass_matrix=M.tolist(),
        volume_mesh=volume, volume_analytic=ref["volume"], center_of_buoyancy=list(map(float, cob)),
        omega=OMEGAS.tolist(), heading=HEADINGS,
        added_mass=[mat("added_mass", w).tolist() for w in OMEGAS],
        damping=[mat("radiation_damping", w).tolist() for w in OMEGAS],
        hydrostatic=C.tolist(),
    )
    for var, key in (("excitation_force", "excitation"), ("Froude_Krylov_force", "froude_krylov"),
                     ("diffraction_force", "diffraction")):
        arr = np.array([[exc(var, w, b) for w in OMEGAS] for b in HEADINGS])
        dump[key] = dict(re=arr.real.tolist(), im=arr.imag.tolist())
    with open(f"{PREFIX}.json", "w") as fh:
        json.dump(dump, fh, indent=1)
    print("hydrostatic C (1,3,5):\n", C, flush=True)
    print(f"hand: C33 {RHO * G * ref['waterplane_area']:.6e}  C35 {-RHO * G * ref['waterplane_first_moment']:.6e}  "
          f"C55 {RHO * G * (ref['waterplane_inertia_y'] + volume * (cob[2] - cog[2])):.6e}", flush=True)


def mass_properties(mass, cog):
    """Pitch inertia about the origin from the station mass distribution (stations.py) plus m z_G^2."""
    import stations
    tab = stations.table()
    x = tab["x"]
    m = tab["lightship_mass_per_m"] + tab["deadweight_mass_per_m"]
    scale = mass / np.trapezoid(m, x)
    return float(scale * np.trapezoid(m * x**2, x) + mass * cog[2] ** 2)


if __name__ == "__main__":
    sys.exit(main())
