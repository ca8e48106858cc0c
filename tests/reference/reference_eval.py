#!/usr/bin/python3
# Over 500 lines: one self-contained file by design (an independent
# reimplementation of the whole model that shares no code, not even a helper
# module, with what it checks).
"""Independent reference evaluator for uavsec plans (numpy only).

Written from shared/model-conventions.md alone, without reading the C++
sources, so that it can cross-check the C++ evaluator (`uavsec eval`).

Subcommands
  make-plan  write a valid plan CSV (straight/curved path, zero/random/eve beam)
  evaluate   evaluate a plan CSV against a scenario YAML, write JSON
  compare    compare an expected (reference) JSON with an actual (C++) JSON
  brute      validate the worst-case search of some slots against a dense grid
  selftest   quick internal consistency checks (frames, gains, energy)

See tests/reference/README.md for the formulas and the worst-case search.
"""

import argparse
import csv
import json
import math
import sys
import time

import numpy as np
import yaml

C_LIGHT = 299792458.0  # m/s
LN2 = math.log(2.0)
HALF_PI = 0.5 * math.pi


# ---------------------------------------------------------------------------
# Scenario
# ---------------------------------------------------------------------------


class Scenario:
    """The scenario YAML as plain numbers (conventions' symbols)."""

    def __init__(self, raw):
        self.raw = raw
        r = raw
        self.f = float(r["radio"]["frequency_hz"])
        self.lam = C_LIGHT / self.f
        self.beta0 = (self.lam / (4.0 * math.pi)) ** 2
        self.sig2_u = 10.0 ** ((float(r["radio"]["noise_user_dbm"]) - 30.0) / 10.0)
        self.sig2_e = 10.0 ** ((float(r["radio"]["noise_eve_dbm"]) - 30.0) / 10.0)

        bs = r["base_station"]
        self.qB = np.array(bs["position_m"], dtype=float)
        self.HB = float(self.qB[2])
        self.NB = int(bs["num_antennas"])
        self.PB = float(bs["power_w"])

        jm = r["jammer"]
        self.Nx = int(jm["nx"])
        self.Ny = int(jm["ny"])
        self.K = self.Nx * self.Ny
        self.PJ = float(jm["power_w"])

        self.qu = np.array(r["user"]["position_m"], dtype=float)
        # The uncertainty disk lies on the ground (z = 0) by convention.
        qe = np.array(r["eve"]["nominal_position_m"], dtype=float)
        self.qe = np.array([qe[0], qe[1], 0.0])
        self.eps = float(r["eve"]["radius_m"])

        pl = r["path_loss"]
        self.a_Bu = float(pl["bs_user"])
        self.a_Be = float(pl["bs_eve"])
        self.a_Ju = float(pl["jammer_user"])
        self.a_Je = float(pl["jammer_eve"])

        ms = r["mission"]
        self.qI = np.array(ms["start_m"], dtype=float)
        self.qF = np.array(ms["end_m"], dtype=float)
        self.HJ = float(ms["altitude_m"])
        self.T = float(ms["flight_time_s"])
        self.N = int(ms["num_slots"])
        self.dt = self.T / self.N
        self.Vmax = float(ms["max_speed_mps"])

        pr = r["propulsion"]
        self.P0 = float(pr["p0_w"])
        self.P1 = float(pr["p1_w"])
        self.Utip2 = float(pr["u_tip_sq_m2_per_s2"])
        self.v0 = float(pr["v0_mps"])
        self.rdrag = float(pr["drag_ratio"])
        self.rho = float(pr["air_density_kg_per_m3"])
        self.S = float(pr["rotor_solidity"])
        self.A = float(pr["rotor_disc_area_m2"])

        ma = r["ma_rotation"]
        self.Pbase = float(ma["base_power_w"])
        self.zeta = float(ma["zeta_w_per_rad"])
        self.xi = float(ma["xi_w_per_rad"])
        self.omega_x = float(ma.get("omega_x_rad_per_s", math.pi))
        self.omega_z = float(ma.get("omega_z_rad_per_s", math.pi))
        self.phi0 = np.array(ma.get("initial_angles_rad", [0.0, 0.0, 0.0]), dtype=float)

        # Element positions (local frame), k = a*Ny + b.
        a_idx = np.repeat(np.arange(self.Nx), self.Ny)
        b_idx = np.tile(np.arange(self.Ny), self.Nx)
        self.P_el = np.stack([a_idx * self.lam / 2.0, b_idx * self.lam / 2.0,
                              np.zeros(self.K)], axis=1)
        self.kappa = 2.0 * math.pi / self.lam
        # Phase coefficients of the separable form: psi_k = cx[a] u_x + cy[b] u_y.
        self.cx = self.kappa * (np.arange(self.Nx) * self.lam / 2.0)
        self.cy = self.kappa * (np.arange(self.Ny) * self.lam / 2.0)
        # BS ULA along x, no rotation.
        self.PB_el = np.stack([np.arange(self.NB) * self.lam / 2.0,
                               np.zeros(self.NB), np.zeros(self.NB)], axis=1)
        self.cB = self.kappa * (np.arange(self.NB) * self.lam / 2.0)
        # MRT toward the user: w_B = g_Bu / |g_Bu|.
        g_bu = bs_response(self, self.qu)
        self.wB = g_bu / np.linalg.norm(g_bu)


def load_scenario(path):
    with open(path) as fh:
        raw = yaml.safe_load(fh)
    return Scenario(raw)


# ---------------------------------------------------------------------------
# Geometry and channels (direct, literal formulas)
# ---------------------------------------------------------------------------


