#!/usr/bin/env python3
"""Derive Tractus's generic adult male speaker table from the Payan & Perrier data.

Reads tools/data/midsagittal_geometry_payan_perrier_generic.json (coordinates from the
generic speaker of the Payan & Perrier tongue model, as published in the SPEECHart data files;
tools/data/README.md names the source)
and writes core/src/speaker/generic_male.rs, a table of plain numbers.

What it does, so that the table can be re-derived and checked:
- mirrors the data into the Tractus frame: x_T = 150 - x (x grows toward the lips), y_T = y, mm;
- keeps all 17 fibre rows of the 17 x 13 rest mesh and 3 of its 13 columns (j = 1, 7, 13), so
  every Payan & Perrier muscle fibre row and every surface node survives while the thickness is
  resolved by 2 elements instead of 12 (finer columns, 4 or 7, give the same per-muscle
  formant shifts within a few per cent at up to twice the cost);
- keeps each muscle's fibre (chain of reference nodes after an optional external insertion)
  at the reference's own points: a reference node on a kept column is that node; one between
  two kept columns of its row becomes a point on the segment between the two kept nodes, at its
  fraction of the row's arc length between them (so the styloglossus still pulls at the
  reference's node (9, 9), 9 mm closer to the dorsum than the nearest kept node);
- maps each muscle's stiffening region (the reference model's element ranges, elast_c.c) onto
  the coarse elements as the fraction of each coarse element's rest area it covers;
- simplifies the fixed contours by Douglas-Peucker with a 0.3 mm tolerance;
- splits the contours into the walls the plant needs (outer wall from the upper incisor edge to
  the glottis, lower incisor, lower lip, upper lip, laryngeal front wall).

Usage: python3 tools/gen_speaker.py [DATA_DIR] > core/src/speaker/generic_male.rs
(DATA_DIR defaults to tools/data.)
"""
import json
import math
import os
import sys

DATA = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "data")
X_MIRROR = 150.0
ROWS = list(range(1, 18))          # 1-based P&P fibre rows kept
COLS = [1, 7, 13]                  # 1-based P&P columns kept (insertion ... surface)
TOL_MM = 0.3

geo = json.load(open(os.path.join(DATA, "midsagittal_geometry_payan_perrier_generic.json")))


def t(p):
    return (X_MIRROR - p[0], p[1])


def rdp(pts, tol):
    if len(pts) < 3:
        return pts
    a, b = pts[0], pts[-1]
    dx, dy = b[0] - a[0], b[1] - a[1]
    n = math.hypot(dx, dy) or 1.0
    best, idx = -1.0, 0
    for i in range(1, len(pts) - 1):
        p = pts[i]
        dist = abs(dx * (a[1] - p[1]) - dy * (a[0] - p[0])) / n
        if dist > best:
            best, idx = dist, i
    if best <= tol:
        return [a, b]
    return rdp(pts[: idx + 1], tol)[:-1] + rdp(pts[idx:], tol)


C = {k: [t(p) for p in v] for k, v in geo["contours"].items()}
L = {k: t(v) for k, v in geo["landmarks"].items()}
mesh = [t(p) for p in geo["tongue_rest_mesh"]["nodes_xy"]]


def pp(i, j):
    """P&P node (1-based row i, column j) in the Tractus frame."""
    return mesh[(i - 1) * 13 + (j - 1)]


def coarse(i, j):
    """P&P node (i, j) as a point of the coarse mesh: (node a, node b, weight of b), a and b the
    kept nodes of row i on either side of column j (a == b, weight 0, on a kept column)."""
    r = ROWS.index(i)
    if j in COLS:
        n = r * len(COLS) + COLS.index(j)
        return (n, n, 0.0)
    c = max(k for k in range(len(COLS) - 1) if COLS[k] < j)
    ca, cb = COLS[c], COLS[c + 1]
    arc = [math.dist(pp(i, q), pp(i, q + 1)) for q in range(ca, cb)]
    w = sum(arc[: j - ca]) / sum(arc)
    return (r * len(COLS) + c, r * len(COLS) + c + 1, w)


# Outer wall, from the upper incisor edge back along the palate and velum, then down the
# pharynx to the glottis. upperIncisorPalate runs labial face -> edge (index 4) -> palate.
uip = C["upperIncisorPalate"]
edge = min(range(len(uip)), key=lambda k: uip[k][1])
velum = C["velum"]
uvula = min(range(len(velum)), key=lambda k: velum[k][1])  # lowest point = uvula tip
pw = C["backPharyngealWall"]
# the pharyngeal wall below the uvula tip
pw_start = next(k for k in range(len(pw)) if pw[k][1] <= velum[uvula][1])
outer = uip[edge:] + velum[1 : uvula + 1] + pw[pw_start:] + C["larynxArytenoid"][1:]
outer = rdp(outer, TOL_MM)
# Landmark vertices of the outer wall: the back end of the hard palate, the uvula tip, and the first vertex
# of the larynx (the bottom of the pharyngeal wall, where the arytenoid contour starts).
outer_pns = min(range(len(outer)), key=lambda k: math.dist(outer[k], uip[-1]))
outer_uvula = min(range(len(outer)), key=lambda k: math.dist(outer[k], velum[uvula]))
outer_larynx = min(range(len(outer)), key=lambda k: math.dist(outer[k], C["larynxArytenoid"][0]))

