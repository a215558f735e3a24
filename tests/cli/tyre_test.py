#!/usr/bin/env python3
"""kcsteer tyre: Magic Formula property files (TAP).

usage: tyre_test.py KCSTEER SOURCE_ROOT

1. An independent implementation of the published MF 5.2 (PAC2002) and MF 6.1 steady-state
   equations (Pacejka, "Tyre and Vehicle Dynamics", 3rd ed., ch. 4; the MFeval forms of the
   aligning moment), written here from the equations and reading the .tir itself, compared
   with `kcsteer tyre --format json` on a grid of load, slip angle, camber and slip to 1e-9
   relative: Fy0, Mz0, trail, Mzr, Fx0, Gxa, Gyk and the characteristic values.
2. A .tir whose only non-zero lateral coefficients are PDY1, PCY1, PKY1, PKY2 against the
   closed form Fy = D sin(C atan(B alpha)), Kya = PKY1 Fz0 sin(2 atan(Fz/(PKY2 Fz0))).
3. The public files' values computed by hand from their coefficients (in ../shared/tir,
   skipped with a reason when absent), and the mm/kN copy equal to the SI file.
4. tests/data/bad-tir/*.tir: the exact diagnostics in *.err and the exit status (1 for an
   error, 0 when the file only has warnings: names starting warn-).
"""
import json
import math
import os
import re
import shlex
import subprocess
import sys
import tempfile
import tap
from tap import check

EXE = None
ROOT = None


def ok(cond, name, diag=""):
    check(name, cond, diag)


def run(*args, cwd=None):
    cmd = shlex.split(os.environ.get("KCS_WRAP", "")) + [EXE, *args]
    return subprocess.run(cmd, cwd=cwd or ROOT, stdin=subprocess.DEVNULL, capture_output=True,
                          timeout=120)


# ---------------------------------------------------------------- an independent .tir reader
def read_tir(path):
    """{SECTION: {KEY: value}} with numbers as float and strings upper-case."""
    out, sec = {}, None
    with open(path, encoding="latin-1") as f:
        for raw in f:
            line = re.split(r"[$!]", raw.rstrip("\r\n"), maxsplit=1)[0].strip()
            m = re.match(r"^\[(\w+)\]", line)
            if m:
                sec = m.group(1).upper()
                out.setdefault(sec, {})
                continue
            m = re.match(r"^(\w+)\s*=\s*(.+)$", line)
            if not m or sec is None:
                continue
            v = m.group(2).strip()
            if v[0] in "'\"":
                out[sec][m.group(1).upper()] = v.strip("'\"").upper()
            else:
                try:
                    out[sec][m.group(1).upper()] = float(v)
                except ValueError:
                    out[sec][m.group(1).upper()] = v.upper()
    return out


UNIT = {"LENGTH": {"METER": 1.0, "MM": 1e-3}, "FORCE": {"NEWTON": 1.0, "KN": 1e3}}


class Tyre:
    """The coefficients of one file, SI, with defaults for the absent ones."""

    def __init__(self, path):
        t = read_tir(path)
        self.sec = t
        units = t.get("UNITS", {})
        L = UNIT["LENGTH"][units.get("LENGTH", "METER")]
        F = UNIT["FORCE"][units.get("FORCE", "NEWTON")]
        model = t.get("MODEL", {})
        fit = model.get("FITTYP")
        self.v61 = fit in (61.0, 62.0)
        flat = {}
        for s in ("SCALING_COEFFICIENTS", "LONGITUDINAL_COEFFICIENTS", "LATERAL_COEFFICIENTS",
                  "ALIGNING_COEFFICIENTS"):
            flat.update(t.get(s, {}))
        self.c = flat
        self.Fz0 = t["VERTICAL"]["FNOMIN"] * F
        self.R0 = t["DIMENSION"]["UNLOADED_RADIUS"] * L
        op = t.get("OPERATING_CONDITIONS", {})
        self.p0 = op.get("NOMPRES", 0.0) * F / (L * L)
        self.p = op.get("INFLPRES", op.get("NOMPRES", 0.0)) * F / (L * L)

    def k(self, name):
        if name in self.c:
            return self.c[name]
        if name.startswith("L") and name != "LMUV":
            return 1.0          # scaling factors
        return 2.0 if name == "PKY4" else 0.0


def sign(x):
    return (x > 0) - (x < 0)


def mf(B, C, E, x):
    return math.sin(C * math.atan(B * x - E * (B * x - math.atan(B * x))))


