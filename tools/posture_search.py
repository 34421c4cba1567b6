#!/usr/bin/env python3
"""Search the plant's command space for a posture that reaches a target.

Drives `examples/posture_probe.rs` (one JSON posture per line in, one JSON report per line out)
with scipy's differential evolution over λ shifts (±20 mm, VER ±10), jaw rotation (-3..12 deg),
condyle translation (0..10 mm), larynx height (-10..15 mm) and, for vowels, lip aperture and
protrusion, and prints the best command found as a `tractus posture` command line with what it
reached. Targets:

  vowel:IPA   F1 and F2 inside Hillenbrand et al. (1995) men's mean +- 1.5 SD
              (synth/data/vowels_hillenbrand_1995.csv), with lips spread, open or rounded
              as the vowel is, and the narrowest section where the vowel has its constriction;
              a small cost on every activation prefers the least effortful posture
  back-k      closure on the soft palate by GGP and STY alone (the other muscles may relax,
              not contract), the front of the hard palate open
  front-k     closure on the hard palate by GGP and STY alone, the velum open
  alveolar    closure within 15 mm of the upper incisor edge by the tongue tip, GGP, HYO, STY
              not recruited, the dorsum open
  s, sh       the narrowest section 0.05-0.15 cm2 at 1.5-2.5 cm behind the lips ([s]), or
              0.15-0.35 cm2 at 2.5-3.6 cm ([sh]), everywhere else wider, settled

Usage: python3 tools/posture_search.py TARGET [--iterations N] [--seed S]
       (build first: cargo build --release --example posture_probe; CARGO_TARGET_DIR is
       honoured). Each evaluation holds the posture from rest for 1 s (2 s for s, sh).
"""
import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys

import numpy as np
from scipy.optimize import differential_evolution

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
DATA = os.path.join(ROOT, "synth", "data")
MUSCLES = ["GGP", "GGA", "HYO", "STY", "VER", "SL", "IL"]
RANGE = {m: (-20.0, 20.0) for m in MUSCLES}
RANGE["VER"] = (-10.0, 10.0)
ART = {"jaw": (-3.0, 12.0), "condyle": (0.0, 10.0), "larynx": (-10.0, 15.0)}


class Probe:
    def __init__(self):
        target = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
        exe = os.path.join(target, "release", "examples", "posture_probe")
        self.p = subprocess.Popen([exe], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                  text=True, bufsize=1)

    def hold(self, cmd):
        self.p.stdin.write(json.dumps(cmd) + "\n")
        self.p.stdin.flush()
        return json.loads(self.p.stdout.readline())


def outer_wall():
    """The generic speaker's outer wall and its velum vertices, from the generated table."""
    src = open(os.path.join(ROOT, "core", "src", "speaker", "generic_male.rs")).read()
    body = re.search(r"OUTER_WALL_MM: \[\[f32; 2\]; \d+\] = \[(.*?)\];", src, re.S).group(1)
    pts = np.array([[float(a), float(b)] for a, b in re.findall(r"\[(-?[\d.]+), (-?[\d.]+)\]", body)])
    pns = int(re.search(r"OUTER_WALL_PNS: usize = (\d+)", src).group(1))
    uvula = int(re.search(r"OUTER_WALL_UVULA: usize = (\d+)", src).group(1))
    return pts, pns, uvula


WALL, PNS, UVULA = outer_wall()


def segment(p):
    """Index of the outer-wall segment nearest to point p."""
    best, k = 1e9, 0
    for s in range(len(WALL) - 1):
        a, b = WALL[s], WALL[s + 1]
        d = b - a
        t = min(1.0, max(0.0, float(np.dot(np.asarray(p) - a, d) / np.dot(d, d))))
        e = float(np.linalg.norm(np.asarray(p) - (a + t * d)))
        if e < best:
            best, k = e, s
    return k