# Lower incisor: labial face up to the edge, then the lingual face down to the alveolus.
li = C["lowerIncisor"]
li_edge = max(range(len(li)), key=lambda k: li[k][1])
lower_incisor = rdp(li, TOL_MM)
lower_incisor_lingual = rdp(li[li_edge:], TOL_MM)
upper_incisor_labial = rdp(uip[: edge + 1], TOL_MM)

# Laryngeal front wall: the tongueLarynx contour below the tongue root, from the vallecula over
# the epiglottis down to the glottis (its points below the mesh's lowest surface node).
tl = C["tongueLarynx"]
root = pp(1, 13)
vall = min(range(len(tl)), key=lambda k: math.dist(tl[k], root))
larynx_front = rdp(tl[vall:], TOL_MM)

upper_lip = rdp(C["upperLip"], TOL_MM)
lower_lip = rdp(C["lowerLip"], TOL_MM)

nodes = [pp(i, j) for i in ROWS for j in COLS]

# Muscles: fibres as node chains (Payan & Perrier 1997; fibre layout of the published model).
# An external insertion is named by its landmark.
def fib(ext, chain):
    return (ext, [coarse(i, j) for (i, j) in chain])


# The reference's fibres (its node numbers k = (i - 1) * 13 + j): GG fibres along rows 3..9 and
# 10..15 from column 1 to column 12, VER along rows 11..16 from column 7 to column 12, SL along
# the surface column from row 5 to the tip, the others from their external insertion.
# A fibre along a row keeps the kept nodes it passes (a straight chain's inner nodes carry no
# net force, so only its end points and bends matter).
def along_row(i, j0, j1):
    return [(i, j0)] + [(i, j) for j in COLS if j0 < j < j1] + [(i, j1)]


muscles = {
    "GGP": [fib(None, along_row(i, 1, 12)) for i in range(3, 10)],
    "GGA": [fib(None, along_row(i, 1, 12)) for i in range(10, 16)],
    "HYO": [fib("hyo_a", [(10, 7), (13, 9)]), fib("hyo_b", [(9, 9)]), fib("hyo_c", [(7, 11)])],
    "STY": [fib("styloid", [(7, 9)]), fib("styloid", [(9, 9), (15, 8)])],
    "VER": [fib(None, along_row(i, 7, 12)) for i in range(11, 17)],
    "SL": [fib(None, [(i, 13) for i in range(5, 18)])],
    "IL": [fib("hyo_b", [(9, 5), (15, 7), (17, 9)])],
}


# Muscle regions: the reference elements (1-based element row 1..16 from the root, element column
# 1..12 from the insertion) whose Lame coefficients grow with the muscle's activation, as
# enumerated by the element ranges of the reference model's stiffness routine (elast_c.c).
# IL stiffens nothing there.
def block(rows, cols):
    return [(i, j) for i in rows for j in cols]


REGIONS = {
    "GGP": block(range(3, 9), range(1, 13)),
    "GGA": block(range(9, 15), range(1, 13)),
    "HYO": block(range(7, 14), [7, 8]) + block([12, 13], [9]) + block([7], [9, 10]) + block([8], [9]),
    "STY": block(range(6, 9), [8, 9]) + block(range(9, 16), [7, 8]) + [(9, 9)],
    "VER": block(range(11, 16), range(7, 12)),
    "SL": block(range(5, 17), [12]),
    "IL": [],
}


def ref_element_area(i, j):
    q = [pp(i, j), pp(i + 1, j), pp(i + 1, j + 1), pp(i, j + 1)]
    return abs(sum(q[k][0] * q[(k + 1) % 4][1] - q[(k + 1) % 4][0] * q[k][1] for k in range(4))) / 2


def coarse_element(i, j):
    """Coarse element (0-based) containing reference element (i, j)."""
    r = ROWS.index(i)
    c = max(k for k in range(len(COLS) - 1) if COLS[k] <= j)
    return r * (len(COLS) - 1) + c


N_EL = (len(ROWS) - 1) * (len(COLS) - 1)
coarse_area = [0.0] * N_EL
for i in range(1, 17):
    for j in range(1, 13):
        coarse_area[coarse_element(i, j)] += ref_element_area(i, j)
fraction = {m: [0.0] * N_EL for m in REGIONS}
for m, els in REGIONS.items():
    for (i, j) in set(els):
        fraction[m][coarse_element(i, j)] += ref_element_area(i, j) / coarse_area[coarse_element(i, j)]


def f(v):
    return f"{v:.3f}"


def pts(name, arr, doc):
    s = f"/// {doc}\npub const {name}: [[f32; 2]; {len(arr)}] = [\n"
    for p in arr:
        s += f"    [{f(p[0])}, {f(p[1])}],\n"
    return s + "];\n\n"