def mf_c(B, C, E, x):
    return math.cos(C * math.atan(B * x - E * (B * x - math.atan(B * x))))


def div(a, b):
    return a / b if b != 0 else 0.0


def lat(t, Fz, alpha, gamma):
    """Pure lateral force and its parts (MF 5.2: alpha, gamma*LGAY; MF 6.1: tan, sin)."""
    q = t.k
    Fz0p = t.Fz0 * q("LFZO")
    dfz = (Fz - Fz0p) / Fz0p
    if t.v61:
        dpi = (t.p - t.p0) / t.p0 if t.p0 > 0 else 0.0
        a, g = math.tan(alpha), math.sin(gamma)
        Kya = (q("PKY1") * Fz0p * (1 + q("PPY1") * dpi) * (1 - q("PKY3") * abs(g))
               * math.sin(q("PKY4") * math.atan((Fz / Fz0p) / ((q("PKY2") + q("PKY5") * g ** 2)
                                                              * (1 + q("PPY2") * dpi))))
               * q("LKY"))
        Kyg0 = Fz * (q("PKY6") + q("PKY7") * dfz) * (1 + q("PPY5") * dpi) * q("LKYC")
        SVyg = Fz * (q("PVY3") + q("PVY4") * dfz) * g * q("LKYC") * q("LMUY")
        SHy = (q("PHY1") + q("PHY2") * dfz) * q("LHY") + div(Kyg0 * g - SVyg, Kya)
        SVy = Fz * (q("PVY1") + q("PVY2") * dfz) * q("LVY") * q("LMUY") + SVyg
        mu = ((q("PDY1") + q("PDY2") * dfz) * (1 + q("PPY3") * dpi + q("PPY4") * dpi ** 2)
              * (1 - q("PDY3") * g ** 2) * q("LMUY"))
        ay = a + SHy
        E = (q("PEY1") + q("PEY2") * dfz) * (1 + q("PEY5") * g ** 2
                                            - (q("PEY3") + q("PEY4") * g) * sign(ay)) * q("LEY")
    else:
        dpi, a, g = 0.0, alpha, gamma * q("LGAY")
        Kya = (q("PKY1") * Fz0p * math.sin(2 * math.atan(Fz / (q("PKY2") * Fz0p)))
               * (1 - q("PKY3") * abs(g)) * q("LKY"))
        SHy = (q("PHY1") + q("PHY2") * dfz) * q("LHY") + q("PHY3") * g
        SVy = Fz * ((q("PVY1") + q("PVY2") * dfz) * q("LVY") + (q("PVY3") + q("PVY4") * dfz) * g) \
            * q("LMUY")
        mu = (q("PDY1") + q("PDY2") * dfz) * (1 - q("PDY3") * g ** 2) * q("LMUY")
        ay = a + SHy
        E = (q("PEY1") + q("PEY2") * dfz) * (1 - (q("PEY3") + q("PEY4") * g) * sign(ay)) * q("LEY")
    E = min(E, 1.0)
    C = q("PCY1") * q("LCY")
    D = mu * Fz
    B = div(Kya, C * D)
    return dict(Fy=D * mf(B, C, E, ay) + SVy, Kya=Kya, SHy=SHy, SVy=SVy, B=B, C=C, mu=mu,
                dfz=dfz, dpi=dpi, a=a, g=g, Fz0p=Fz0p)


