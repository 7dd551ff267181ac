#!/usr/bin/env python3
"""Coverage of `aerofit video` on rendered phone clips nobody calibrated.

Renders N clips of the example basketball lob (vision/examples/
basketball_throw.json, cd 0.12) through N phone-like cameras: 852x480 at
30 fps, mp4 (compressed), the flight plane turned 0-10 degrees (yaw), the
camera pitched and rolled up to 4 and 3 degrees, a horizontal field of
view of 55-75 degrees (the fit's focal prior says 65 +- 20%), and the first
used frame 0-5 frames after the launch. Each clip is tracked and fitted by
`aerofit video CLIP --ball basketball --no-cm` (nothing else given), and
again with the true camera (`--camera`). Prints one line per clip and the
summary: how often the 95% interval of cd covers the truth, the scatter of
cd against its mean sigma, and the known-camera error.

    python3 tools/scripts/rendered_coverage.py [--n 40] [--aerofit build/tools/aerofit]
        [--work DIR] [--seed 1] [--json summary.json]

Exit 0 when every clip ran (the figures are for the reader: this script
asserts nothing about them); 1 when a command failed.
"""
import argparse
import json
import math
import os
import random
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TRUE_CD = 0.12


def camera(yaw, pitch, roll, hfov, width=852, height=480, distance=11.0, x=4.5, h=2.5):
    """aerofit.camera/1 of the readable block (camera/camera_parameters.h)."""
    f = 0.5 * width / math.tan(0.5 * math.radians(hfov))
    cy, sy, cp, sp = math.cos(yaw), math.sin(yaw), math.cos(pitch), math.sin(pitch)
    cr, sr = math.cos(roll), math.sin(roll)
    fwd = (sy * cp, cy * cp, sp)
    r0 = (cy, -sy, 0.0)
    d0 = (fwd[1] * r0[2] - fwd[2] * r0[1], fwd[2] * r0[0] - fwd[0] * r0[2],
          fwd[0] * r0[1] - fwd[1] * r0[0])
    right = tuple(cr * a + sr * b for a, b in zip(r0, d0))
    down = tuple(-sr * a + cr * b for a, b in zip(r0, d0))
    R = [list(right), list(down), list(fwd)]
    c = (x, -distance, h)
    t = [-sum(R[i][j] * c[j] for j in range(3)) for i in range(3)]
    return {"format": "aerofit.camera/1", "name": "phone", "image_size": [width, height],
            "K": [[f, 0, 0.5 * width - 0.5], [0, f, 0.5 * height - 0.5], [0, 0, 1]],
            "dist": [0, 0, 0, 0, 0], "R": R, "t": t}


def run(cmd, cwd):
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


def cd_of(path):
    with open(path) as f:
        fit = json.load(f)
    cd = fit["families"]["surface"]["cd"]
    return cd["value"], cd.get("sigma_scaled", cd["sigma"]), fit["model"]["chi2_reduced"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=40)
    ap.add_argument("--aerofit", default=os.path.join(ROOT, "build/tools/aerofit"))
    ap.add_argument("--work", default=None)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--json", default=None)
    a = ap.parse_args()
    work = a.work or tempfile.mkdtemp(prefix="aerofit-coverage-")
    os.makedirs(work, exist_ok=True)
    rng = random.Random(a.seed)
    scenario = os.path.join(ROOT, "vision/examples/basketball_throw.json")
    rows, failed = [], 0
    for k in range(a.n):
        yaw = math.radians(rng.uniform(0, 10))
        pitch = math.radians(rng.uniform(-4, 4))
        roll = math.radians(rng.uniform(-3, 3))
        hfov = rng.uniform(55, 75)
        start = rng.randint(0, 5)
        d = os.path.join(work, "clip%02d" % k)
        os.makedirs(d, exist_ok=True)
        with open(os.path.join(d, "camera.json"), "w") as f:
            json.dump(camera(yaw, pitch, roll, hfov), f)
        rc, out = run([a.aerofit, "render", scenario, "--camera", "camera.json", "--out",
                       "clip.mp4", "--fps", "30", "--seed", str(a.seed * 1000 + k)], d)
        if rc != 0:
            print("clip %d: render failed (%d)\n%s" % (k, rc, out), file=sys.stderr)
            failed += 1
            continue
        rc, out = run([a.aerofit, "track", "clip.mp4", "--out", "track.json"], d)
        if rc != 0:
            print("clip %d: track failed (%d)\n%s" % (k, rc, out), file=sys.stderr)
            failed += 1
            continue
        with open(os.path.join(d, "track.json")) as f:
            detected = [fr["frame"] for fr in json.load(f)["frames"]
                        if fr.get("status") == "detected"]
        frames = "%d-%d" % (detected[0] + start, detected[-1])
        row = {"clip": k, "yaw_deg": math.degrees(yaw), "pitch_deg": math.degrees(pitch),
               "roll_deg": math.degrees(roll), "hfov_deg": hfov, "frames": frames}
        for name, extra in (("guessed", []), ("known", ["--camera", "camera.json"])):
            rc, out = run([a.aerofit, "video", "track.json", "--ball", "basketball", "--no-cm",
                           "--frames", frames, "--out", name + ".json"] + extra, d)
            if rc != 0:
                row[name] = None
                row[name + "_exit"] = rc
                print("clip %d (%s): exit %d\n%s" % (k, name, rc, out[-2000:]), file=sys.stderr)
                continue
            row[name] = cd_of(os.path.join(d, name + ".json"))
        rows.append(row)
        g, kn = row.get("guessed"), row.get("known")
        print("clip %2d yaw %4.1f pitch %5.1f roll %5.1f hfov %4.1f frames %-7s  "
              "cd %s  known %s" % (
                  k, row["yaw_deg"], row["pitch_deg"], row["roll_deg"], hfov, frames,
                  "%.4f +- %.4f (chi2_red %.2f)" % g if g else "exit %d" % row["guessed_exit"],
                  "%.4f +- %.4f" % kn[:2] if kn else "exit %d" % row["known_exit"]),
              flush=True)
    fitted = [r for r in rows if r.get("guessed")]
    known = [r for r in rows if r.get("known")]
    summary = {"clips": a.n, "failed_commands": failed, "fitted": len(fitted)}
    if fitted:
        cds = [r["guessed"][0] for r in fitted]
        sig = [r["guessed"][1] for r in fitted]
        mean = sum(cds) / len(cds)
        sd = math.sqrt(sum((c - mean) ** 2 for c in cds) / max(len(cds) - 1, 1))
        covered = sum(abs(c - TRUE_CD) < 1.96 * s for c, s in zip(cds, sig))
        summary.update({"covered_95": covered, "coverage": covered / len(fitted),
                        "mean_cd": mean, "scatter_cd": sd, "mean_sigma": sum(sig) / len(sig),
                        "within_2_sigma": sum(abs(c - TRUE_CD) < 2 * s for c, s in zip(cds, sig))})
    if known:
        err = [abs(r["known"][0] / TRUE_CD - 1) for r in known]
        summary.update({"known_fitted": len(known),
                        "known_within_5pct": sum(e < 0.05 for e in err),
                        "known_max_error": max(err),
                        "known_mean_sigma_rel": sum(r["known"][1] for r in known) / len(known) / TRUE_CD})
    print(json.dumps(summary, indent=1))
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"summary": summary, "clips": rows}, f, indent=1)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