def line_places(r):
    """For each grid line: 'velum', 'palate', 'alveolar' or 'pharynx', by the wall it ends on."""
    edge = WALL[0]
    out = []
    for o in r["outer_mm"]:
        s = segment(o)
        if s < PNS:
            out.append("alveolar" if math.dist(o, edge) < 15.0 else "palate")
        elif s < UVULA:
            out.append("velum")
        else:
            out.append("pharynx")
    return out


def behind_lips_cm(r):
    l = np.array(r["lengths_cm"])
    return l.sum() - (np.cumsum(l) - l / 2)


def hillenbrand():
    v = {}
    for row in csv.DictReader(open(os.path.join(DATA, "vowels_hillenbrand_1995.csv"))):
        if row["group"] == "men":
            v[row["vowel_ipa"]] = [float(row[k]) for k in ("F1_mean", "F1_sd", "F2_mean", "F2_sd")]
    return v


SPREAD = {"lip_aperture": (4.0, 14.0), "lip_protrusion": (-5.0, 2.0)}
OPEN = {"lip_aperture": (6.0, 18.0), "lip_protrusion": (-3.0, 2.0)}
ROUND = {"lip_aperture": (1.0, 8.0), "lip_protrusion": (2.0, 12.0)}
# Lips and where the narrowest section above the larynx tube must lie, per vowel.
VOWEL_SPEC = {
    "i": (SPREAD, ("palate", "alveolar", "velum")), "ɪ": (SPREAD, ("palate", "alveolar", "velum")),
    "e": (SPREAD, ("palate", "alveolar", "velum")), "ɛ": (OPEN, None), "æ": (OPEN, None),
    "ɑ": (OPEN, ("pharynx",)), "ʌ": (OPEN, None), "ɔ": ({"lip_aperture": (4.0, 14.0), "lip_protrusion": (0.0, 10.0)}, ("pharynx",)),
    "o": (ROUND, ("pharynx", "velum")), "ʊ": (ROUND, ("velum", "pharynx")), "u": (ROUND, ("velum", "pharynx")),
}


def effort(cmd):
    return sum(abs(cmd.get(m, 0.0)) / RANGE[m][1] for m in MUSCLES)