def mz(t, Fz, alpha, gamma):
    q = t.k
    L = lat(t, Fz, alpha, gamma)
    dfz, dpi, a = L["dfz"], L["dpi"], L["a"]
    gz = math.sin(gamma) if t.v61 else gamma * q("LGAZ")
    SHt = q("QHZ1") + q("QHZ2") * dfz + (q("QHZ3") + q("QHZ4") * dfz) * gz
    at = a + SHt
    Bt = ((q("QBZ1") + q("QBZ2") * dfz + q("QBZ3") * dfz ** 2)
          * (1 + q("QBZ4") * gz + q("QBZ5") * abs(gz)) * q("LKY") / q("LMUY"))
    Ct = q("QCZ1")
    Dt = (Fz * (t.R0 / L["Fz0p"]) * (q("QDZ1") + q("QDZ2") * dfz) * (1 - q("PPZ1") * dpi)
          * (1 + q("QDZ3") * gz + q("QDZ4") * gz ** 2) * q("LTR"))
    Et = min((q("QEZ1") + q("QEZ2") * dfz + q("QEZ3") * dfz ** 2)
             * (1 + (q("QEZ4") + q("QEZ5") * gz) * (2 / math.pi) * math.atan(Bt * Ct * at)), 1.0)
    trail = Dt * mf_c(Bt, Ct, Et, at) * math.cos(alpha) * (q("LFZO") if t.v61 else 1.0)
    ar = a + L["SHy"] + div(L["SVy"], L["Kya"])
    Br = q("QBZ9") * q("LKY") / q("LMUY") + q("QBZ10") * L["B"] * L["C"]
    if t.v61:
        cam = ((q("QDZ8") + q("QDZ9") * dfz) * (1 + q("PPZ2") * dpi)
               + (q("QDZ10") + q("QDZ11") * dfz) * abs(gz)) * gz * q("LKZC")
    else:
        cam = (q("QDZ8") + q("QDZ9") * dfz) * gz
    Dr = Fz * t.R0 * ((q("QDZ6") + q("QDZ7") * dfz) * q("LRES") + cam) * q("LMUY") * math.cos(alpha)
    Mzr = Dr * math.cos(math.atan(Br * ar)) * math.cos(alpha)
    fy = lat(t, Fz, alpha, 0.0)["Fy"] if t.v61 else L["Fy"]
    return dict(Mz=-trail * fy + Mzr, trail=trail, Mzr=Mzr)


def lon(t, Fz, kappa, gamma):
    q = t.k
    Fz0p = t.Fz0 * q("LFZO")
    dfz = (Fz - Fz0p) / Fz0p
    dpi = (t.p - t.p0) / t.p0 if (t.v61 and t.p0 > 0) else 0.0
    gx = gamma if t.v61 else gamma * q("LGAX")
    C = q("PCX1") * q("LCX")
    D = ((q("PDX1") + q("PDX2") * dfz) * (1 + q("PPX3") * dpi + q("PPX4") * dpi ** 2)
         * (1 - q("PDX3") * gx ** 2) * q("LMUX")) * Fz
    K = (Fz * (q("PKX1") + q("PKX2") * dfz) * math.exp(q("PKX3") * dfz)
         * (1 + q("PPX1") * dpi + q("PPX2") * dpi ** 2) * q("LKX"))
    B = div(K, C * D)
    SHx = (q("PHX1") + q("PHX2") * dfz) * q("LHX")
    SVx = Fz * (q("PVX1") + q("PVX2") * dfz) * q("LVX") * q("LMUX")
    kx = kappa + SHx
    E = min((q("PEX1") + q("PEX2") * dfz + q("PEX3") * dfz ** 2) * (1 - q("PEX4") * sign(kx))
            * q("LEX"), 1.0)
    return dict(Fx=D * mf(B, C, E, kx) + SVx, Kxk=K, mux=abs(D) / Fz)


def weights(t, Fz, alpha, kappa, gamma):
    q = t.k
    Fz0p = t.Fz0 * q("LFZO")
    dfz = (Fz - Fz0p) / Fz0p
    a, g = (math.tan(alpha), math.sin(gamma)) if t.v61 else (alpha, gamma)
    Bxa = (q("RBX1") + q("RBX3") * g ** 2) * math.cos(math.atan(q("RBX2") * kappa)) * q("LXAL")
    Exa = min(q("REX1") + q("REX2") * dfz, 1.0)
    Gxa = mf_c(Bxa, q("RCX1"), Exa, a + q("RHX1")) / mf_c(Bxa, q("RCX1"), Exa, q("RHX1"))
    Byk = ((q("RBY1") + q("RBY4") * g ** 2) * math.cos(math.atan(q("RBY2") * (a - q("RBY3"))))
           * q("LYKA"))
    Eyk = min(q("REY1") + q("REY2") * dfz, 1.0)
    SHyk = q("RHY1") + q("RHY2") * dfz
    Gyk = mf_c(Byk, q("RCY1"), Eyk, kappa + SHyk) / mf_c(Byk, q("RCY1"), Eyk, SHyk)
    return dict(Gxa=Gxa, Gyk=Gyk)


def camber_stiffness(t, Fz):
    """Kyg at zero slip, in kcsteer's sign (x sgn Kya)."""
    q = t.k
    L = lat(t, Fz, 0.0, 0.0)
    if t.v61:
        kyg = Fz * (q("PKY6") + q("PKY7") * L["dfz"]) * (1 + q("PPY5") * L["dpi"]) * q("LKYC")
    else:
        kyg = (q("PHY3") * L["Kya"] + Fz * (q("PVY3") + q("PVY4") * L["dfz"]) * q("LMUY")) * q("LGAY")
    return kyg * sign(L["Kya"])


