#!/usr/bin/env python3
"""Writes the small excerpts the importer tests read, in the layout of the
real files in ../shared/datasets/real (see its README): made up here, not
copied (the real files' licences do not allow copies). Deterministic."""
import math, os, random

random.seed(7)
here = os.path.dirname(os.path.abspath(__file__))

def fly(p, v, dt, n, k_drag=0.1, g=9.81, bounce_z=None, stroke_at=None):
    """Point-mass flight with quadratic drag; a table bounce (vz -> -0.9 vz)
    when z crosses bounce_z going down; a paddle stroke at sample stroke_at
    (vy -> -1.2 vy)."""
    out, t = [], 0.0
    for i in range(n):
        out.append((t, *p))
        if stroke_at is not None and i == stroke_at:
            v = [v[0], -1.2 * v[1], v[2] + 1.0]
        sp = math.sqrt(sum(c * c for c in v))
        a = [-k_drag * sp * v[0], -k_drag * sp * v[1], -k_drag * sp * v[2] - g]
        v = [v[j] + a[j] * dt for j in range(3)]
        p = [p[j] + v[j] * dt for j in range(3)]
        if bounce_z is not None and p[2] < bounce_z and v[2] < 0:
            p[2] = 2 * bounce_z - p[2]
            v[2] = -0.9 * v[2]
        t += dt
    return out

# SpinDOE: index.csv and NNN.csv (t; x; y; z), positions to the millimetre.
sd = os.path.join(here, "spindoe")
os.makedirs(sd, exist_ok=True)
trajs = {
    0: fly([0.0, 1.0, 0.30], [0.1, -8.0, -0.5], 0.007, 45, bounce_z=0.02),
    1: fly([0.0, 1.1, 0.25], [0.0, -9.0, -0.2], 0.007, 30),
    2: fly([0.0, 0.9, 0.35], [0.2, -7.0, 0.5], 0.007, 40, stroke_at=24),
}
spins = {0: (10.0, -150.0, 80.0), 1: (700.0, 20.0, 5.0), 2: (-60.0, 90.0, 30.0)}
with open(os.path.join(sd, "index.csv"), "w") as f:
    f.write("traj_file,x_spin,y_spin,z_spin\n")
    for k in sorted(trajs):
        f.write("%d,%r,%r,%r\n" % (k, *spins[k]))
for k, pts in trajs.items():
    with open(os.path.join(sd, "%03d.csv" % k), "w") as f:
        for t, x, y, z in pts:
            f.write("%.3f;%.3f;%.3f;%.3f\n" % (t, x + random.gauss(0, 0.001),
                                               y + random.gauss(0, 0.002),
                                               z + random.gauss(0, 0.001)))

# Statcast: a header with the columns the reader uses among others, one
# field quoted with a comma inside, one row with a missing value.
header = ["pitch_type", "game_date", "release_speed", "des", "game_pk", "at_bat_number",
          "pitch_number", "vx0", "vy0", "vz0", "ax", "ay", "az", "plate_x", "plate_z",
          "release_spin_rate", "spin_axis"]
rows = [
    ["FF", "2025-09-05", "98.1", "\"Batter flies out, to center.\"", "776001", "3", "1",
     "5.12", "-142.7", "-5.31", "-9.8", "30.1", "-14.2", "0.31", "2.45", "2410", "210"],
    ["SL", "2025-09-05", "86.0", "\"ball\"", "776001", "3", "2",
     "2.01", "-125.3", "-2.10", "3.1", "24.9", "-28.4", "-0.52", "1.81", "2540", "80"],
    ["FF", "2025-09-05", "97.7", "\"ball\"", "776001", "4", "1",
     "", "-141.9", "-5.02", "-10.2", "29.4", "-13.9", "0.11", "2.95", "2399", "205"],
    ["FF", "2025-09-05", "97.2", "\"called strike\"", "776001", "4", "2",
     "4.77", "-141.0", "-4.41", "-8.7", "29.8", "-15.3", "-0.21", "2.61", "2421", "180"],
]
with open(os.path.join(here, "statcast_excerpt.csv"), "w") as f:
    f.write(",".join(header) + "\n")
    for r in rows:
        f.write(",".join(r) + "\n")

# OSP Tracker: tab separated with a header; the column order differs.
tr = os.path.join(here, "tracker")
os.makedirs(tr, exist_ok=True)
def drop(k_drag, n, rest=0, bounce=False):
    pts = [(i * 0.0333333, 0.0, 1.03) for i in range(rest)]
    for t, x, y, z in fly([0.0, 0.0, 1.03], [0.0, 0.0, 0.0], 0.0333333, n, k_drag=k_drag):
        pts.append((t + rest * 0.0333333, x + random.gauss(0, 0.002), z + random.gauss(0, 0.002)))
    if bounce:
        t_last = pts[-1][0]
        pts.append((t_last + 0.0333, 0.001, -0.01))
        pts.append((t_last + 0.0667, 0.002, 0.05))
    return pts
with open(os.path.join(tr, "white_ball.tsv"), "w") as f:
    f.write("t\ty\tx\n")
    for t, x, y in drop(0.3, 14):
        f.write("%r\t%r\t%r\n" % (t, y, x))
with open(os.path.join(tr, "red_ball.tsv"), "w") as f:
    f.write("t\tx\ty\n")
    for t, x, y in drop(1.5, 15, rest=2, bounce=True):
        f.write("%r\t%r\t%r\n" % (t, x, y))
