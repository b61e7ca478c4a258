"""Python port of rotordyn's lumped bladed model (assembly/bladed.rs periodic_matrices_into and
forcing_into), squeeze-film damper (elements/sfd.rs, sfd/integrals.rs: π-film short bearing
with housing contact) and blade-tip rub (elements/blade_rub.rs, smooth friction), built from
the constant pieces written by `cargo run --release -p rotordyn --example export_brsb`."""

import numpy as np

PI = np.pi


class Brsb:
    def __init__(self, d):
        self.n = d["n"]
        self.nr = d["n_rotor"]
        r = d["rotor"]
        self.m0, self.c0, self.g0, self.k0 = (np.array(r[k]) for k in ("m", "c", "g", "k"))
        self.rotor_force = np.array(r["rotor_force"])
        self.torsion = r["torsion"]
        self.grav = r["gravity"]
        self.stages = d["stages"]
        for st in self.stages:
            for bl in st["blades"]:
                for k in ("m", "k", "kg", "ms", "c", "p_n", "p_rn"):
                    bl[k] = np.array(bl[k])
        self.ecc = d["eccentricities"]
        self.sfd = d["sfd"]
        self.rub = d["blade_rub"]
        n = self.n
        self.M = np.zeros((n, n))
        self.C = np.zeros((n, n))
        self.K = np.zeros((n, n))
        self.f = np.zeros(n)

    def matrices(self, angle, w, al):
        nr, g = self.nr, self.grav
        M, C, K = self.M, self.C, self.K
        M.fill(0.0); C.fill(0.0); K.fill(0.0)
        M[:nr, :nr] = self.m0
        C[:nr, :nr] = self.c0 + w * self.g0
        K[:nr, :nr] = self.k0
        w2 = w * w

        def rigid(x, y, p, s1, s2, th):
            s, co = np.sin(th), np.cos(th)
            M[p, p] += s2
            M[x, p] -= s1 * s; M[p, x] -= s1 * s
            M[y, p] += s1 * co; M[p, y] += s1 * co
            C[x, p] -= 2.0 * w * s1 * co
            C[y, p] -= 2.0 * w * s1 * s
            K[x, p] -= s1 * (al * co - w2 * s)
            K[y, p] -= s1 * (w2 * co + al * s)
            K[p, p] -= g * s1 * s

        for e in self.ecc:
            rigid(e["x"], e["y"], e["phi"], e["me"], e["me2"], angle + e["phase"])
        for st in self.stages:
            x, y, p = st["x"], st["y"], st["phi"]
            for bi, bl in enumerate(st["blades"]):
                off = bl["offset"]
                nb = len(bl["p_n"])
                th = angle + st["angles"][bi]
                s, co = np.sin(th), np.cos(th)
                M[x, x] += bl["mass"]; M[y, y] += bl["mass"]
                rigid(x, y, p, bl["s1"], bl["s2"], th)
                sl = slice(off, off + nb)
                M[sl, sl] = bl["m"]
                C[sl, sl] = bl["c"]
                K[sl, sl] = bl["k"] + w2 * (bl["kg"] - bl["ms"])
                if not st["in_plane"]:
                    continue
                pn, prn = bl["p_n"], bl["p_rn"]
                M[x, sl] -= s * pn; M[sl, x] -= s * pn
                M[y, sl] += co * pn; M[sl, y] += co * pn
                M[p, sl] += prn; M[sl, p] += prn
                C[x, sl] -= 2.0 * w * co * pn
                C[y, sl] -= 2.0 * w * s * pn
                K[x, sl] -= (al * co - w2 * s) * pn
                K[y, sl] -= (al * s + w2 * co) * pn
                K[sl, p] -= g * s * pn
                K[p, sl] -= g * s * pn
        return M, C, K

    def forcing(self, angle, w, al):
        f, nr, g, w2 = self.f, self.nr, self.grav, w * w
        f.fill(0.0)
        f[:nr] = self.rotor_force
        for t in self.torsion:
            f[:nr] -= self.m0[:, t] * al

        def rigid(x, y, p, s1, s2, th):
            s, co = np.sin(th), np.cos(th)
            f[x] += s1 * (al * s + w2 * co)
            f[y] += s1 * (w2 * s - al * co)
            f[p] -= s2 * al + g * s1 * co

        for e in self.ecc:
            rigid(e["x"], e["y"], e["phi"], e["me"], e["me2"], angle + e["phase"])
        for st in self.stages:
            for bi, bl in enumerate(st["blades"]):
                off = bl["offset"]
                th = angle + st["angles"][bi]
                f[st["y"]] -= g * bl["mass"]
                rigid(st["x"], st["y"], st["phi"], bl["s1"], bl["s2"], th)
                if not st["in_plane"]:
                    continue
                nb = len(bl["p_n"])
                f[off:off + nb] -= al * bl["p_rn"] + g * np.cos(th) * bl["p_n"]
        return f

    # ---- squeeze-film damper (π-film, no spring, no offset, no tilt) ----
    @staticmethod
    def _anti(theta, st, ct, eps):
        b2 = 1.0 - eps * eps
        beta = np.sqrt(b2)
        d = 1.0 - eps * ct
        gm = theta + 2.0 * np.arctan(eps * st / (1.0 + beta - eps * ct))
        sg, cg = beta * st / d, (ct - eps) / d
        s2g = 2.0 * sg * cg
        b3, b5 = b2 * beta, b2 * b2 * beta
        n20 = 0.5 * gm - 0.25 * s2g
        n02 = gm * (0.5 + eps * eps) + 0.25 * s2g + 2.0 * eps * sg
        return n20 / b3, -ct * ct / (2.0 * d * d), n02 / b5

    def sfd_force(self, pos, vel):
        p = self.sfd
        c = p["clearance"]
        scale = p["viscosity"] * p["radius"] * p["length"] ** 3 / (c * c)
        kc = scale / c
        e = np.hypot(pos[0], pos[1])
        if not e > 1e-9 * c:
            dmp = 0.5 * PI * scale / c
            f = [-dmp * vel[0], -dmp * vel[1]]
        else:
            cp, sp = pos[0] / e, pos[1] / e
            eps = min(e / c, p["eps_max"])
            u = (vel[0] * cp + vel[1] * sp) / c
            w = (-vel[0] * sp + vel[1] * cp) / c
            t0 = np.arctan2(-u, w)
            mm = np.hypot(u, w)
            s0, c0 = (-u / mm, w / mm) if mm > 0.0 else (np.sin(t0), np.cos(t0))
            aa = self._anti(t0, s0, c0, eps)
            ab = self._anti(t0 + PI, -s0, -c0, eps)
            q, s, pp = ab[0] - aa[0], ab[1] - aa[1], ab[2] - aa[2]
            c2, s2 = cp * cp - sp * sp, 2.0 * cp * sp
            a00 = 0.5 * (pp + q) + 0.5 * (pp - q) * c2 - s * s2
            a01 = 0.5 * (pp - q) * s2 + s * c2
            a11 = 0.5 * (pp + q) - 0.5 * (pp - q) * c2 + s * s2
            f = [-kc * (a00 * vel[0] + a01 * vel[1]), -kc * (a01 * vel[0] + a11 * vel[1])]
        pen = e - c
        if pen > 0.0:
            nx, ny = pos[0] / e, pos[1] / e
            vn = vel[0] * nx + vel[1] * ny
            fn = self._normal(pen, vn, p["k_contact"], p["c_contact"], p["depth"])
            f[0] -= fn * nx
            f[1] -= fn * ny
        return f

    @staticmethod
    def _normal(pen, pdot, k, c, depth):
        if not pen > 0.0:
            return 0.0
        ramp = pen / depth if (depth > 0.0 and pen < depth) else 1.0
        f = k * pen + c * pdot * ramp
        return f if f > 0.0 else 0.0

    # ---- blade-tip rub (smooth friction, no ovality) ----
    def blade_rub_force(self, angle, speed, hub_angle, q, v):
        p = self.rub
        th = angle + hub_angle + q[2]
        s, c = np.sin(th), np.cos(th)
        dx, dy = q[0] - p["offset"][0], q[1] - p["offset"][1]
        pen = -p["clearance"] + dx * c + dy * s
        out = [0.0, 0.0, 0.0, 0.0]
        if not pen > 0.0:
            return out
        pen_t = -dx * s + dy * c
        om = speed + v[2]
        pdot = v[0] * c + v[1] * s + pen_t * om
        fn = self._normal(pen, pdot, p["k"], p["c"], p["depth"])
        if fn == 0.0:
            return out
        rt = p["tip_radius"]
        vt = rt * om + v[3] - v[0] * s + v[1] * c
        sg = np.tanh(vt / p["v_eps"])
        ft = -p["friction"] * fn * sg
        return [-fn * c - ft * s, -fn * s + ft * c, -fn * pen_t + rt * ft, ft]

    def nonlinear(self, angle, speed, q, v, f):
        for dx, dy in self.sfd["dofs"]:
            fx, fy = self.sfd_force((q[dx], q[dy]), (v[dx], v[dy]))
            f[dx] += fx
            f[dy] += fy
        for dofs, ha in zip(self.rub["dofs"], self.rub["hub_angles"]):
            fr = self.blade_rub_force(angle, speed, ha, q[dofs], v[dofs])
            for i, k in enumerate(dofs):
                f[k] += fr[i]
        return f

    def rhs(self, t, z, speed):
        """First-order form z = (q, v): ż = (v, M⁻¹(f + f_nl − C v − K q)), constant speed."""
        n = self.n
        q, v = z[:n], z[n:]
        ang = speed * t
        M, C, K = self.matrices(ang, speed, 0.0)
        f = self.forcing(ang, speed, 0.0)
        self.nonlinear(ang, speed, q, v, f)
        f -= C @ v + K @ q
        return np.concatenate((v, np.linalg.solve(M, f)))