# ---------------------------------------------------------------- comparisons
def close(got, want, rel=1e-9, floor=0.0):
    if got is None or not math.isfinite(got):
        return False
    return abs(got - want) <= rel * max(abs(want), floor)


LOADS = [1234.5, 3987.0, 6120.25]
SLIPS_DEG = [-14.5, -6.0, -1.25, 0.0, 0.4, 2.75, 7.5, 16.0]
CAMBERS_DEG = [-4.5, 0.0, 2.25]
KAPPAS = [-0.12, 0.0, 0.035, 0.22]


def grid_check(label, path):
    t = Tyre(os.path.join(ROOT, path))
    loads = [x * t.Fz0 / 4000.0 for x in LOADS]
    r = run("tyre", path, "--format", "json", "--load", ",".join(repr(x) for x in loads),
            "--slip", ",".join(repr(x) for x in SLIPS_DEG),
            "--camber", ",".join(repr(x) for x in CAMBERS_DEG),
            "--kappa", ",".join(repr(x) for x in KAPPAS))
    if r.returncode != 0:
        ok(False, "%s: kcsteer tyre ran" % label, r.stderr.decode())
        return
    out = json.loads(r.stdout)
    ok(out["version"] == ("MF 6.1" if t.v61 else "MF 5.2"), "%s: version %s" % (label, out["version"]))
    bad = []
    n = 0
    for p in out["grid"]:
        Fz, a, g, k = p["Fz_N"], p["slip_angle_rad"], p["camber_rad"], p["kappa"]
        ref = {"Fy_N": (lat(t, Fz, a, g)["Fy"], Fz)}
        m = mz(t, Fz, a, g)
        ref["Mz_Nm"] = (m["Mz"], Fz * t.R0 * 1e-3)
        ref["trail_m"] = (m["trail"], t.R0 * 1e-3)
        ref["Mzr_Nm"] = (m["Mzr"], Fz * t.R0 * 1e-3)
        ref["Fx_N"] = (lon(t, Fz, k, g)["Fx"], Fz)
        w = weights(t, Fz, a, k, g)
        ref["Gxa"] = (w["Gxa"], 1.0)
        ref["Gyk"] = (w["Gyk"], 1.0)
        for key, (want, scale) in ref.items():
            n += 1
            # 1e-9 relative; a value that cancels to ~0 is compared at 1e-9 of its scale
            if not close(p[key], want, 1e-9, 1e-6 * scale):
                bad.append("%s at Fz %g alpha %g gamma %g kappa %g: kcsteer %r, equations %r"
                           % (key, Fz, a, g, k, p[key], want))
    ok(not bad and n == len(LOADS) * len(SLIPS_DEG) * len(CAMBERS_DEG) * len(KAPPAS) * 7,
       "%s: %d grid values equal the published equations to 1e-9" % (label, n), "\n".join(bad[:8]))
    bad = []
    for row in out["loads"]:
        Fz = row["Fz_N"]
        L = lat(t, Fz, 0.0, 0.0)
        want = {"cornering_stiffness_N_per_rad": abs(L["Kya"]),
                "camber_stiffness_N_per_rad": camber_stiffness(t, Fz),
                "peak_mu_y": abs(L["mu"]), "peak_mu_x": lon(t, Fz, 0.0, 0.0)["mux"],
                "slip_stiffness_N": lon(t, Fz, 0.0, 0.0)["Kxk"]}
        h = 1e-3 * Fz   # load sensitivity against a central difference of the closed form
        d = (abs(lat(t, Fz + h, 0, 0)["Kya"]) - abs(lat(t, Fz - h, 0, 0)["Kya"])) / (2 * h)
        if not close(row["cornering_stiffness_load_sensitivity_per_rad"], d, 1e-5, 1e-3):
            bad.append("load sensitivity at %g: %r vs %r" % (Fz, row["cornering_stiffness_load_sensitivity_per_rad"], d))
        for key, w in want.items():
            if not close(row[key], w, 1e-9, 1e-9):
                bad.append("%s at %g: kcsteer %r, equations %r" % (key, Fz, row[key], w))
    ok(not bad, "%s: characteristic values equal the equations" % label, "\n".join(bad))