def target(name):
    """(bounds, fixed, settle, cost(report, cmd), describe(report))"""
    if name.startswith("vowel:"):
        v = name.split(":", 1)[1]
        f1, s1, f2, s2 = hillenbrand()[v]
        lips, where = VOWEL_SPEC[v]
        bounds = dict(RANGE)
        bounds.update(ART)
        bounds.update(lips)

        def cost(r, cmd):
            if len(r["formants_hz"]) < 2:
                return 50.0
            z = max(abs(r["formants_hz"][0] - f1) / s1, abs(r["formants_hz"][1] - f2) / s2)
            c = max(0.0, z - 1.0) + 0.02 * effort(cmd)
            if where is not None:
                a = np.array(r["areas_cm2"][: len(r["distance_mm"])])
                k = 4 + int(np.argmin(a[4:]))
                if line_places(r)[k] not in where:
                    c += 1.0
            return c

        def describe(r):
            return "F1..F4 %s Hz (target F1 %.0f +- %.0f, F2 %.0f +- %.0f)" % (
                [round(f) for f in r["formants_hz"]], f1, 1.5 * s1, f2, 1.5 * s2)

        return bounds, {}, 1.0, cost, describe
    if name in ("back-k", "front-k"):
        closed_at, open_at = (("velum",), ("alveolar",)) if name == "back-k" else (("palate",), ("velum",))
        bounds = {"GGP": (-20.0, -2.0), "STY": (-20.0, -2.0)}
        bounds.update({m: (0.0, RANGE[m][1]) for m in ("GGA", "HYO", "VER", "SL", "IL")})
        bounds.update(ART)

        def cost(r, cmd):
            places = line_places(r)
            gap = min(d for d, p in zip(r["distance_mm"], places) if p in closed_at)
            far = min(d for d, p in zip(r["distance_mm"], places) if p in open_at)
            return gap + max(0.0, 1.5 - far) + max(0.0, r["max_penetration_mm"] - 1.0)

        def describe(r):
            places = line_places(r)
            return "closed on %s, contact force %.2f N, penetration at most %.2f mm" % (
                sorted({p for p, c in zip(places, r["closed"]) if c}), r["contact_force_n"],
                r["max_penetration_mm"])

        return bounds, {}, 1.0, cost, describe
    if name == "alveolar":
        bounds = {m: (0.0, RANGE[m][1]) for m in ("GGP", "HYO", "STY")}
        bounds.update({m: RANGE[m] for m in ("GGA", "VER", "SL", "IL")})
        bounds.update(ART)

        def cost(r, cmd):
            places = line_places(r)
            gap = min(d for d, p in zip(r["distance_mm"], places) if p == "alveolar")
            dorsum = min(d for d, p in zip(r["distance_mm"], places) if p == "palate")
            tip = any(r["contact_wall"][:4]) or gap > 0
            return gap + max(0.0, 1.5 - dorsum) + (0.0 if tip else 1.0) + max(0.0, r["max_penetration_mm"] - 1.0)

        def describe(r):
            return "closed lines %s, tip contact %s, penetration at most %.2f mm" % (
                [k for k, c in enumerate(r["closed"]) if c], any(r["contact_wall"][:4]), r["max_penetration_mm"])

        return bounds, {}, 1.0, cost, describe
    if name in ("s", "sh"):
        lo, hi, d0, d1 = (0.05, 0.15, 1.5, 2.5) if name == "s" else (0.15, 0.35, 2.5, 3.6)
        bounds = dict(RANGE)
        bounds.update(ART)

        def cost(r, cmd):
            a = np.array(r["areas_cm2"])
            if a.min() <= 0.0:
                return 10.0
            d = behind_lips_cm(r)
            inside = [k for k in range(len(a)) if d0 <= d[k] <= d1]
            k = min(inside, key=lambda q: a[q])
            others = min(a[q] for q in range(4, len(a)) if q not in inside)
            miss = 0.0 if lo <= a[k] <= hi else 10.0 * min(abs(a[k] - lo), abs(a[k] - hi))
            return miss + max(0.0, 1.5 * a[k] - others) + 0.1 * max(0.0, r["max_speed_mm_s"] - 2.0)

        def describe(r):
            a = np.array(r["areas_cm2"])
            k = int(np.argmin(a))
            return "narrowest %.3f cm2 at %.2f cm behind the lips; next %.3f cm2" % (
                a[k], behind_lips_cm(r)[k], sorted(a)[1])

        return bounds, {}, 2.0, cost, describe
    sys.exit(f"unknown target {name!r}")


def cli(cmd):
    parts = ["tractus posture"]
    parts += [f"{m}={cmd[m]:.1f}" for m in MUSCLES if abs(cmd.get(m, 0.0)) >= 0.05]
    flags = {"jaw": "--jaw", "condyle": "--jaw-translation", "larynx": "--larynx",
             "lip_aperture": "--lip-aperture", "lip_protrusion": "--lip-protrusion"}
    parts += [f"{f} {cmd[k]:.1f}" for k, f in flags.items() if k in cmd]
    return " ".join(parts) + " --settle %.1f" % cmd.get("settle", 1.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("target")
    ap.add_argument("--iterations", type=int, default=25)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    bounds, fixed, settle, cost, describe = target(args.target)
    names = list(bounds)
    probe = Probe()

    def command(x):
        cmd = dict(fixed)
        cmd.update({n: float(v) for n, v in zip(names, x)})
        cmd["settle"] = settle
        return cmd

    def f(x):
        cmd = command(x)
        r = probe.hold(cmd)
        return 1e6 if r["fault"] else cost(r, cmd)

    res = differential_evolution(f, [bounds[n] for n in names], maxiter=args.iterations,
                                 popsize=10, seed=args.seed, tol=1e-7, polish=False)
    cmd = command(res.x)
    r = probe.hold(cmd)
    print(f"{args.target}: cost {res.fun:.3f}; {describe(r)}")
    print(cli(cmd))


if __name__ == "__main__":
    main()