def rot_x(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def orientation(phi):
    """U(phi) = Rz(phi_z) Ry(phi_y) Rx(phi_x) diag(1,-1,-1): local -> world."""
    return rot_z(phi[2]) @ rot_y(phi[1]) @ rot_x(phi[0]) @ np.diag([1.0, -1.0, -1.0])


def ma_response(sc, qJ, U, q):
    """g_k = exp(j 2pi/lambda u.p_k), u = U^T (q - qJ)/|q - qJ|."""
    r = np.asarray(q, dtype=float) - qJ
    u = U.T @ (r / np.linalg.norm(r))
    return np.exp(1j * sc.kappa * (sc.P_el @ u))


def bs_response(sc, q):
    r = np.asarray(q, dtype=float) - sc.qB
    u = r / np.linalg.norm(r)
    return np.exp(1j * sc.kappa * (sc.PB_el @ u))


def path_gain(sc, d, alpha):
    return sc.beta0 * d ** (-alpha)


def rate(snr):
    return math.log1p(snr) / LN2


def eve_oriented_angles(qJ, qe):
    """Boresight U e_z exactly toward qe (conventions' eve-oriented baseline)."""
    d = (qe - qJ) / np.linalg.norm(qe - qJ)
    s = 1.0 if d[1] >= 0.0 else -1.0
    phx = math.atan2(s * math.hypot(d[0], d[1]), -d[2])
    phz = math.atan2(-s * d[0], s * d[1])
    return np.array([phx, 0.0, phz])


# ---------------------------------------------------------------------------
# Vectorised eve field for one slot
# ---------------------------------------------------------------------------


class EveField:
    """log2(1 + gamma_e(q)) for ground points q = (x, y, 0), one slot (vectorised).

    Array factors use z^a products of z = exp(-j c_1 u) (c_a = a c_1), which
    equal the per-element exponentials to ~1e-16; the direct per-element
    formula (eve_rate_at) is used for every number that is compared strictly.
    """

    def __init__(self, sc, qJ, phi, w):
        self.sc = sc
        self.qJ = np.asarray(qJ, dtype=float)
        self.U = orientation(phi)
        self.w = np.asarray(w, dtype=complex)
        self.W = self.w.reshape(sc.Nx, sc.Ny)
        self.has_jam = bool(np.any(self.w != 0))
        self.cPJ = sc.PJ * sc.beta0
        self.cPB = sc.PB * sc.beta0
        self.cx1 = sc.cx[1] if sc.Nx > 1 else 0.0
        self.cy1 = sc.cy[1] if sc.Ny > 1 else 0.0
        self.cB1 = sc.cB[1] if sc.NB > 1 else 0.0
        a_idx = np.repeat(np.arange(sc.Nx), sc.Ny)
        b_idx = np.tile(np.arange(sc.Ny), sc.Nx)
        ck = np.hypot(sc.cx[a_idx], sc.cy[b_idx])     # |c_k|, phase psi_k = c_k . u
        aw = np.abs(self.w)
        # |grad psi_k| <= |c_k|/d,  |psi_k''| <= 4 |c_k|/d^2  (see README)
        self.La_num = float(np.sum(aw * ck))               # sup |grad a| * d
        self.M2_num = float(np.sum(aw * (ck * ck + 4.0 * ck)))  # sup |a''| * d^2
        self.Lb_num = float(np.sum(np.abs(sc.wB) * sc.cB))
        self.Bmax = float(np.sum(np.abs(sc.wB)))
        self.nevals = 0

    @staticmethod
    def _powers(c1, u, n):
        out = np.empty((len(u), n), dtype=complex)
        out[:, 0] = 1.0
        if n > 1:
            ph = c1 * u
            z = np.cos(ph) - 1j * np.sin(ph)
            out[:, 1] = z
            for i in range(2, n):
                out[:, i] = out[:, i - 1] * z
        return out

    CHUNK = 8192  # points per vectorised block (larger blocks fall out of cache)

    def parts(self, xy, grad=False):
        """F, |a|, |b| (and the operator norm of grad a if grad) at points xy (M,2).

        a = g_Je^H w (jammer array factor), b = g_Be^H w_B (BS array factor).
        """
        if len(xy) > self.CHUNK:
            outs = [self._parts(xy[i:i + self.CHUNK], grad) for i in range(0, len(xy), self.CHUNK)]
            return tuple(np.concatenate([o[j] for o in outs]) for j in range(len(outs[0])))
        return self._parts(xy, grad)

    def _parts(self, xy, grad):
        sc = self.sc
        x = xy[:, 0]
        y = xy[:, 1]
        self.nevals += len(x)
        bx = x - sc.qB[0]
        by = y - sc.qB[1]
        bz = -sc.qB[2]
        dB2 = bx * bx + by * by + bz * bz
        Eb = self._powers(self.cB1, bx / np.sqrt(dB2), sc.NB)
        bamp = Eb @ sc.wB
        babs2 = bamp.real ** 2 + bamp.imag ** 2
        S = self.cPB * np.exp(-0.5 * sc.a_Be * np.log(dB2)) * babs2
        gn = None
        if self.has_jam:
            U = self.U
            rx = x - self.qJ[0]
            ry = y - self.qJ[1]
            rz = -self.qJ[2]
            dJ2 = rx * rx + ry * ry + rz * rz
            dJ = np.sqrt(dJ2)
            ux = (U[0, 0] * rx + U[1, 0] * ry + U[2, 0] * rz) / dJ
            uy = (U[0, 1] * rx + U[1, 1] * ry + U[2, 1] * rz) / dJ
            Ex = self._powers(self.cx1, ux, sc.Nx)
            Ey = self._powers(self.cy1, uy, sc.Ny)
            ExW = Ex @ self.W
            amp = np.sum(ExW * Ey, axis=1)
            aabs2 = amp.real ** 2 + amp.imag ** 2
            J = self.cPJ * np.exp(-0.5 * sc.a_Je * np.log(dJ2)) * aabs2
            aabs = np.sqrt(aabs2)
            if grad:
                da_dux = -1j * np.sum(((Ex * sc.cx[None, :]) @ self.W) * Ey, axis=1)
                da_duy = -1j * np.sum(ExW * (Ey * sc.cy[None, :]), axis=1)
                dxn = rx / dJ
                dyn = ry / dJ
                g_x = (da_dux * (U[0, 0] - ux * dxn) + da_duy * (U[0, 1] - uy * dxn)) / dJ
                g_y = (da_dux * (U[1, 0] - ux * dyn) + da_duy * (U[1, 1] - uy * dyn)) / dJ
                T = g_x.real ** 2 + g_x.imag ** 2 + g_y.real ** 2 + g_y.imag ** 2
                D = g_x.real * g_y.imag - g_y.real * g_x.imag
                gn = np.sqrt(0.5 * (T + np.sqrt(np.maximum(T * T - 4.0 * D * D, 0.0))))
        else:
            J = 0.0
            aabs = np.zeros_like(x)
            if grad:
                gn = np.zeros_like(x)
        F = np.log1p(S / (J + sc.sig2_e)) / LN2
        if grad:
            return F, aabs, np.sqrt(babs2), gn
        return F, aabs, np.sqrt(babs2)

    def F(self, xy):
        return self.parts(xy)[0]

    def F1(self, p):
        return float(self.F(np.asarray(p, dtype=float).reshape(1, 2))[0])

    def upper_bound(self, pc, r, aabs, babs, gn=None):
        """Upper bound of F over the disc of radius r around each pc.

        Returns (ub, dev) with dev a bound of |a(q) - a(pc)| over the disc:
        dev = |grad a(pc)| r + M2 r^2 / 2 (second-order Taylor bound), or the
        first-order sup bound La r if gn is None.
        """
        sc = self.sc
        rhoB = np.hypot(pc[:, 0] - sc.qB[0], pc[:, 1] - sc.qB[1])
        dBmin2 = sc.qB[2] ** 2 + np.maximum(rhoB - r, 0.0) ** 2
        bhi = np.minimum(babs + self.Lb_num * r / np.sqrt(dBmin2), self.Bmax)
        Shi = self.cPB * np.exp(-0.5 * sc.a_Be * np.log(dBmin2)) * bhi ** 2
        if self.has_jam:
            rhoJ = np.hypot(pc[:, 0] - self.qJ[0], pc[:, 1] - self.qJ[1])
            dJmin2 = self.qJ[2] ** 2 + np.maximum(rhoJ - r, 0.0) ** 2
            dJmax2 = self.qJ[2] ** 2 + (rhoJ + r) ** 2
            if gn is None:
                dev = self.La_num * r / np.sqrt(dJmin2)
            else:
                dev = np.minimum(gn * r + 0.5 * self.M2_num * r * r / dJmin2,
                                 self.La_num * r / np.sqrt(dJmin2))
            alo = np.maximum(aabs - dev, 0.0)
            Jlo = self.cPJ * np.exp(-0.5 * sc.a_Je * np.log(dJmax2)) * alo ** 2
        else:
            dev = np.zeros_like(aabs)
            Jlo = 0.0
        return np.log1p(Shi / (Jlo + sc.sig2_e)) / LN2, dev


# ---------------------------------------------------------------------------
# Worst case: grid + branch and bound near jamming zeros + local polishing
# ---------------------------------------------------------------------------


def project_disk(xy, c, eps):
    d = xy - c
    r = np.hypot(d[:, 0], d[:, 1])
    scale = np.where(r > eps, eps / np.maximum(r, 1e-300), 1.0)
    return c + d * scale[:, None]


_OFF_CACHE = {}


def _offsets(m):
    if m not in _OFF_CACHE:
        g = np.arange(-m, m + 1) / m
        X, Y = np.meshgrid(g, g, indexing="ij")
        off = np.stack([X.ravel(), Y.ravel()], axis=1)
        edge = (np.abs(X.ravel()) == 1.0) | (np.abs(Y.ravel()) == 1.0)
        _OFF_CACHE[m] = (off, edge)
    return _OFF_CACHE[m]


def zoom_polish(field, seeds, h0, c0, eps, hmin=1e-9, m=2, shrink=0.4, maxit=400):
    """Parallel compass/zoom search from many seeds, points projected on the disk.

    Each seed evaluates a (2m+1)^2 grid of half-width h around its point and
    moves to the best; h doubles (up to hmax) while the best lies on the
    grid's edge (the seed is travelling) and shrinks otherwise.
    """
    off, edge = _offsets(m)
    hmax = eps / 8.0
    c = project_disk(np.array(seeds, dtype=float).reshape(-1, 2), c0, eps)
    f = field.F(c)
    h = np.broadcast_to(np.asarray(h0, dtype=float), (len(c),)).copy()
    active = h > hmin
    it = 0
    while np.any(active) and it < maxit:
        it += 1
        idx = np.nonzero(active)[0]
        pts = c[idx, None, :] + h[idx, None, None] * off[None, :, :]
        pts = project_disk(pts.reshape(-1, 2), c0, eps).reshape(len(idx), -1, 2)
        Fp = field.F(pts.reshape(-1, 2)).reshape(len(idx), -1)
        j = np.argmax(Fp, axis=1)
        fb = Fp[np.arange(len(idx)), j]
        better = fb > f[idx]
        ib = idx[better]
        c[ib] = pts[better, j[better], :]
        f[ib] = fb[better]
        travelling = better & edge[j]
        h[idx[~travelling]] *= shrink
        it_ = idx[travelling]
        h[it_] = np.minimum(2.0 * h[it_], np.maximum(hmax, h[it_]))
        active[idx] = h[idx] > hmin
    return c, f, h


def _fd_grad_hess(field, p, eta):
    e = eta
    P = np.array([p, p + [e, 0], p - [e, 0], p + [0, e], p - [0, e],
                  p + [e, e], p + [e, -e], p - [e, -e], p - [e, e]])
    v = field.F(P)
    f0 = v[0]
    g = np.array([(v[1] - v[2]) / (2 * e), (v[3] - v[4]) / (2 * e)])
    hxx = (v[1] - 2 * f0 + v[2]) / (e * e)
    hyy = (v[3] - 2 * f0 + v[4]) / (e * e)
    hxy = (v[5] - v[6] - v[7] + v[8]) / (4 * e * e)
    return f0, g, np.array([[hxx, hxy], [hxy, hyy]])


_STENCIL = np.array([[0, 0], [1, 0], [-1, 0], [0, 1], [0, -1], [1, 1], [1, -1], [-1, 1], [-1, -1]], float)
_TRIALS = 2.0 ** np.arange(2, -15, -1)


def newton_many(field, P, c0, eps, eta0=1e-4, maxit=80):
    """Vectorised damped Newton ascent from many points at once.

    Finite-difference gradient and Hessian (9-point stencil of step eta, eta
    adapted to the local length scale sqrt(|F| / |F''|)); trial steps t*d for
    t = 4, 2, 1, ..., 2^-14 along the Newton direction (when the Hessian is
    negative definite) and along the gradient, projected on the disk; the
    best trial is taken if it raises F. Affine invariance lets it run along
    narrow curved ridges where a compass search zig-zags.
    """
    p = np.array(P, dtype=float).reshape(-1, 2)
    nP = len(p)
    f = field.F(p)
    eta = np.full(nP, float(eta0))
    active = np.ones(nP, bool)
    nt = len(_TRIALS)
    for _ in range(maxit):
        idx = np.nonzero(active)[0]
        if not len(idx):
            break
        e = eta[idx]
        st = p[idx, None, :] + e[:, None, None] * _STENCIL[None, :, :]
        v = field.F(st.reshape(-1, 2)).reshape(len(idx), 9)
        f0 = v[:, 0]
        gx = (v[:, 1] - v[:, 2]) / (2 * e)
        gy = (v[:, 3] - v[:, 4]) / (2 * e)
        hxx = (v[:, 1] - 2 * f0 + v[:, 2]) / (e * e)
        hyy = (v[:, 3] - 2 * f0 + v[:, 4]) / (e * e)
        hxy = (v[:, 5] - v[:, 6] - v[:, 7] + v[:, 8]) / (4 * e * e)
        det = hxx * hyy - hxy * hxy
        negdef = (hxx < 0) & (det > 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            nx_ = -(hyy * gx - hxy * gy) / det
            ny_ = -(-hxy * gx + hxx * gy) / det
        nd = np.stack([np.where(negdef, nx_, 0.0), np.where(negdef, ny_, 0.0)], axis=1)
        gn = np.hypot(gx, gy)
        glen = np.where(negdef, np.hypot(nd[:, 0], nd[:, 1]), 10 * e)
        glen = np.maximum(glen, 10 * e)
        with np.errstate(divide="ignore", invalid="ignore"):
            gd = np.stack([gx, gy], axis=1) * np.where(gn > 0, glen / gn, 0.0)[:, None]
        dirs = np.concatenate([nd[:, None, :] * _TRIALS[None, :, None],
                               gd[:, None, :] * _TRIALS[None, :, None]], axis=1)
        tp = project_disk((p[idx, None, :] + dirs).reshape(-1, 2), c0, eps).reshape(len(idx), 2 * nt, 2)
        tv = field.F(tp.reshape(-1, 2)).reshape(len(idx), 2 * nt)
        j = np.argmax(tv, axis=1)
        fb = tv[np.arange(len(idx)), j]
        better = fb > f[idx]
        ib = idx[better]
        moved = np.hypot(*(tp[better, j[better], :] - p[ib]).T) if len(ib) else np.zeros(0)
        p[ib] = tp[better, j[better], :]
        f[ib] = fb[better]
        # next stencil size from the local length scale
        lam = 0.5 * (np.abs(hxx + hyy) + np.sqrt((hxx - hyy) ** 2 + 4 * hxy * hxy))
        scale = np.sqrt(np.maximum(np.abs(f0), 1e-6) / np.maximum(lam, 1e-12))
        eta[idx] = np.clip(1e-3 * scale, 1e-7, 1e-1)
        done = ~better
        done[better] = moved < 1e-12
        active[idx[done]] = False
    return p, f


def newton_polish(field, p, c0, eps, maxit=60):
    """Projected Newton with finite-difference derivatives (affine invariant,
    so elongated needles do not stall it); a step is taken only if F rises."""
    p = np.array(p, dtype=float)
    f = field.F1(p)
    eta = 1e-4
    for _ in range(maxit):
        f0, g, H = _fd_grad_hess(field, p, eta)
        lam = np.linalg.eigvalsh(H)
        scale = math.sqrt(max(abs(f0), 1e-6) / max(np.max(np.abs(lam)), 1e-12))
        eta_new = min(max(1e-3 * scale, 1e-7), 1e-1)
        if abs(eta_new - eta) > 0.5 * eta:
            eta = eta_new
            f0, g, H = _fd_grad_hess(field, p, eta)
            lam = np.linalg.eigvalsh(H)
        if np.all(lam < 0):
            step = -np.linalg.solve(H, g)
        else:
            gn = np.linalg.norm(g)
            if gn == 0:
                break
            step = g / gn * (10 * eta)
        moved = False
        t = 1.0
        for _ in range(40):
            q = project_disk((p + t * step).reshape(1, 2), c0, eps)[0]
            fq = field.F1(q)
            if fq > f:
                moved = np.linalg.norm(q - p) > 1e-13
                p, f = q, fq
                break
            t *= 0.5
        if not moved:
            break
    return p, f


def boundary_polish(field, p, c0, eps, h=1e-3):
    """1-D zoom search along the circle |q - c0| = eps around p (h in rad)."""
    th = math.atan2(p[1] - c0[1], p[0] - c0[0])

    def pts(t):
        t = np.asarray(t, dtype=float)
        return np.stack([c0[0] + eps * np.cos(t), c0[1] + eps * np.sin(t)], axis=1)

    f = field.F1(pts([th])[0])
    while h > 1e-15:
        tt = th + h * np.arange(-8, 9) / 8.0
        v = field.F(pts(tt))
        j = int(np.argmax(v))
        if v[j] > f:
            th, f = float(tt[j]), float(v[j])
            if j in (0, 16):
                continue
        h *= 0.3
    return pts([th])[0], f


def _grid_local_maxima(Fg):
    """Boolean mask of 8-neighbour local maxima of a 2-D array (-inf = absent)."""
    P = np.pad(Fg, 1, constant_values=-np.inf)
    c = P[1:-1, 1:-1]
    m = np.isfinite(c)
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            if di == 0 and dj == 0:
                continue
            m &= c >= P[1 + di:P.shape[0] - 1 + di, 1 + dj:P.shape[1] - 1 + dj]
    return m


class WorstResult:
    pass


def worst_case(field, n0=128, kappa=4.0, tol=1e-9, n_circle=4096, s_min=None,
               max_leaf_seeds=600, verbose=False):
    """Maximise F = log2(1 + gamma_e) over the disk. See README for the method."""
    sc = field.sc
    c0 = sc.qe[:2].copy()
    eps = sc.eps
    t_start = time.time()
    ev0 = field.nevals
    stats = {}
    if s_min is None:
        # narrowest possible needle: J = sigma^2 at distance delta from a zero
        dmin = max(abs(field.qJ[2]), 1e-3)
        lsup = field.La_num / dmin
        jmax = field.cPJ * dmin ** (-sc.a_Je)
        if field.has_jam and lsup > 0:
            delta = math.sqrt(sc.sig2_e / jmax) / lsup
            s_min = min(max(delta / 4.0, 1e-6), 2e-3)
        else:
            s_min = 2e-3
    stats["s_min_m"] = s_min

    # --- circle samples (boundary maxima) -----------------------------------
    th = np.arange(n_circle) * (2 * math.pi / n_circle)
    circ = np.stack([c0[0] + eps * np.cos(th), c0[1] + eps * np.sin(th)], axis=1)
    Fc = field.F(circ)
    jb = int(np.argmax(Fc))
    best_f, best_p = float(Fc[jb]), circ[jb].copy()
    cmax = (Fc >= np.roll(Fc, 1)) & (Fc >= np.roll(Fc, -1))
    seeds = [circ[cmax]]
    seed_h = [np.full(int(cmax.sum()), 2 * math.pi * eps / n_circle)]

    # --- level-0 grid ---------------------------------------------------------
    s0 = s = eps / n0  # half side of a level-0 cell; n0 cells per radius
    g = -eps + (np.arange(2 * n0) + 0.5) * (2 * s)
    X, Y = np.meshgrid(g, g, indexing="ij")
    rr = np.hypot(X, Y)
    r = s * math.sqrt(2.0)
    inter = (rr - r <= eps)
    cells = np.stack([X[inter], Y[inter]], axis=1) + c0
    pc = project_disk(cells, c0, eps)
    F, aabs, babs, gn = field.parts(pc, grad=True)
    inside = rr[inter] <= eps
    if np.any(inside):
        j = int(np.argmax(np.where(inside, F, -np.inf)))
        if F[j] > best_f:
            best_f, best_p = float(F[j]), pc[j].copy()
    Fg = np.full(X.shape, -np.inf)
    Fg[inter] = np.where(inside, F, -np.inf)
    lm = _grid_local_maxima(Fg)
    # potential of a grid maximum: the largest bound over its 3x3 neighbourhood
    ub0, _ = field.upper_bound(pc, r, aabs, babs, gn)
    UBg = np.full(X.shape, -np.inf)
    UBg[inter] = ub0
    P = np.pad(UBg, 1, constant_values=-np.inf)
    UB3 = np.max(np.stack([P[1 + i:P.shape[0] - 1 + i, 1 + j:P.shape[1] - 1 + j]
                           for i in (-1, 0, 1) for j in (-1, 0, 1)]), axis=0)
    grid_seeds = np.stack([X[lm], Y[lm]], axis=1) + c0
    grid_pot = UB3[lm]
    stats["grid_points"] = int(inside.sum())
    stats["grid_maxima"] = int(lm.sum())

    # --- branch and bound near zeros of the jamming gain ----------------------
    leaf_p, leaf_f, leaf_r = [], [], []
    level = 0
    n_cells = 0
    while len(pc):
        n_cells += len(pc)
        ub, dev = field.upper_bound(pc, r, aabs, babs, gn)
        keep = ub > best_f + tol
        near = (aabs <= kappa * dev) if field.has_jam else np.zeros(len(pc), bool)
        if level == 0:
            split = keep & near
        else:
            split = keep & near & (s > s_min)
            leaf = keep & ~split
            if np.any(leaf):
                # thin the leaves: best one per lattice box of side 4 r
                lp, lf = pc[leaf], F[leaf]
                key = np.floor((lp - c0) / (4 * r)).astype(np.int64)
                key = key[:, 0] * 1000003 + key[:, 1]
                o = np.lexsort((-lf, key))
                first = np.ones(len(o), bool)
                first[1:] = key[o][1:] != key[o][:-1]
                sel = o[first]
                leaf_p.append(lp[sel])
                leaf_f.append(lf[sel])
                leaf_r.append(np.full(len(sel), r))
        parents = cells[split]
        level += 1
        s *= 0.5
        r = s * math.sqrt(2.0)
        if not len(parents):
            break
        d = np.array([[-s, -s], [-s, s], [s, -s], [s, s]])
        cells = (parents[:, None, :] + d[None, :, :]).reshape(-1, 2)
        dc = np.hypot(cells[:, 0] - c0[0], cells[:, 1] - c0[1])
        cells = cells[dc - r <= eps]
        pc = project_disk(cells, c0, eps)
        F, aabs, babs, gn = field.parts(pc, grad=True)
        j = int(np.argmax(F))
        if F[j] > best_f:
            best_f, best_p = float(F[j]), pc[j].copy()
    stats["bb_levels"] = level
    stats["bb_cells"] = n_cells

    if leaf_p:
        Lp = np.vstack(leaf_p)
        Lf = np.concatenate(leaf_f)
        Lr = np.concatenate(leaf_r)
        o = np.argsort(-Lf)[:max_leaf_seeds]
        stats["leaf_seeds"] = int(len(Lp))
        stats["leaf_seeds_dropped"] = int(max(0, len(Lp) - max_leaf_seeds))
        seeds.append(Lp[o])
        seed_h.append(2 * Lr[o])
    else:
        stats["leaf_seeds"] = 0
    seeds.append(best_p[None, :])
    seed_h.append(np.array([2 * s_min]))

    # --- polishing -------------------------------------------------------------
    # stage 0: polish the incumbent and the best grid maximum, then drop grid
    # maxima whose 3x3-neighbourhood bound cannot beat the raised incumbent
    hmin1 = min(1e-4, s_min / 20.0)
    first = [best_p[None, :]]
    if len(grid_seeds):
        first.append(grid_seeds[[int(np.argmax(Fg[lm]))]])
    Pq, Fq, _ = zoom_polish(field, np.vstack(first), 2 * s0, c0, eps, hmin=hmin1, m=1, shrink=0.5)
    k = int(np.argmax(Fq))
    if Fq[k] > best_f:
        best_f, best_p = float(Fq[k]), Pq[k].copy()
    keep_g = grid_pot > best_f + tol
    seeds.append(grid_seeds[keep_g])
    seed_h.append(np.full(int(keep_g.sum()), 2 * s0))
    seeds.append(Pq)
    seed_h.append(np.full(len(Pq), 4 * hmin1))
    S0 = np.vstack(seeds)
    H0 = np.concatenate(seed_h)
    stats["seeds"] = int(len(S0))
    # stage 1: every seed, a short 3x3 compass search, then vectorised Newton
    P, Fv, _ = zoom_polish(field, S0, H0, c0, eps, hmin=hmin1, m=1, shrink=0.5, maxit=40)
    P, Fv = newton_many(field, P, c0, eps, eta0=1e-5)
    # stage 2: distinct candidates within 0.01 bit of the best, to the end
    idx = np.argsort(-Fv)
    picked = []
    for i in idx:
        if Fv[i] < Fv[idx[0]] - 1e-2 or len(picked) >= 20:
            break
        if all(np.linalg.norm(P[i] - P[k]) > 1e-3 for k in picked):
            picked.append(i)
    stats["stage2_candidates"] = len(picked)
    if len(picked):
        P2, F2, _ = zoom_polish(field, P[picked], 4 * hmin1, c0, eps, hmin=1e-11, m=3)
    else:
        P2, F2 = P[:0], Fv[:0]
    for p, f in zip(P2, F2):
        pn, fn = newton_polish(field, p, c0, eps)
        if fn > f:
            p, f = pn, fn
        if np.hypot(p[0] - c0[0], p[1] - c0[1]) >= eps * (1 - 1e-9):
            pb, fb = boundary_polish(field, p, c0, eps)
            if fb > f:
                p, f = pb, fb
        if f > best_f:
            best_f, best_p = float(f), np.array(p)
    stats["evals"] = field.nevals - ev0
    stats["seconds"] = time.time() - t_start
    res = WorstResult()
    res.value = best_f
    res.pos = np.array([best_p[0], best_p[1], 0.0])
    res.stats = stats
    return res


# ---------------------------------------------------------------------------
# Plan I/O and validity
# ---------------------------------------------------------------------------


def plan_header(K):
    h = ["n", "t", "x", "y", "z", "phi_x", "phi_y", "phi_z"]
    for k in range(K):
        h += ["w%d_re" % k, "w%d_im" % k]
    return h


class Plan:
    def __init__(self, n, t, q, phi, w):
        self.n = n
        self.t = t
        self.q = q
        self.phi = phi
        self.w = w


def write_plan(path, sc, plan):
    with open(path, "w", newline="") as fh:
        fh.write(",".join(plan_header(sc.K)) + "\n")
        for i in range(sc.N + 1):
            vals = [str(int(plan.n[i])), repr(float(plan.t[i]))]
            vals += [repr(float(v)) for v in plan.q[i]]
            vals += [repr(float(v)) for v in plan.phi[i]]
            for k in range(sc.K):
                vals += [repr(float(plan.w[i, k].real)), repr(float(plan.w[i, k].imag))]
            fh.write(",".join(vals) + "\n")


def read_plan(path, sc):
    """Read a plan CSV; returns (Plan or None, list of structural problems)."""
    problems = []
    # '#' lines are comments (uavsec writes the plan's scenario as one),
    # dropped before the CSV parser sees a quote in one.
    with open(path, newline="") as fh:
        rows = list(csv.reader(line for line in fh if not line.startswith("#")))
    rows = [r for r in rows if r and any(c.strip() for c in r)]
    if not rows:
        return None, ["plan file is empty"]
    header = [c.strip() for c in rows[0]]
    want = plan_header(sc.K)
    if header != want:
        problems.append("header mismatch: expected %d columns '%s...', got %d columns '%s...'"
                        % (len(want), ",".join(want[:10]), len(header), ",".join(header[:10])))
        return None, problems
    data = rows[1:]
    if len(data) != sc.N + 1:
        problems.append("expected %d rows (n = 0..%d), got %d" % (sc.N + 1, sc.N, len(data)))
        return None, problems
    try:
        arr = np.array([[float(c) for c in r] for r in data], dtype=float)
    except ValueError as exc:
        return None, ["non-numeric value: %s" % exc]
    if arr.shape[1] != len(want):
        return None, ["row length mismatch"]
    if not np.all(np.isfinite(arr)):
        problems.append("non-finite values in plan")
    n = arr[:, 0]
    if not np.array_equal(n, np.arange(sc.N + 1)):
        problems.append("column n is not 0..%d in order" % sc.N)
    w = arr[:, 8::2] + 1j * arr[:, 9::2]
    return Plan(n.astype(int), arr[:, 1], arr[:, 2:5], arr[:, 5:8], w), problems


def check_validity(sc, plan):
    v = []
    N, dt = sc.N, sc.dt
    if np.linalg.norm(plan.q[0] - sc.qI) > 1e-6:
        v.append("q[0] != q_I (|diff| = %.3g m)" % np.linalg.norm(plan.q[0] - sc.qI))
    if np.linalg.norm(plan.q[N] - sc.qF) > 1e-6:
        v.append("q[N] != q_F (|diff| = %.3g m)" % np.linalg.norm(plan.q[N] - sc.qF))
    for n in range(1, N + 1):
        step = np.linalg.norm(plan.q[n] - plan.q[n - 1])
        if step > sc.Vmax * dt + 1e-6:
            v.append("slot %d: step %.9g m > V_max dt = %.9g m" % (n, step, sc.Vmax * dt))
    for n in range(N + 1):
        if abs(plan.q[n, 2] - sc.HJ) > 1e-6:
            v.append("row %d: z = %.9g != H_J = %.9g" % (n, plan.q[n, 2], sc.HJ))
        for j, nm in ((0, "phi_x"), (2, "phi_z")):
            if abs(plan.phi[n, j]) > HALF_PI + 1e-12:
                v.append("row %d: %s = %.17g outside [-pi/2, pi/2]" % (n, nm, plan.phi[n, j]))
        if n > 0 and abs(plan.phi[n, 1]) > 1e-12:
            v.append("row %d: phi_y = %.17g != 0" % (n, plan.phi[n, 1]))
        if abs(plan.t[n] - n * dt) > 1e-6:
            v.append("row %d: t = %.17g != n dt = %.17g" % (n, plan.t[n], n * dt))
    if np.max(np.abs(plan.phi[0] - sc.phi0)) > 1e-12:
        v.append("row 0 angles %s != initial orientation %s" % (list(plan.phi[0]), list(sc.phi0)))
    for n in range(1, N + 1):
        dx = abs(plan.phi[n, 0] - plan.phi[n - 1, 0])
        dz = abs(plan.phi[n, 2] - plan.phi[n - 1, 2])
        if dx > sc.omega_x * dt + 1e-9:
            v.append("slot %d: |dphi_x| = %.9g > omega_x dt = %.9g" % (n, dx, sc.omega_x * dt))
        if dz > sc.omega_z * dt + 1e-9:
            v.append("slot %d: |dphi_z| = %.9g > omega_z dt = %.9g" % (n, dz, sc.omega_z * dt))
        wn = np.linalg.norm(plan.w[n])
        if wn > 1.0 + 1e-9:
            v.append("slot %d: |w| = %.12g > 1" % (n, wn))
    return v


# ---------------------------------------------------------------------------
# Evaluation
# ---------------------------------------------------------------------------


def propulsion_power(sc, v):
    return (sc.P0 * (1.0 + 3.0 * v * v / sc.Utip2)
            + sc.P1 * math.sqrt(math.sqrt(1.0 + v ** 4 / (4.0 * sc.v0 ** 4)) - v * v / (2.0 * sc.v0 ** 2))
            + 0.5 * sc.rdrag * sc.rho * sc.S * sc.A * v ** 3)


def slot_field(sc, plan, n):
    return EveField(sc, plan.q[n], plan.phi[n], plan.w[n])


def eve_rate_at(sc, plan, n, xy):
    """Reference eve rate at ground point xy (direct per-element formula)."""
    q = np.array([xy[0], xy[1], 0.0])
    qJ, U, w = plan.q[n], orientation(plan.phi[n]), plan.w[n]
    dBe = np.linalg.norm(q - sc.qB)
    sB = sc.PB * path_gain(sc, dBe, sc.a_Be) * abs(np.vdot(bs_response(sc, q), sc.wB)) ** 2
    dJe = np.linalg.norm(q - qJ)
    jam = sc.PJ * path_gain(sc, dJe, sc.a_Je) * abs(np.vdot(ma_response(sc, qJ, U, q), w)) ** 2
    return rate(sB / (jam + sc.sig2_e))


def evaluate(sc, plan, violations, worst_kwargs=None, log=None):
    worst_kwargs = worst_kwargs or {}
    N, dt = sc.N, sc.dt
    slots = []
    tot = dict(propulsion_energy_j=0.0, ma_energy_j=0.0, transmit_energy_j=0.0)
    sec_b = 0.0
    sec_w = 0.0
    max_wmb = -math.inf
    diag = []
    g_bu = bs_response(sc, sc.qu)
    gain_bu = abs(np.vdot(g_bu, sc.wB)) ** 2  # = N_B
    dBu = np.linalg.norm(sc.qu - sc.qB)
    sB_u = sc.PB * path_gain(sc, dBu, sc.a_Bu) * gain_bu
    rhoBe = math.hypot(sc.qe[0] - sc.qB[0], sc.qe[1] - sc.qB[1])
    dBe_b = math.sqrt(sc.HB ** 2 + max(rhoBe - sc.eps, 0.0) ** 2)
    gain_be_b = abs(np.vdot(bs_response(sc, sc.qe), sc.wB)) ** 2
    sB_e_b = sc.PB * path_gain(sc, dBe_b, sc.a_Be) * gain_be_b
    for n in range(1, N + 1):
        qJ = plan.q[n]
        U = orientation(plan.phi[n])
        w = plan.w[n]
        step = float(np.linalg.norm(plan.q[n] - plan.q[n - 1]))
        v = step / dt
        Pp = propulsion_power(sc, v)
        Ep = Pp * dt
        dphx = abs(plan.phi[n, 0] - plan.phi[n - 1, 0])
        dphz = abs(plan.phi[n, 2] - plan.phi[n - 1, 2])
        tma = max(dphx / sc.omega_x, dphz / sc.omega_z)
        Pma = sc.Pbase + sc.zeta * dphx + sc.xi * dphz
        Ema = Pma * tma if tma > 0 else 0.0
        Ecom = sc.PJ * float(np.vdot(w, w).real) * dt
        # user
        dJu = np.linalg.norm(sc.qu - qJ)
        jam_u = sc.PJ * path_gain(sc, dJu, sc.a_Ju) * abs(np.vdot(ma_response(sc, qJ, U, sc.qu), w)) ** 2
        r_u = rate(sB_u / (jam_u + sc.sig2_u))
        # bound
        rhoJe = math.hypot(qJ[0] - sc.qe[0], qJ[1] - sc.qe[1])
        dJe_b = math.sqrt(sc.HJ ** 2 + (rhoJe + sc.eps) ** 2)
        jam_e_b = sc.PJ * path_gain(sc, dJe_b, sc.a_Je) * abs(np.vdot(ma_response(sc, qJ, U, sc.qe), w)) ** 2
        r_e_b = rate(sB_e_b / (jam_e_b + sc.sig2_e))
        # worst case
        field = EveField(sc, qJ, plan.phi[n], w)
        wr = worst_case(field, **worst_kwargs)
        r_e_w = wr.value
        rs_b = max(0.0, r_u - r_e_b)
        rs_w = max(0.0, r_u - r_e_w)
        slots.append({
            "n": n, "t_s": n * dt, "speed_mps": v,
            "propulsion_power_w": Pp, "propulsion_energy_j": Ep,
            "rate_user_bps_per_hz": r_u,
            "rate_eve_bound_bps_per_hz": r_e_b,
            "rate_eve_worst_bps_per_hz": r_e_w,
            "worst_eve_position_m": [float(wr.pos[0]), float(wr.pos[1]), 0.0],
            "secrecy_rate_bound_bps_per_hz": rs_b,
            "secrecy_rate_worst_bps_per_hz": rs_w,
            "ma_rotation_time_s": tma, "ma_energy_j": Ema, "transmit_energy_j": Ecom,
        })
        d = dict(wr.stats)
        d["n"] = n
        diag.append(d)
        if log:
            log("slot %2d: r_u=%.6f r_e_bound=%.6f r_e_worst=%.9f at (%.4f, %.4f)  [%s]"
                % (n, r_u, r_e_b, r_e_w, wr.pos[0], wr.pos[1],
                   ", ".join("%s=%s" % (k, (("%.3f" % x) if isinstance(x, float) else x))
                             for k, x in wr.stats.items())))
        tot["propulsion_energy_j"] += Ep
        tot["ma_energy_j"] += Ema
        tot["transmit_energy_j"] += Ecom
        sec_b += rs_b * dt
        sec_w += rs_w * dt
        max_wmb = max(max_wmb, r_e_w - r_e_b)
    Etot = tot["propulsion_energy_j"] + tot["ma_energy_j"] + tot["transmit_energy_j"]
    totals = dict(tot)
    totals.update({
        "total_energy_j": Etot,
        "secrecy_bound_bit_per_hz": sec_b,
        "secrecy_worst_bit_per_hz": sec_w,
        "see_bound_bit_per_hz_per_j": sec_b / Etot,
        "see_worst_bit_per_hz_per_j": sec_w / Etot,
        "max_worst_minus_bound_bps_per_hz": max_wmb,
    })
    return {"valid": not violations, "violations": violations, "slots": slots,
            "totals": totals, "reference_diagnostics": diag}


# ---------------------------------------------------------------------------
# Plan generation
# ---------------------------------------------------------------------------


def make_plan(sc, seed, beam="zero", path="straight", angles="random"):
    rng = np.random.default_rng(seed)
    N, dt = sc.N, sc.dt
    s = np.arange(N + 1) / N
    base = sc.qI[None, :] + s[:, None] * (sc.qF - sc.qI)[None, :]
    base[:, 2] = sc.HJ
    lim = 0.95 * sc.Vmax * dt
    if np.max(np.linalg.norm(np.diff(base, axis=0), axis=1)) > lim:
        raise SystemExit("scenario: even the straight path exceeds 0.95 V_max dt")
    q = base.copy()
    if path == "curved":
        L = sc.qF[:2] - sc.qI[:2]
        Lh = np.linalg.norm(L)
        e = L / Lh
        nrm = np.array([-e[1], e[0]])
        rel = sc.qe[:2] - sc.qI[:2]
        off = float(rel @ nrm)
        if abs(off) < 1e-9:
            off = sc.eps
        se = float(np.clip((rel @ e) / Lh, 0.05, 0.95))
        amp = off * rng.uniform(0.6, 1.0)
        if se >= 0.5:
            p = max(1.0, math.log(0.5) / math.log(se))
            bump = np.sin(math.pi * s ** p)
        else:
            p = max(1.0, math.log(0.5) / math.log(1.0 - se))
            bump = np.sin(math.pi * (1.0 - (1.0 - s) ** p))
        bump[0] = bump[-1] = 0.0
        for _ in range(200):
            q = base.copy()
            q[:, 0:2] += amp * bump[:, None] * nrm[None, :]
            if np.max(np.linalg.norm(np.diff(q, axis=0), axis=1)) <= lim:
                break
            amp *= 0.9
    q[0] = sc.qI
    q[N] = sc.qF
    q[1:N, 2] = sc.HJ

    phi = np.zeros((N + 1, 3))
    phi[0] = sc.phi0
    box = HALF_PI - 1e-3
    mx = min(0.9 * sc.omega_x * dt, 1.0)
    mz = min(0.9 * sc.omega_z * dt, 1.0)
    for n in range(1, N + 1):
        prev = phi[n - 1].copy()
        if angles == "eve":
            tgt = eve_oriented_angles(q[n], sc.qe)
            dx = np.clip(tgt[0] - prev[0], -0.95 * sc.omega_x * dt, 0.95 * sc.omega_x * dt)
            dz = np.clip(tgt[2] - prev[2], -0.95 * sc.omega_z * dt, 0.95 * sc.omega_z * dt)
            if rng.random() < 0.15:
                dx = dz = 0.0
        else:
            u = rng.random()
            dx = rng.uniform(-mx, mx)
            dz = rng.uniform(-mz, mz)
            if u < 0.2:
                dx = dz = 0.0
            elif u < 0.35:
                dz = 0.0
            elif u < 0.5:
                dx = 0.0
        phi[n, 0] = float(np.clip(prev[0] + dx, -box, box)) if dx != 0.0 else prev[0]
        phi[n, 2] = float(np.clip(prev[2] + dz, -box, box)) if dz != 0.0 else prev[2]
        phi[n, 1] = 0.0

    w = np.zeros((N + 1, sc.K), dtype=complex)
    if beam == "random":
        zero_slots = set((rng.choice(N, size=min(3, N), replace=False) + 1).tolist())
        for n in range(1, N + 1):
            g = rng.standard_normal(sc.K) + 1j * rng.standard_normal(sc.K)
            g *= rng.uniform(0.0, 1.0) / np.linalg.norm(g)
            if n not in zero_slots:
                w[n] = g
    elif beam == "eve":
        # jam the nominal eve (MRT) with a zero-forcing null toward the user
        for n in range(1, N + 1):
            U = orientation(phi[n])
            ge = ma_response(sc, q[n], U, sc.qe)
            gu = ma_response(sc, q[n], U, sc.qu)
            x = ge - gu * (np.vdot(gu, ge) / np.vdot(gu, gu))
            nx = np.linalg.norm(x)
            if nx > 1e-9:
                w[n] = x / nx * rng.uniform(0.3, 0.999)
    elif beam != "zero":
        raise SystemExit("unknown --beam %s" % beam)
    t = np.arange(N + 1) * dt
    return Plan(np.arange(N + 1), t, q, phi, w)


# ---------------------------------------------------------------------------
# Comparison
# ---------------------------------------------------------------------------

REL_KEYS = ["t_s", "speed_mps", "propulsion_power_w", "propulsion_energy_j",
            "rate_user_bps_per_hz", "rate_eve_bound_bps_per_hz",
            "secrecy_rate_bound_bps_per_hz", "ma_rotation_time_s", "ma_energy_j",
            "transmit_energy_j"]
WORST_KEYS = ["rate_eve_worst_bps_per_hz", "secrecy_rate_worst_bps_per_hz"]
TOT_REL_KEYS = ["propulsion_energy_j", "ma_energy_j", "transmit_energy_j", "total_energy_j",
                "secrecy_bound_bit_per_hz", "see_bound_bit_per_hz_per_j"]
REL_TOL = 1e-9
ABS_FLOOR = 1e-12
WORST_TOL = 1e-4
POS_RATE_TOL = 1e-6


def compare(expected, actual, scenario_path=None, plan_path=None):
    mism = []
    worst = {}

    def chk(key, slot, e, a, tol_abs, kind):
        if not isinstance(a, (int, float)) or isinstance(a, bool) or a is None or not math.isfinite(a):
            mism.append((key, slot, e, a, "missing or non-numeric"))
            return
        dev = abs(e - a)
        frac = dev / max(tol_abs, 1e-300)
        if key not in worst or frac > worst[key][0]:
            worst[key] = (frac, dev, slot)
        if dev > tol_abs:
            mism.append((key, slot, e, a, "|diff| = %.3g > tol %.3g" % (dev, tol_abs)))

    if bool(expected.get("valid")) != bool(actual.get("valid")):
        mism.append(("valid", "-", expected.get("valid"), actual.get("valid"), "validity differs"))
    have_slots = "slots" in expected and "slots" in actual and expected["slots"] is not None
    if expected.get("valid") and "slots" not in actual:
        mism.append(("slots", "-", "present", "missing", ""))
    if have_slots:
        es = {s["n"]: s for s in expected["slots"]}
        as_ = {s.get("n"): s for s in actual["slots"]}
        if sorted(es) != sorted(k for k in as_ if k is not None):
            mism.append(("slots.n", "-", sorted(es), sorted(k for k in as_ if k is not None), "slot sets differ"))
        sc = plan = None
        inputs = expected.get("reference_inputs")
        if scenario_path:
            sc = load_scenario(scenario_path)
        elif inputs:
            sc = Scenario(inputs["scenario"])
        if sc is not None:
            if plan_path:
                plan, _ = read_plan(plan_path, sc)
            elif inputs:
                rows = np.array(inputs["plan"]["rows"], dtype=float)
                plan = Plan(rows[:, 0].astype(int), rows[:, 1], rows[:, 2:5], rows[:, 5:8],
                            rows[:, 8::2] + 1j * rows[:, 9::2])
        for n in sorted(es):
            e = es[n]
            a = as_.get(n)
            if a is None:
                continue
            for k in REL_KEYS:
                if k not in a:
                    mism.append((k, n, e[k], None, "missing"))
                    continue
                chk(k, n, e[k], a[k], max(REL_TOL * abs(e[k]), ABS_FLOOR), "rel")
            for k in WORST_KEYS:
                if k not in a:
                    mism.append((k, n, e[k], None, "missing"))
                    continue
                chk(k, n, e[k], a[k], WORST_TOL, "worst")
            pos = a.get("worst_eve_position_m")
            if not (isinstance(pos, list) and len(pos) == 3):
                mism.append(("worst_eve_position_m", n, e["worst_eve_position_m"], pos, "missing/malformed"))
            elif sc is not None and plan is not None:
                rr = math.hypot(pos[0] - sc.qe[0], pos[1] - sc.qe[1])
                if rr > sc.eps + 1e-9 or abs(pos[2]) > 1e-9:
                    mism.append(("worst_eve_position_m", n, "in disk", pos,
                                 "outside disk: |xy - qe| = %.12g, z = %.3g" % (rr, pos[2])))
                else:
                    r_at = eve_rate_at(sc, plan, n, pos)
                    aw = a.get("rate_eve_worst_bps_per_hz")
                    if isinstance(aw, (int, float)):
                        chk("rate_at_reported_position", n, r_at, aw, POS_RATE_TOL, "pos")
    et, at = expected.get("totals"), actual.get("totals")
    if have_slots and et is not None:
        if at is None:
            mism.append(("totals", "-", "present", "missing", ""))
        else:
            # worst-case totals: 1e-4 bit/s/Hz per slot, times dt, over the slots where
            # either side has a positive worst-case secrecy rate ([.]^+ is 1-Lipschitz)
            dt = expected["slots"][0]["t_s"] if expected["slots"] else 0.0
            npos = 0
            for n in es:
                av = as_.get(n, {}).get("secrecy_rate_worst_bps_per_hz", 0.0)
                av = av if isinstance(av, (int, float)) else 0.0
                if es[n]["secrecy_rate_worst_bps_per_hz"] > 0 or av > 0:
                    npos += 1
            T = npos * dt
            for k in TOT_REL_KEYS:
                if k not in at:
                    mism.append((k, "totals", et[k], None, "missing"))
                    continue
                chk(k, "totals", et[k], at[k], max(REL_TOL * abs(et[k]), ABS_FLOOR), "rel")
            tol_sec = WORST_TOL * T + REL_TOL * abs(et["secrecy_worst_bit_per_hz"])
            tol_see = WORST_TOL * T / et["total_energy_j"] + REL_TOL * abs(et["see_worst_bit_per_hz_per_j"])
            for k, tl in (("secrecy_worst_bit_per_hz", tol_sec), ("see_worst_bit_per_hz_per_j", tol_see),
                          ("max_worst_minus_bound_bps_per_hz",
                           WORST_TOL + REL_TOL * abs(et["max_worst_minus_bound_bps_per_hz"]))):
                if k not in at:
                    mism.append((k, "totals", et[k], None, "missing"))
                    continue
                chk(k, "totals", et[k], at[k], tl, "worst")
    if have_slots and at is not None:
        mism += consistency(actual)
    return mism, worst


def consistency(doc):
    """Internal consistency of one evaluator's JSON (totals vs slots)."""
    out = []

    def close(key, slot, a, b, scale=0.0):
        try:
            if abs(a - b) > max(REL_TOL * max(abs(a), abs(b), scale), ABS_FLOOR):
                out.append(("consistency:" + key, slot, b, a, "|diff| = %.3g" % abs(a - b)))
        except TypeError:
            out.append(("consistency:" + key, slot, b, a, "non-numeric"))

    sl = doc["slots"]
    tt = doc["totals"]
    if not sl:
        return out
    try:
        dt = sl[0]["t_s"] / sl[0]["n"]
        for x in sl:
            for kind in ("worst", "bound"):
                ru, re_ = x["rate_user_bps_per_hz"], x["rate_eve_%s_bps_per_hz" % kind]
                close("secrecy_rate_%s = max(0, r_u - r_e_%s)" % (kind, kind), x["n"],
                      x["secrecy_rate_%s_bps_per_hz" % kind], max(0.0, ru - re_), max(abs(ru), abs(re_)))
        for k in ("propulsion_energy_j", "ma_energy_j", "transmit_energy_j"):
            close("totals." + k + " = sum of slots", "totals", tt[k], sum(x[k] for x in sl))
        E = tt["propulsion_energy_j"] + tt["ma_energy_j"] + tt["transmit_energy_j"]
        close("total_energy_j = sum of parts", "totals", tt["total_energy_j"], E)
        for kind in ("bound", "worst"):
            sec = sum(x["secrecy_rate_%s_bps_per_hz" % kind] for x in sl) * dt
            close("secrecy_%s = sum r_sec dt" % kind, "totals", tt["secrecy_%s_bit_per_hz" % kind], sec)
            close("see_%s = secrecy / energy" % kind, "totals", tt["see_%s_bit_per_hz_per_j" % kind],
                  tt["secrecy_%s_bit_per_hz" % kind] / tt["total_energy_j"])
        close("max_worst_minus_bound = max over slots", "totals", tt["max_worst_minus_bound_bps_per_hz"],
              max(x["rate_eve_worst_bps_per_hz"] - x["rate_eve_bound_bps_per_hz"] for x in sl))
    except (KeyError, TypeError, ZeroDivisionError) as exc:
        out.append(("consistency", "-", None, None, "cannot check: %r" % exc))
    return out


# ---------------------------------------------------------------------------
# Brute-force validation of the worst-case search
# ---------------------------------------------------------------------------


def brute_force(field, h, chunk=400000, top=2000, hints=(), hint_half=0.1, hint_h=1e-3):
    """Dense Cartesian grid over the disk (spacing h), plus the circle at the
    same arc spacing; then an independent local refinement of the best grid
    points (nested fine grids, no projection tricks shared with worst_case)."""
    sc = field.sc
    c0 = sc.qe[:2]
    eps = sc.eps
    g = np.arange(-eps, eps + 0.5 * h, h)
    best = []
    gy = g
    rows_per = max(1, chunk // len(gy))
    raw_best = -np.inf
    raw_pos = None
    for i0 in range(0, len(g), rows_per):
        gx = g[i0:i0 + rows_per]
        X, Y = np.meshgrid(gx, gy, indexing="ij")
        pts = np.stack([X.ravel(), Y.ravel()], axis=1)
        pts = pts[np.hypot(pts[:, 0], pts[:, 1]) <= eps] + c0
        if not len(pts):
            continue
        F = field.F(pts)
        k = np.argsort(-F)[:top]
        best.append((F[k], pts[k]))
        j = int(np.argmax(F))
        if F[j] > raw_best:
            raw_best, raw_pos = float(F[j]), pts[j]
    nc = int(2 * math.pi * eps / h)
    th = np.arange(nc) * 2 * math.pi / nc
    cp = np.stack([c0[0] + eps * np.cos(th), c0[1] + eps * np.sin(th)], axis=1)
    Fc = field.F(cp)
    k = np.argsort(-Fc)[:top]
    best.append((Fc[k], cp[k]))
    if Fc.max() > raw_best:
        raw_best, raw_pos = float(Fc.max()), cp[int(np.argmax(Fc))]
    for hp in hints:
        gg = np.arange(-hint_half, hint_half + 0.5 * hint_h, hint_h)
        X, Y = np.meshgrid(gg, gg, indexing="ij")
        p = np.stack([X.ravel(), Y.ravel()], axis=1) + np.asarray(hp)[:2]
        p = p[np.hypot(p[:, 0] - c0[0], p[:, 1] - c0[1]) <= eps]
        if len(p):
            F = field.F(p)
            k = np.argsort(-F)[:top]
            best.append((F[k], p[k]))
            if F.max() > raw_best:
                raw_best, raw_pos = float(F.max()), p[int(np.argmax(F))]
    Fall = np.concatenate([b[0] for b in best])
    Pall = np.vstack([b[1] for b in best])
    k = np.argsort(-Fall)[:top]
    # independent refinement: nested 21x21 grids, clipped to the disk by rejection
    ref_best, ref_pos = raw_best, raw_pos
    seeds = []
    for i in k:
        if all(np.linalg.norm(Pall[i] - s_) > 2 * h for s_ in seeds):
            seeds.append(Pall[i])
        if len(seeds) >= 30:
            break
    for s_ in seeds:
        c = s_.copy()
        fc = field.F1(c)
        hh = 2 * h
        while hh > 1e-9:
            gg = np.linspace(-hh, hh, 21)
            X, Y = np.meshgrid(gg, gg, indexing="ij")
            p = np.stack([X.ravel(), Y.ravel()], axis=1) + c
            inside = np.hypot(p[:, 0] - c0[0], p[:, 1] - c0[1]) <= eps
            # points outside the disk are replaced by their radial projection
            d = p[~inside] - c0
            p[~inside] = c0 + d * (eps / np.hypot(d[:, 0], d[:, 1]))[:, None]
            F = field.F(p)
            j = int(np.argmax(F))
            if F[j] > fc:
                c, fc = p[j], float(F[j])
                if abs(X.ravel()[j]) == hh or abs(Y.ravel()[j]) == hh:
                    continue
            hh *= 0.25
        if fc > ref_best:
            ref_best, ref_pos = fc, c
    return raw_best, raw_pos, ref_best, ref_pos


# ---------------------------------------------------------------------------
# CLI
# ---------------------------------------------------------------------------


def cmd_make_plan(args):
    sc = load_scenario(args.scenario)
    plan = make_plan(sc, args.seed, beam=args.beam, path=args.path, angles=args.angles)
    viol = check_validity(sc, plan)
    if viol:
        for v in viol:
            print("make-plan produced an invalid plan: " + v, file=sys.stderr)
        return 2
    write_plan(args.out, sc, plan)
    # round trip check
    plan2, probs = read_plan(args.out, sc)
    if probs or check_validity(sc, plan2):
        print("make-plan: round trip failed: %s" % (probs or check_validity(sc, plan2)), file=sys.stderr)
        return 2
    return 0


def cmd_evaluate(args):
    sc = load_scenario(args.scenario)
    t0 = time.time()
    plan, probs = read_plan(args.plan, sc)
    if plan is None:
        out = {"valid": False, "violations": probs}
    else:
        viol = probs + check_validity(sc, plan)
        for v in viol:
            print("invalid plan: " + v, file=sys.stderr)
        log = (lambda m: print(m, file=sys.stderr)) if args.verbose else None
        out = evaluate(sc, plan, viol, log=log)
        with open(args.plan, newline="") as fh:
            rows = [r for r in csv.reader(line for line in fh if not line.startswith("#")) if r][1:]
        out["reference_inputs"] = {"scenario": sc.raw,
                                   "plan": {"rows": [[float(c) for c in r] for r in rows]}}
    out["reference_seconds"] = time.time() - t0
    with open(args.out, "w") as fh:
        json.dump(out, fh, indent=1)
    return 0 if out["valid"] else 3


def cmd_compare(args):
    with open(args.expected) as fh:
        expected = json.load(fh)
    with open(args.actual) as fh:
        actual = json.load(fh)
    mism, worst = compare(expected, actual, args.scenario, args.plan)
    for key, slot, e, a, why in mism:
        print("MISMATCH %-34s slot %-6s expected %-24r actual %-24r %s" % (key, slot, e, a, why))
    parts = sorted(worst.items(), key=lambda kv: -kv[1][0])[:4]
    summ = "; ".join("%s slot %s |diff| %.3g (%.2g of tol)" % (k, v[2], v[1], v[0]) for k, v in parts)
    print("compare: %s: %d mismatch(es); largest deviations: %s"
          % ("FAIL" if mism else "OK", len(mism), summ or "none"))
    return 1 if mism else 0


def cmd_brute(args):
    sc = load_scenario(args.scenario)
    plan, probs = read_plan(args.plan, sc)
    if plan is None:
        print(probs)
        return 2
    slots = [int(s) for s in args.slots.split(",")]
    worst_dev = 0.0
    for n in slots:
        field = slot_field(sc, plan, n)
        t0 = time.time()
        wr = worst_case(field)
        t1 = time.time()
        bfield = slot_field(sc, plan, n)
        raw, rpos, ref, fpos = brute_force(bfield, args.h)
        t2 = time.time()
        dev = ref - wr.value
        worst_dev = max(worst_dev, dev, raw - wr.value)
        print("slot %2d |w|=%.3f: search %.10f at (%.5f,%.5f) [%.2fs, %d evals] | grid h=%.3g raw %.10f"
              " (search-raw %+.2e) refined %.10f at (%.5f,%.5f) (refined-search %+.2e) [%.1fs]"
              % (n, np.linalg.norm(plan.w[n]), wr.value, wr.pos[0], wr.pos[1], t1 - t0, wr.stats["evals"],
                 args.h, raw, wr.value - raw, ref, fpos[0], fpos[1], dev, t2 - t1))
        sys.stdout.flush()
    print("brute: largest amount by which the brute force beat the search: %.3e" % worst_dev)
    return 0 if worst_dev <= 1e-6 else 1


def stress_cases(sc, seed=0):
    """Adversarial slots: unit-norm jamming beams with zeros planted at chosen
    ground points (on, just outside, just inside the circle; close pairs)."""
    rng = np.random.default_rng(seed)
    c0 = sc.qe[:2]
    eps = sc.eps
    # the point of largest BS signal (w = 0 worst case): needles there win
    f0 = EveField(sc, np.array([c0[0], c0[1], sc.HJ]), np.zeros(3), np.zeros(sc.K))
    pS = worst_case(f0).pos[:2]
    thB = math.atan2(pS[1] - c0[1], pS[0] - c0[0])
    rS = math.hypot(pS[0] - c0[0], pS[1] - c0[1])
    inS = c0 + (rS - 2.0) * np.array([math.cos(thB), math.sin(thB)])

    def on_circle(th, dr):
        return c0 + (eps + dr) * np.array([math.cos(th), math.sin(th)])
    plants = [
        ("zero 5 mm outside", [on_circle(thB + 0.01, 5e-3)]),
        ("zero 2 cm outside", [on_circle(thB - 0.01, 2e-2)]),
        ("zero 1 mm inside", [on_circle(thB + 0.02, -1e-3)]),
        ("zero exactly on circle", [on_circle(thB - 0.02, 0.0)]),
        ("zero 20 cm outside", [on_circle(thB, 0.2)]),
        ("pair 3 cm apart", [inS, inS + [0.03, 0.0]]),
        ("pair 30 cm apart", [inS, inS + [0.0, 0.3]]),
        ("pair across circle 1 cm", [on_circle(thB, 5e-3), on_circle(thB, -5e-3)]),
        ("zero at centre", [c0.copy()]),
        ("no planted zero", []),
        ("zeros outside and inside", [on_circle(thB + 0.005, 3e-3), inS]),
        ("three close zeros", [inS, inS + [0.05, 0.0], inS + [0.0, 0.05]]),
    ]
    jpos = [np.array([150.0, 100.0, sc.HJ]), np.array([100.0, 60.0, sc.HJ]),
            np.array([-50.0, 0.0, sc.HJ]), np.array([230.0, 40.0, sc.HJ])]
    cases = []
    for i, (name, zs) in enumerate(plants):
        qJ = jpos[i % len(jpos)]
        if i % 2 == 0:
            phi = eve_oriented_angles(qJ, sc.qe)
        else:
            phi = np.array([rng.uniform(-1.4, 1.4), 0.0, rng.uniform(-1.4, 1.4)])
        U = orientation(phi)
        w = rng.standard_normal(sc.K) + 1j * rng.standard_normal(sc.K)
        G = [ma_response(sc, qJ, U, np.array([z[0], z[1], 0.0])) for z in zs]
        # make w orthogonal to every g(z): g(z)^H w = 0
        Q = []
        for g_ in G:
            v = g_.copy()
            for qv in Q:
                v -= qv * np.vdot(qv, v)
            Q.append(v / np.linalg.norm(v))
        for qv in Q:
            w -= qv * np.vdot(qv, w)
        w /= np.linalg.norm(w)
        cases.append((name, qJ, phi, w, zs))
    return cases


def random_cases(sc, count, seed=0):
    """Random slots: UAV anywhere within 150 m of the eve, random angles in
    the box, complex Gaussian beam of random norm in [0, 1] (a third at 1)."""
    rng = np.random.default_rng(seed)
    out = []
    for i in range(count):
        qJ = np.array([sc.qe[0] + rng.uniform(-150, 150), sc.qe[1] + rng.uniform(-150, 150), sc.HJ])
        phi = np.array([rng.uniform(-HALF_PI, HALF_PI), 0.0, rng.uniform(-HALF_PI, HALF_PI)])
        w = rng.standard_normal(sc.K) + 1j * rng.standard_normal(sc.K)
        w *= (1.0 if i % 3 == 0 else rng.uniform(0, 1)) / np.linalg.norm(w)
        out.append(("random %d" % i, qJ, phi, w, []))
    return out


def cmd_stress(args):
    sc = load_scenario(args.scenario)
    worst_dev = 0.0
    cases = random_cases(sc, args.random, args.seed) if args.random else stress_cases(sc, args.seed)
    t_search = 0.0
    for name, qJ, phi, w, zs in cases:
        f = EveField(sc, qJ, phi, w)
        t0 = time.time()
        wr = worst_case(f)
        t1 = time.time()
        t_search += t1 - t0
        bf = EveField(sc, qJ, phi, w)
        raw, rpos, ref, fpos = brute_force(bf, args.h, hints=zs)
        t2 = time.time()
        res_planted = [abs(np.vdot(ma_response(sc, qJ, orientation(phi), np.array([z[0], z[1], 0.0])), w))
                       for z in zs]
        worst_dev = max(worst_dev, ref - wr.value, raw - wr.value)
        print("%-28s search %.10f at (%.5f,%.5f) r=%.6f [%.2fs] | brute raw %.10f refined %.10f "
              "(refined-search %+.2e) [%.1fs] |a(planted)|=%s"
              % (name, wr.value, wr.pos[0], wr.pos[1], math.hypot(wr.pos[0] - sc.qe[0], wr.pos[1] - sc.qe[1]),
                 t1 - t0, raw, ref, ref - wr.value, t2 - t1, ["%.1e" % x for x in res_planted]))
        sys.stdout.flush()
    print("stress: %d cases, search %.2f s in all; largest amount by which the brute force beat "
          "the search: %.3e" % (len(cases), t_search, worst_dev))
    return 0 if worst_dev <= 1e-6 else 1


def cmd_selftest(args):
    sc = load_scenario(args.scenario)
    ok = True
    # eve-oriented angles point the boresight (local +z) at the target
    rng = np.random.default_rng(0)
    for _ in range(200):
        qJ = np.array([rng.uniform(-200, 300), rng.uniform(-200, 300), sc.HJ])
        tgt = np.array([rng.uniform(-200, 300), rng.uniform(-200, 300), 0.0])
        ph = eve_oriented_angles(qJ, tgt)
        U = orientation(ph)
        d = (tgt - qJ) / np.linalg.norm(tgt - qJ)
        u = U.T @ d
        if np.linalg.norm(u - [0, 0, 1]) > 1e-12 or abs(ph[0]) > HALF_PI or abs(ph[2]) > HALF_PI:
            ok = False
            print("eve-oriented angles fail", qJ, tgt, ph, u)
            break
    # phi = 0: array faces down
    U0 = orientation([0, 0, 0])
    ok &= np.allclose(U0 @ [0, 0, 1], [0, 0, -1]) and np.allclose(U0 @ [0, 1, 0], [0, -1, 0])
    # MRT gain = N_B
    ok &= abs(abs(np.vdot(bs_response(sc, sc.qu), sc.wB)) ** 2 - sc.NB) < 1e-12
    # vectorised field equals direct formula
    plan = make_plan(sc, 7, beam="random", path="curved")
    for n in (1, 5, 17):
        f = slot_field(sc, plan, n)
        pts = sc.qe[:2] + rng.uniform(-35, 35, size=(50, 2))
        Fv = f.F(pts)
        Fd = np.array([eve_rate_at(sc, plan, n, p) for p in pts])
        if np.max(np.abs(Fv - Fd)) > 1e-12:
            ok = False
            print("vectorised vs direct mismatch", np.max(np.abs(Fv - Fd)))
        # upper bound really bounds (random sample in balls)
        for r in (2.0, 0.7, 0.05):
            F0, aa, bb, gg = f.parts(pts, grad=True)
            ub1, dev1 = f.upper_bound(pts, r, aa, bb)
            ub2, dev2 = f.upper_bound(pts, r, aa, bb, gg)
            # finite-difference check of the analytic |grad a|
            e = 1e-6
            a_px = f.parts(pts + [e, 0], grad=False)[1]
            for i in range(len(pts)):
                ang = rng.uniform(0, 2 * np.pi, 400)
                rad = r * np.sqrt(rng.uniform(0, 1, 400))
                pp = pts[i] + np.stack([rad * np.cos(ang), rad * np.sin(ang)], axis=1)
                Fp, ap, _ = f.parts(pp)
                if np.max(Fp) > min(ub1[i], ub2[i]) + 1e-12 or np.min(ap) < aa[i] - max(dev1[i], dev2[i]) - 1e-12 \
                        or np.min(ap) < aa[i] - dev2[i] - 1e-12:
                    ok = False
                    print("upper bound violated", n, i, r)
                    break
            if np.any(np.abs(a_px - aa) / e > gg * (1 + 1e-4) + 1e-9):
                ok = False
                print("|d|a|/dx| exceeds |grad a|", n)
    print("selftest:", "OK" if ok else "FAIL")
    return 0 if ok else 1


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("make-plan", help="write a valid plan CSV")
    p.add_argument("--scenario", required=True)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", required=True)
    p.add_argument("--beam", choices=["zero", "random", "eve"], default="zero")
    p.add_argument("--path", choices=["straight", "curved"], default="straight")
    p.add_argument("--angles", choices=["random", "eve"], default="random")
    p.set_defaults(func=cmd_make_plan)
    p = sub.add_parser("evaluate", help="evaluate a plan, write JSON")
    p.add_argument("--scenario", required=True)
    p.add_argument("--plan", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--verbose", action="store_true")
    p.set_defaults(func=cmd_evaluate)
    p = sub.add_parser("compare", help="compare expected (reference) and actual JSON")
    p.add_argument("--expected", required=True)
    p.add_argument("--actual", required=True)
    p.add_argument("--scenario", help="override the scenario embedded in the expected JSON")
    p.add_argument("--plan", help="override the plan embedded in the expected JSON")
    p.set_defaults(func=cmd_compare)
    p = sub.add_parser("brute", help="check the worst-case search against a dense grid")
    p.add_argument("--scenario", required=True)
    p.add_argument("--plan", required=True)
    p.add_argument("--slots", default="1,10,20,30,40")
    p.add_argument("--h", type=float, default=0.05, help="grid spacing, m")
    p.set_defaults(func=cmd_brute)
    p = sub.add_parser("stress", help="adversarial worst-case slots vs brute force")
    p.add_argument("--scenario", required=True)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--h", type=float, default=0.02, help="grid spacing, m")
    p.add_argument("--random", type=int, default=0, help="run this many random slots instead")
    p.set_defaults(func=cmd_stress)
    p = sub.add_parser("selftest", help="internal consistency checks")
    p.add_argument("--scenario", required=True)
    p.set_defaults(func=cmd_selftest)
    args = ap.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