CLOSED = """$ closed-form test tyre: only PDY1, PCY1, PKY1, PKY2 of the lateral coefficients are not 0
[UNITS]
LENGTH = 'meter'
FORCE = 'newton'
ANGLE = 'radian'
[MODEL]
FITTYP = {fittyp}
[DIMENSION]
UNLOADED_RADIUS = 0.3125
[VERTICAL]
FNOMIN = 4250
[LONGITUDINAL_COEFFICIENTS]
PCX1 = 1.55
PDX1 = 1.125
PKX1 = 21.5
[LATERAL_COEFFICIENTS]
PCY1 = 1.385
PDY1 = 0.9625
PKY1 = -18.75
PKY2 = 1.675
[ALIGNING_COEFFICIENTS]
QBZ1 = 0
QCZ1 = 1.2
QDZ1 = 0.0875
"""


def closed_form_check(tmp):
    for fittyp in (6, 61):
        path = os.path.join(tmp, "closed-%d.tir" % fittyp)  # absolute: cwd is ROOT
        with open(path, "w") as f:
            f.write(CLOSED.format(fittyp=fittyp))
        loads = [1500.0, 4250.0, 7125.0]
        slips = [-9.0, -0.5, 0.0, 1.5, 4.0, 11.0, 25.0]
        r = run("tyre", path, "--format", "json", "--load", ",".join(map(str, loads)),
                "--slip", ",".join(map(str, slips)))
        if r.returncode:
            ok(False, "closed form FITTYP %d: ran" % fittyp, r.stderr.decode())
            continue
        out = json.loads(r.stdout)
        bad = []
        Fz0, C, mu, PKY1, PKY2, R0, QDZ1 = 4250.0, 1.385, 0.9625, -18.75, 1.675, 0.3125, 0.0875
        for row in out["loads"]:
            Fz = row["Fz_N"]
            Kya = PKY1 * Fz0 * math.sin(2 * math.atan(Fz / (PKY2 * Fz0)))
            for key, want in (("cornering_stiffness_N_per_rad", abs(Kya)), ("peak_mu_y", mu),
                              ("camber_stiffness_N_per_rad", 0.0),
                              ("trail_at_zero_slip_m", R0 * QDZ1 * Fz / Fz0)):
                if not close(row[key], want, 1e-9, 1e-9):
                    bad.append("%s at %g: %r, closed form %r" % (key, Fz, row[key], want))
        for p in out["grid"]:
            Fz, a = p["Fz_N"], p["slip_angle_rad"]
            x = math.tan(a) if fittyp == 61 else a
            Kya = PKY1 * Fz0 * math.sin(2 * math.atan(Fz / (PKY2 * Fz0)))
            D = mu * Fz
            B = Kya / (C * D)
            fy = D * math.sin(C * math.atan(B * x))
            trail = R0 * QDZ1 * Fz / Fz0 * math.cos(a)   # Bt = 0: t = Dt cos(alpha)
            for key, want, scale in (("Fy_N", fy, Fz), ("trail_m", trail, 1e-3),
                                     ("Mz_Nm", -trail * fy, Fz * 1e-3)):
                if not close(p[key], want, 1e-9, 1e-6 * scale):
                    bad.append("%s at Fz %g alpha %g: %r, closed form %r" % (key, Fz, a, p[key], want))
        ok(not bad, "closed form (FITTYP %d): Fy = D sin(C atan(B alpha)), Kya, mu, trail" % fittyp,
           "\n".join(bad))
    # The peak: sin(C atan(B a)) = 1 at B a = tan(pi / (2 C)), so |Fy| = mu Fz there.
    Fz, Fz0, C, mu = 4250.0, 4250.0, 1.385, 0.9625
    Kya = 18.75 * Fz0 * math.sin(2 * math.atan(Fz / (1.675 * Fz0)))
    a_peak = math.tan(math.pi / (2 * C)) / (Kya / (C * mu * Fz))
    r = run("tyre", os.path.join(tmp, "closed-6.tir"), "--format", "json", "--load", "4250",
            "--slip", "%.17grad" % a_peak)
    p = json.loads(r.stdout)["grid"][0]
    ok(close(-p["Fy_N"], mu * Fz, 1e-9), "closed form: |Fy| = mu Fz at B alpha = tan(pi/(2C))",
       "%r vs %r" % (p["Fy_N"], mu * Fz))


def shared_dir():
    return os.path.normpath(os.path.join(ROOT, "..", "shared", "tir"))