out = []
out.append("// @generated by tools/gen_speaker.py from tools/data/"
           "midsagittal_geometry_payan_perrier_generic.json; do not edit by hand.\n")
out.append("//! Generic adult male speaker, Tractus frame (mm, x toward the lips, y up), derived from the\n"
           "//! generic speaker of the Payan & Perrier (1997) tongue model.\n\n"
           "use super::Anchor;\nuse crate::muscle::Muscle;\n\n")
out.append(f"/// Fibre rows kept (of 17).\npub const ROWS: usize = {len(ROWS)};\n")
out.append(f"/// Columns kept (of 13), insertion to surface.\npub const COLS: usize = {len(COLS)};\n\n")
out.append(pts("REST_NODES_MM", nodes,
               "Rest mesh, node `r * COLS + c`: row r from the root (0) to the tip, column c from the insertion on the mandible (0) to the surface."))
out.append(pts("OUTER_WALL_MM", outer, "Outer wall: upper incisor edge, palate, velum to the uvula tip, pharyngeal wall, arytenoids to the glottis."))
out.append(f"/// Outer-wall vertex at the back end of the hard palate (start of the velum).\npub const OUTER_WALL_PNS: usize = {outer_pns};\n")
out.append(f"/// Outer-wall vertex at the uvula tip (end of the velum).\npub const OUTER_WALL_UVULA: usize = {outer_uvula};\n")
out.append(f"/// First outer-wall vertex of the larynx (carried by the larynx from here to the glottis).\npub const OUTER_WALL_LARYNX: usize = {outer_larynx};\n\n")
out.append(pts("UPPER_INCISOR_LABIAL_MM", upper_incisor_labial, "Labial face of the upper incisor, from the gum to the edge (drawing only)."))
out.append(pts("LOWER_INCISOR_MM", lower_incisor, "Lower incisor at rest jaw: labial face, edge, lingual face (carried by the jaw)."))
out.append(f"/// Index in [`LOWER_INCISOR_MM`] of the lower incisor edge.\npub const LOWER_INCISOR_EDGE: usize = {lower_incisor.index(li[li_edge])};\n\n")
out.append(pts("LARYNX_FRONT_MM", larynx_front, "Laryngeal front wall: vallecula, epiglottis, down to the glottis (carried by the hyoid)."))
out.append(pts("UPPER_LIP_MM", upper_lip, "Upper lip at rest."))
out.append(pts("LOWER_LIP_MM", lower_lip, "Lower lip at rest (carried by the jaw)."))
for k, name in [("xyStyloidProcess", "STYLOID"), ("xyHyoA", "HYO_A"), ("xyHyoB", "HYO_B"), ("xyHyoC", "HYO_C"),
                ("xyCondyle", "CONDYLE"), ("xyOrigin", "GRID_ORIGIN"), ("xyANS", "ANS"), ("xyPNS", "PNS")]:
    out.append(f"/// Landmark `{k}`, mm.\npub const {name}_MM: [f32; 2] = [{f(L[k][0])}, {f(L[k][1])}];\n")
MUSCLE = {"GGP": "Ggp", "GGA": "Gga", "HYO": "Hyo", "STY": "Sty", "VER": "Ver", "SL": "Sl", "IL": "Il"}
ANCHOR = {None: "Anchor::None", "hyo_a": "Anchor::HyoA", "hyo_b": "Anchor::HyoB", "hyo_c": "Anchor::HyoC",
          "styloid": "Anchor::Styloid"}
out.append("\n/// Fraction of each element's rest area inside each muscle's stiffening region (muscles in\n"
           "/// `Muscle::ALL` order: GGP GGA HYO STY VER SL IL), from the reference model's element ranges.\n")
out.append(f"pub const REGION_FRACTION: [[f32; 7]; {N_EL}] = [\n")
for e in range(N_EL):
    out.append("    [" + ", ".join(f(fraction[m][e]) for m in MUSCLE) + "],\n")
out.append("];\n")
n_fibres = sum(len(v) for v in muscles.values())
out.append("\n/// One fibre of [`FIBRES`]: muscle, external insertion, `(a, b, w)` chain points.\n"
           "pub type FibreRow = (Muscle, Anchor, &'static [(u8, u8, f32)]);\n\n")
out.append("/// Muscle fibres: muscle, external insertion, chain of points from the insertion end, each\n"
           "/// `(a, b, w)`: the point `(1 - w) x_a + w x_b` between mesh nodes a and b.\n")
out.append(f"pub const FIBRES: [FibreRow; {n_fibres}] = [\n")
for name, fibres in muscles.items():
    for ext, ch in fibres:
        pts = ", ".join(f"({a}, {b}, {w:.3f})" for a, b, w in ch)
        out.append(f"    (Muscle::{MUSCLE[name]}, {ANCHOR[ext]}, &[{pts}]),\n")
out.append("];\n")
sys.stdout.write("".join(out))
