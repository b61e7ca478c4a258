"""3-D solid model of a bore-clamped annular disk (scikit-fem, triquadratic hexahedra) beside
rotordyn's axisymmetric Mindlin ring elements: lowest frequencies per nodal diameter at rest
and solve times.

Run from the repository root with a venv that has scikit-fem (not a project dependency):
    python3 -m venv /work/venv-disk && /work/venv-disk/bin/pip install scikit-fem scipy
    /work/venv-disk/bin/python bench/disk/solid_disk.py
"""
import json
import subprocess
import sys
import time

import numpy as np
from scipy.sparse.linalg import eigsh
from skfem import Basis, BilinearForm, ElementHex2, ElementVector, MeshHex, asm
from skfem.helpers import dot
from skfem.models.elasticity import lame_parameters, linear_elasticity

E, NU, RHO = 200e9, 0.3, 7800.0

CASES = {
    # name: thickness profile [(r, h)], m (mid-plane symmetric)
    "uniform b/a=0.5, h/a=0.05": [(0.1, 0.01), (0.2, 0.01)],
    "hub-web-rim": [(0.05, 0.04), (0.07, 0.04), (0.09, 0.01), (0.18, 0.01), (0.2, 0.02)],
}


def thickness(profile, r):
    rs = np.array([p[0] for p in profile])
    hs = np.array([p[1] for p in profile])
    return np.interp(r, rs, hs)


def annulus_mesh(profile, nr, nt, nz):
    """Periodic structured hexahedral mesh of the disk: r × θ × ζ, z = ζ h(r)/2."""
    b, a = profile[0][0], profile[-1][0]
    # Radial stations: every profile point is a mesh radius, nr spread by length.
    rs = [b]
    for (r0, _), (r1, _) in zip(profile[:-1], profile[1:]):
        k = max(1, round(nr * (r1 - r0) / (a - b)))
        rs.extend(np.linspace(r0, r1, k + 1)[1:])
    rs = np.array(rs)
    # A tensor mesh in (r, θ, ζ) (scikit-fem's own hexahedron ordering), mapped to the disk;
    # the θ = 2π layer is then merged with θ = 0 by coordinates.
    ts = np.linspace(0, 2 * np.pi, nt + 1)
    zs = np.linspace(-1, 1, nz + 1)
    m = MeshHex.init_tensor(rs, ts, zs)
    r, t, z = m.p
    p = np.vstack([r * np.cos(t), r * np.sin(t), z * thickness(profile, r) / 2])
    key = np.round(p / (1e-9 * a), 0)
    _, first, inverse = np.unique(key, axis=1, return_index=True, return_inverse=True)
    return MeshHex(p[:, first], inverse.ravel()[m.t]), b


def nodal_diameters(basis, x, b, a):
    """Dominant circumferential harmonic of u_z on the rim's top-face vertices."""
    uz = x[basis.nodal_dofs[2]]
    pz = basis.mesh.p
    rim = np.where(np.isclose(np.hypot(pz[0], pz[1]), a) & (pz[2] > 1e-12))[0]
    th = np.arctan2(pz[1, rim], pz[0, rim])
    order = np.argsort(th)
    w = uz[rim][order]
    if np.abs(w).max() < 1e-8 * np.abs(x).max():
        # In-plane or torsion-like mode: use u_θ instead.
        ux, uy = x[basis.nodal_dofs[0]][rim], x[basis.nodal_dofs[1]][rim]
        w = (-np.sin(th) * ux + np.cos(th) * uy)[order]
    spec = np.abs(np.fft.rfft(w))
    return int(np.argmax(spec))


def solid(profile, nr=8, nt=48, nz=2, k=24):
    t0 = time.perf_counter()
    mesh, b = annulus_mesh(profile, nr, nt, nz)
    a = profile[-1][0]
    basis = Basis(mesh, ElementVector(ElementHex2()), intorder=4)
    lam, mu = lame_parameters(E, NU)
    K = asm(linear_elasticity(lam, mu), basis)

    @BilinearForm
    def mass(u, v, w):
        return RHO * dot(u, v)

    M = asm(mass, basis)
    # Facet midpoints of the bore lie on chords, inside r = b by b(1 − cos(π/nt)).
    bore = mesh.facets_satisfying(lambda x: np.abs(np.hypot(x[0], x[1]) - b) < 0.02 * b)
    D = basis.get_dofs(bore).all()
    t1 = time.perf_counter()
    I = np.setdiff1d(np.arange(K.shape[0]), D)
    Kc, Mc = K[I][:, I], M[I][:, I]
    vals, vecs = eigsh(Kc, k=k, M=Mc, sigma=0.0)
    t2 = time.perf_counter()
    freqs = np.sqrt(np.abs(vals)) / (2 * np.pi)
    out = {}
    for f, v in sorted(zip(freqs, vecs.T), key=lambda q: q[0]):
        x = np.zeros(K.shape[0])
        x[I] = v
        n = nodal_diameters(basis, x, b, a)
        if n <= 3:
            out.setdefault(n, [])
            if not out[n] or abs(out[n][-1] - f) > 1e-4 * f:  # one of each degenerate pair
                out[n].append(f)
    return out, K.shape[0], t1 - t0, t2 - t1


def shell(profile, elements=12):
    args = [str(E), str(NU), str(RHO), str(elements)] + [f"{r}:{h}" for r, h in profile]
    res = subprocess.run(
        ["cargo", "run", "--quiet", "--release", "-p", "rotordyn", "--example",
         "disk_frequencies", "--"] + args,
        capture_output=True, text=True, check=True)
    return json.loads(res.stdout)


def main():
    for name, profile in CASES.items():
        s = shell(profile)
        solid_f, ndof, t_asm, t_eig = solid(profile)
        print(f"\n## {name}: profile {profile}")
        print(f"solid: {ndof} DOFs, assembly {t_asm:.2f} s, eigen {t_eig:.2f} s; "
              f"shell: {s['seconds'] * 1e3:.2f} ms for n = 0…3")
        print("| n | shell (Hz) | solid (Hz) | difference |")
        print("|---|---|---|---|")
        for n in range(4):
            sh = s["frequencies_hz"][str(n)][0]
            so = solid_f.get(n, [float("nan")])
            # The solid's lowest mode of n nodal diameters; for n = 0 the torsion mode is
            # in-plane and far higher, the lowest n = 0 solid mode is the umbrella mode.
            so0 = so[0]
            print(f"| {n} | {sh:.2f} | {so0:.2f} | {100 * (sh - so0) / so0:+.2f} % |")
    sys.stdout.flush()


if __name__ == "__main__":
    main()