def public_values(tir):
    """DATA values computed from the fixtures' coefficients (4 significant figures)."""
    A = os.path.join(tir, "fixtures", "mf_185_80R14.tir")
    B = os.path.join(tir, "fixtures", "MagicFormula61_Parameters.tir")
    cases = [(A, [2000, 3800, 5600], {"cornering_stiffness_N_per_rad": [31626, 45211, 47546],
                                      "camber_stiffness_N_per_rad": [1920, 3148, 4011],
                                      "slip_stiffness_N": [37125, 74985, 117471]}),
             (B, [3000, 6752, 10000], {"cornering_stiffness_N_per_rad": [68209, 137436, 174536],
                                       "camber_stiffness_N_per_rad": [3294, 6759, 9170]})]
    for path, loads, want in cases:
        r = run("tyre", path, "--format", "json", "--load", ",".join(map(str, loads)))
        rows = json.loads(r.stdout)["loads"] if r.returncode == 0 else []
        bad = []
        for key, vals in want.items():
            for row, w in zip(rows, vals):
                if not close(row[key], w, 5e-4):
                    bad.append("%s at %g: %r, expected %r" % (key, row["Fz_N"], row[key], w))
        ok(len(rows) == 3 and not bad, "%s: published-coefficient values by hand" % os.path.basename(path),
           "\n".join(bad) + r.stderr.decode())
    r = run("tyre", A, "--format", "json", "--load", "3800")
    row = json.loads(r.stdout)["loads"][0]
    ok(close(row["peak_mu_y"], 0.94002, 1e-9) and close(row["trail_at_zero_slip_m"], 0.0539, 1e-3),
       "fixture A: mu_y(Fz0) = PDY1, trail at zero slip 53.9 mm", repr(row))
    ok(close(row["cornering_stiffness_load_sensitivity_per_rad"], 3.75, 2e-3),
       "fixture A: d|Kya|/dFz at Fz0 = 3.75 1/rad", repr(row))
    r = run("tyre", A, "--format", "json", "--load", "3800", "--slip", "0", "--kappa",
            "0.01,0.02,0.05,0.1")
    g = [p["Gyk"] for p in json.loads(r.stdout)["grid"]]
    ok(all(close(x, w, 1e-3) for x, w in zip(g, [0.9992, 0.9952, 0.9645, 0.8695])),
       "fixture A: Gyk at alpha 0 and kappa 0.01..0.1", repr(g))
    # Pressure terms of MF 6.1: INFLPRES 1.1 x NOMPRES (a copy written here, not stored).
    with tempfile.TemporaryDirectory() as tmp, open(B, encoding="latin-1", newline="") as f:
        src = f.read()
        p = os.path.join(tmp, "b-pressure.tir")
        with open(p, "w", encoding="latin-1", newline="") as g2:
            g2.write(re.sub(r"(?m)^INFLPRES(\s*=\s*)260000", r"INFLPRES\g<1>286000", src))
        r = run("tyre", p, "--format", "json", "--load", "6752")
        row = json.loads(r.stdout)["loads"][0]
        ok(close(row["cornering_stiffness_N_per_rad"], 131274, 5e-4),
           "fixture B at 1.1 x NOMPRES: |Kya| = 131274 N/rad", repr(row))
        grid_check("fixture B at 1.1 x NOMPRES", p)
    # The mm/kN copy is the same tyre as the SI file.
    si = run("tyre", os.path.join(tir, "MagicFormula52_Parameters.tir"), "--format", "json",
             "--slip", "-3,5", "--camber", "1")
    mm = run("tyre", os.path.join(tir, "derived", "MagicFormula52_Parameters_mm_kN.tir"),
             "--format", "json", "--slip", "-3,5", "--camber", "1")
    a, b = json.loads(si.stdout), json.loads(mm.stdout)
    same = all(close(x[k], y[k], 1e-9, 1e-9) for x, y in zip(a["grid"] + a["loads"], b["grid"] + b["loads"])
               for k in x)
    ok(same and close(b["unloaded_radius_m"], 0.4, 1e-12), "[UNITS] mm and kN converted: the same tyre as SI")


def bad_files():
    bad = os.path.join("tests", "data", "bad-tir")
    names = sorted(os.listdir(os.path.join(ROOT, bad)))
    stems = sorted({n.rsplit(".", 1)[0] for n in names})
    ok(len(stems) >= 8, "tests/data/bad-tir has its catalogue (%d files)" % len(stems))
    for s in stems:
        rel = os.path.join(bad, s + ".tir")
        errp = os.path.join(ROOT, bad, s + ".err")
        if not os.path.exists(errp) or not os.path.exists(os.path.join(ROOT, rel)):
            ok(False, rel, "needs both .tir and .err")
            continue
        with open(errp, "rb") as f:
            want = f.read()
        r = run("tyre", rel)
        status = 0 if s.startswith("warn-") else 1
        ok(r.returncode == status and r.stderr == want, "%s: exit %d and the exact message" % (rel, status),
           "exit %d\n--- got\n%s--- want\n%s" % (r.returncode, r.stderr.decode(), want.decode()))


