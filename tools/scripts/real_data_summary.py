#!/usr/bin/env python3
"""Markdown summary of tools/real_data.sh's results (standard library only).

Usage: real_data_summary.py build/real_data > summary.md
"""
import json
import math
import os
import sys

out = sys.argv[1]


def load(name):
    path = os.path.join(out, name)
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def pm(v, s, digits=4):
    if s is None or (isinstance(s, float) and math.isnan(s)):
        return "%.*g (sigma n/a)" % (digits, v)
    return "%.*g ± %.2g" % (digits, v, s)


def median(xs):
    xs = sorted(xs)
    return xs[len(xs) // 2] if xs else float("nan")


def point_sigma(obs):
    return obs["flights"][0]["points"][0]["sigma"]


def flight_rms(fit):
    return [f["points"]["rms_m"] for f in fit["residuals"]["flights"].values() if "points" in f]


def coef(fit, block, name):
    blocks = fit.get("families") or fit.get("objects")
    c = blocks[block][name]
    return c["value"], c.get("sigma")


print("# Real measurements: results\n")
print("Made by `tools/real_data.sh`; see docs/REAL_DATA.md for what each step assumes.\n")
print("Classical frontal-area coefficients of a sphere from the elemental ones: "
      "CD = 4 cd; CL = 8 cm under the paper's Magnus law (8 cm S under the linear law, "
      "S = r|w|/|V|).\n")

rows = []
drops, drops_fit = load("drops.json"), load("drops_fit.json")
if drops_fit:
    sig = point_sigma(drops)
    for name, f in drops_fit["residuals"]["flights"].items():
        obj = name[len("drop_"):]
        v, s = coef(drops_fit, obj, "cd")
        rms = f["points"]["rms_m"] * math.sqrt(1.5)  # y is 0 by construction
        rows.append((obj + " (drop)", pm(v, s), "-", pm(4 * v, 4 * s if s else None, 3), "-",
                     "%.1f mm (x, z) vs noise %.1f mm" % (1e3 * rms, 1e3 * sig)))
for label, fit_name, obs_name in [
        ("table tennis, spin fixed, paper law", "table_tennis_paper.json", "table_tennis.json"),
        ("table tennis, spin fixed, linear law", "table_tennis_linear.json", "table_tennis.json"),
        ("table tennis, spin prior (60), paper law", "table_tennis_prior_paper.json",
         "table_tennis_prior.json"),
        ("table tennis, spin prior (60), linear law", "table_tennis_prior_linear.json",
         "table_tennis_prior.json"),
        ("baseball, four-seamers", "fastballs_fit.json", "fastballs.json"),
        ("baseball, all pitches", "pitches_fit.json", "pitches.json")]:
    fit, obs = load(fit_name), load(obs_name)
    if not fit:
        rows.append((label, "no result (fit did not converge)", "", "", "", ""))
        continue
    cd, scd = coef(fit, "surface", "cd")
    cm, scm = coef(fit, "surface", "cm")
    law = fit["model"]["magnus_law"]
    cl = "%.3g" % (8 * cm) if law == "paper" else "8 cm S"
    rows.append((label + " (%d flights)" % len(fit["residuals"]["flights"]), pm(cd, scd),
                 pm(cm, scm), pm(4 * cd, 4 * scd if scd else None, 3), cl,
                 "median %.1f mm vs sigma %.1f mm; chi2/dof %.3g" %
                 (1e3 * median(flight_rms(fit)), 1e3 * point_sigma(obs),
                  fit["model"]["chi2_reduced"])))
print("| data | cd | cm | CD | CL | residuals |")
print("|---|---|---|---|---|---|")
for r in rows:
    print("| " + " | ".join(r) + " |")
print("\nLiterature CD: table-tennis ball 0.4-0.5, baseball 0.3-0.35, tennis ball 0.5-0.6.\n")

# Magnus laws on SpinDOE: AIC/BIC and residuals by spin ratio.
print("## Which Magnus law do the SpinDOE flights prefer?\n")
for tag, prefix, obs_name in [("spin fixed (all flights)", "table_tennis_", "table_tennis.json"),
                              ("spin prior (60 flights)", "table_tennis_prior_",
                               "table_tennis_prior.json")]:
    p, l, obs = load(prefix + "paper.json"), load(prefix + "linear.json"), load(obs_name)
    if not (p and l):
        print("- %s: not available (a fit did not converge)\n" % tag)
        continue
    print("- %s: paper law chi2 %.6g, AIC %.6g, BIC %.6g; linear law chi2 %.6g, AIC %.6g, "
          "BIC %.6g; AIC(paper) - AIC(linear) = %.4g\n" %
          (tag, p["model"]["chi2"], p["model"]["aic"], p["model"]["bic"], l["model"]["chi2"],
           l["model"]["aic"], l["model"]["bic"], p["model"]["aic"] - l["model"]["aic"]))
    # chi2 per point by spin ratio S = r |w x V| / |V|^2 at launch.
    bins = [(0, 0.2), (0.2, 0.35), (0.35, 0.5), (0.5, 10)]
    acc = {b: [0, 0.0, 0.0, 0] for b in bins}
    for f in obs["flights"]:
        sc = f["scenario"]
        r = sc["body"]["radius"]
        v = sc["launch"]["speed"]
        w = f["_source"]["spin_measured"]
        pitch, head = math.radians(sc["launch"]["pitch_deg"]), math.radians(sc["launch"]["heading_deg"])
        u = (math.cos(pitch) * math.cos(head), math.cos(pitch) * math.sin(head), math.sin(pitch))
        wpar = sum(a * b for a, b in zip(w, u))
        wperp = math.sqrt(max(sum(a * a for a in w) - wpar * wpar, 0.0))
        S = r * wperp / v
        for b in bins:
            if b[0] <= S < b[1]:
                n = len(f["points"])
                acc[b][0] += 1
                acc[b][1] += p["residuals"]["flights"][f["name"]]["chi2"] / n
                acc[b][2] += l["residuals"]["flights"][f["name"]]["chi2"] / n
                acc[b][3] += n
    print("  | spin ratio S | flights | chi2 per point, paper | chi2 per point, linear |")
    print("  |---|---|---|---|")
    for b in bins:
        n = acc[b][0]
        if n:
            print("  | %.2f-%s | %d | %.3g | %.3g |" % (b[0], "%.2f" % b[1] if b[1] < 10 else "",
                                                      n, acc[b][1] / n, acc[b][2] / n))
    print()

inv = load("invariance.json")
if inv:
    print("## Invariance: one set of surface coefficients for every ball?\n")
    print("| object | cd | cm | identifiable |")
    print("|---|---|---|---|")
    for name, o in inv["objects"].items():
        cd = pm(o["cd"]["value"], o["cd"]["sigma"]) if "cd" in o else "-"
        cm = pm(o["cm"]["value"], o["cm"]["sigma"]) if "cm" in o else "- (no spin)"
        print("| %s | %s | %s | %s |" % (name, cd, cm, o["identifiable"]))
    w, lr = inv["wald"], inv["likelihood_ratio"]
    print("\nWald chi2 %.6g on %d dof (p = %s); likelihood ratio %.6g on %d dof (p = %s).\n" %
          (w["statistic"], w["dof"], w["p_value"], lr["statistic"], lr["dof"], lr["p_value"]))
    print("Verdict: " + inv["verdict"] + "\n")