G = 9.80665


def budget_check():
    """The 0 g budget of a design on property files against the hand formulas at the
    static wheel loads: tyre row W/(2 Ca) per axle, roll-camber row (Cg/Ca) x roll camber x
    roll gradient, aligning-torque-steer row (1/2) ats x t x W, with Ca = |Kya(Fz)|,
    Cg = Kyg(Fz) and t = -dMz/dFy at zero slip, all from the equations above."""
    design = os.path.join("tests", "data", "tyre", "sedan-mf.yaml")
    r = run("budget", design, "--format", "json")
    if r.returncode:
        ok(False, "budget of %s" % design, r.stderr.decode())
        return
    rows = {t["name"]: t for t in json.loads(r.stdout)["terms"]}
    m, a, L = 1585.0, 1.065, 2.745
    axles = (("front", m * (L - a) / L, "205-55R16-mf61.tir", 0.80, 0.32),
             ("rear", m * a / L, "205-55R16-mf52.tir", 0.65, 0.07))
    bad = []
    for name, mass, tir, roll_camber, ats in axles:
        t = Tyre(os.path.join(ROOT, "data", tir))
        fz = 0.5 * mass * G
        ca = abs(lat(t, fz, 0.0, 0.0)["Kya"])
        cg = camber_stiffness(t, fz)
        h = 1e-4
        trail = -(mz(t, fz, h, 0)["Mz"] - mz(t, fz, -h, 0)["Mz"]) / (lat(t, fz, h, 0)["Fy"] - lat(t, fz, -h, 0)["Fy"])
        want = {"tyre": mass / (2 * ca) * G * 180 / math.pi,
                "roll_camber": cg / ca * roll_camber * 4.2,
                "aligning_torque_steer": 0.5 * (ats / 100.0) * trail * mass * G}
        for row, w in want.items():
            got = rows[row][name + "_deg_per_g"]
            if not close(got, w, 1e-7):
                bad.append("%s %s: budget %r, hand %r" % (name, row, got, w))
    ok(not bad, "budget with property files: tyre, roll-camber and aligning-torque rows = hand values "
       "at the wheel loads", "\n".join(bad))
    r = run("check", design)
    ok(r.returncode == 0, "check: a design on property files is valid", r.stderr.decode())


def report_check():
    """The report's tyre section: six charts whose data equal the equations (9 digits in
    the data files) at the static wheel load and half and 1.5 times it."""
    design = os.path.join("tests", "data", "tyre", "sedan-mf.yaml")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "rep")
        r = run("report", design, "-o", out)
        if r.returncode:
            ok(False, "report of %s" % design, r.stderr.decode())
            return
        ids = ["tyre-%s-%s" % (a, q) for a in ("front", "rear") for q in ("fy", "mz", "trail")]
        ok(all(os.path.exists(os.path.join(out, "plots", i + ".svg")) for i in ids),
           "report: Fy, Mz and trail charts for both axles")
        with open(os.path.join(out, "report.md"), encoding="utf-8") as f:
            md = f.read()
        ok("## Tyres: Magic Formula property files" in md and "205-55R16-mf52.tir" in md,
           "report: the tyre section names the files")
        m, a, L = 1585.0, 1.065, 2.745
        bad = []
        for axle, mass, tir in (("front", m * (L - a) / L, "205-55R16-mf61.tir"),
                                ("rear", m * a / L, "205-55R16-mf52.tir")):
            t = Tyre(os.path.join(ROOT, "data", tir))
            fz0 = 0.5 * mass * G
            for q in ("fy", "mz", "trail"):
                with open(os.path.join(out, "data", "tyre-%s-%s.json" % (axle, q))) as f:
                    series = json.load(f)["series"]
                if len(series) != 3:
                    bad.append("%s %s: %d series" % (axle, q, len(series)))
                    continue
                for s_, fz in zip(series, (0.5 * fz0, fz0, 1.5 * fz0)):
                    for x, y in zip(s_["x"], s_["y"]):
                        al = math.radians(x)
                        want = {"fy": -lat(t, fz, al, 0.0)["Fy"], "mz": mz(t, fz, al, 0.0)["Mz"],
                                "trail": 1e3 * mz(t, fz, al, 0.0)["trail"]}[q]
                        if not close(y, want, 1e-8, 1e-3):
                            bad.append("%s %s Fz %g slip %g deg: %r vs %r" % (axle, q, fz, x, y, want))
        ok(not bad, "report: the tyre charts' data equal the equations at 0.5, 1, 1.5 x the wheel load",
           "\n".join(bad[:6]))
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "rep")
        r = run("report", "designs/sedan.yaml", "-o", out)
        md = open(os.path.join(out, "report.md"), encoding="utf-8").read() if r.returncode == 0 else ""
        ok(r.returncode == 0 and "Tyres: Magic Formula" not in md,
           "report of a design without property files: no tyre section", r.stderr.decode())


def refuse_check():
    """kcsteer never writes over a property file it read: exit 4, the file unchanged (on
    copies in a temporary folder, so that a failure cannot touch data/)."""
    with tempfile.TemporaryDirectory() as tmp:
        tir = os.path.join(tmp, "tyre.tir")
        with open(os.path.join(ROOT, "data", "205-55R16-mf61.tir"), "rb") as f:
            before = f.read()
        with open(tir, "wb") as f:
            f.write(before)
        design = os.path.join(tmp, "car.yaml")
        with open(os.path.join(ROOT, "tests", "data", "tyre", "sedan-mf.yaml"), encoding="utf-8") as f:
            text = f.read().replace("../../../data/205-55R16-mf61.tir", "tyre.tir")
        with open(design, "w", encoding="utf-8") as f:
            f.write(text.replace("../../../data/205-55R16-mf52.tir",
                                 os.path.join(ROOT, "data", "205-55R16-mf52.tir")))
        for args in (("budget", design), ("tyre", tir)):
            r = run(*args, "-o", tir)
            with open(tir, "rb") as f:
                same = f.read() == before
            want = ("kcsteer %s: refusing to write '%s': it is the input property file '%s'\n"
                    % (args[0], tir, tir)).encode()
            ok(r.returncode == 4 and same and r.stderr == want,
               "%s -o the property file it read: refused, exit 4, file unchanged" % args[0],
               "exit %d: %s" % (r.returncode, r.stderr.decode()))


def usage_checks():
    r = run("tyre", "data/205-55R16-mf52.tir", "--slip", "75")
    ok(r.returncode == 2 and b"--slip" in r.stderr and b"60 deg" in r.stderr,
       "--slip 75: usage error with the range", r.stderr.decode())
    r = run("tyre", "tests/data/bad-tir/does-not-exist.tir")
    ok(r.returncode == 1 and r.stderr.startswith(b"tests/data/bad-tir/does-not-exist.tir: error: cannot open"),
       "a missing file: exit 1, FILE: error: cannot open", r.stderr.decode())
    r = run("tyre", "data/205-55R16-mf61.tir", "--format", "csv")
    lines = r.stdout.decode().splitlines()
    ok(r.returncode == 0 and len(lines) == 4 and lines[0].startswith("Fz_N,cornering_stiffness_N_per_deg"),
       "csv: a header and three loads", r.stdout.decode())
    r = run("tyre", "data/205-55R16-mf61.tir")
    txt = r.stdout.decode()
    ok(r.returncode == 0 and "N/deg" in txt and re.search(r"(?m)^trail at zero slip +mm ", txt) and "nan" not in txt,
       "text: units on every row, no nan", txt)


def main():
    global EXE, ROOT
    if len(sys.argv) != 3:
        print("1..0 # SKIP usage: tyre_test.py KCSTEER SOURCE_ROOT")
        return 0
    EXE, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    for f in ("205-55R16-mf52.tir", "205-55R16-mf61.tir"):
        grid_check("data/" + f, os.path.join("data", f))
    with tempfile.TemporaryDirectory() as tmp:
        closed_form_check(tmp)
    bad_files()
    budget_check()
    report_check()
    refuse_check()
    usage_checks()
    tir = shared_dir()
    skip = None
    if os.path.isdir(tir):
        for f in ("fixtures/mf_185_80R14.tir", "fixtures/MagicFormula61_Parameters.tir",
                  "MagicFormula52_Parameters.tir", "335_65R22_5_G275MSA_60psi.tir"):
            grid_check(f, os.path.join(tir, f))
        public_values(tir)
    else:
        skip = "the public .tir files are not in %s (shared/ beside the clone)" % tir
    tap.emit(max_lines=1000, skips=[("public .tir files", skip)] if skip else ())
    return 0


if __name__ == "__main__":
    sys.exit(main())
