#!/usr/bin/env bash
# Fits on the real measurements in ../shared/datasets/real (or the folder
# given as $1, or else in $AEROFIT_REAL_DATA, as for the tests): imports them, fits the table-tennis (SpinDOE), baseball
# (Statcast) and dropped-ball (OSP Tracker) data, compares the two Magnus
# laws, and tests cross-object invariance with the paper's balls. Outputs in
# build/real_data/ (JSON, PNG, summary.md); docs/REAL_DATA.md explains them.
# Takes about 5-10 minutes on one core (the full Statcast fit is the longest).
set -euo pipefail
cd "$(dirname "$0")/.."
REAL="${1:-${AEROFIT_REAL_DATA:-../shared/datasets/real}}"
if [ ! -d "$REAL" ]; then
  echo "real_data.sh: $REAL is absent (the real measurements are not shipped)" >&2
  exit 2
fi
bash tools/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j"$(nproc)" --target aerofit
A=./build/tools/aerofit
OUT=build/real_data
mkdir -p "$OUT"
run() { echo "+ $*" >&2; "$@"; }

# Dropped balls: each its own cd.
run $A import tracker "$REAL/ball_drop_tracker" --out "$OUT/drops.json"
run $A fit "$OUT/drops.json" --free cd --per-object --out "$OUT/drops_fit.json" 2> "$OUT/drops_fit.txt"

# Table tennis: spin fixed to the measured vector, both Magnus laws.
run $A import spindoe "$REAL/spindoe_table_tennis_trajectories" --out "$OUT/table_tennis.json"
for law in paper linear; do
  run $A fit "$OUT/table_tennis.json" --free cd,cm --magnus-law $law \
    --out "$OUT/table_tennis_$law.json" 2> "$OUT/table_tennis_$law.txt"
done
# Spin free with a prior at the measured vector, on the first 60 flights (all
# 206 converge since stop 26, in about a minute: docs/REAL_DATA.md).
run $A import spindoe "$REAL/spindoe_table_tennis_trajectories" --spin prior --max-flights 60 \
  --out "$OUT/table_tennis_prior.json"
for law in paper linear; do
  run $A fit "$OUT/table_tennis_prior.json" --free cd,cm --magnus-law $law \
    --out "$OUT/table_tennis_prior_$law.json" 2> "$OUT/table_tennis_prior_$law.txt" || true
done

# The measured spin with its error (spin_prior, docs/REAL_DATA.md "Measured
# spin with its error"): per-flight fits with the spin fixed and free in the
# SpinDOE paper's error; the four-seamers pooled with and without it.
run $A import spindoe "$REAL/spindoe_table_tennis_trajectories" --spin prior \
  --out "$OUT/table_tennis_spin_prior.json"
run $A fit "$OUT/table_tennis.json" --free cd,cm --per-flight \
  --out "$OUT/table_tennis_pf_fixed.json" 2> "$OUT/table_tennis_pf_fixed.txt"
run $A fit "$OUT/table_tennis_spin_prior.json" --free cd,cm --per-flight \
  --out "$OUT/table_tennis_pf_spin_prior.json" 2> "$OUT/table_tennis_pf_spin_prior.txt"
run $A import statcast "$REAL/statcast_ohtani_2025_pitches.csv" --pitch-types FF --spin prior \
  --out "$OUT/fastballs_spin_prior.json"
run $A fit "$OUT/fastballs_spin_prior.json" --free cd,cm \
  --out "$OUT/fastballs_spin_prior_fit.json" 2> "$OUT/fastballs_spin_prior_fit.txt" || true

# Coefficient laws: does the Magnus lift depend on the spin ratio? (AIC, BIC,
# 5-fold cross-validation over flights; docs/REAL_DATA.md.)
run $A compare "$OUT/table_tennis.json" --laws datasets/laws/table_tennis_magnus_laws.json \
  --free cd,cm --out "$OUT/table_tennis_laws.json" --plot "$OUT/table_tennis_laws.png" \
  --per-flight-points 2> "$OUT/table_tennis_laws.txt"
run $A compare "$OUT/table_tennis_prior.json" \
  --laws datasets/laws/table_tennis_prior_magnus_laws.json --free cd,cm \
  --out "$OUT/table_tennis_prior_laws.json" 2> "$OUT/table_tennis_prior_laws.txt" || true

# Baseball: four-seam fastballs (the most active spin), and all pitches.
run $A import statcast "$REAL/statcast_ohtani_2025_pitches.csv" --pitch-types FF \
  --out "$OUT/fastballs.json"
run $A fit "$OUT/fastballs.json" --free cd,cm --out "$OUT/fastballs_fit.json" 2> "$OUT/fastballs_fit.txt"
run $A compare "$OUT/fastballs.json" --laws datasets/laws/fastball_laws.json --free cd,cm \
  --out "$OUT/fastballs_laws.json" --plot "$OUT/fastballs_laws.png" 2> "$OUT/fastballs_laws.txt"
run $A import statcast "$REAL/statcast_ohtani_2025_pitches.csv" --out "$OUT/pitches.json"
run $A fit "$OUT/pitches.json" --free cd,cm --out "$OUT/pitches_fit.json" 2> "$OUT/pitches_fit.txt"

# The verdict: one set of surface coefficients for every ball?
run $A invariance "$OUT/table_tennis.json" "$OUT/fastballs.json" "$OUT/drops.json" \
  datasets/paper/observations/balls.json --free cd,cm \
  --out "$OUT/invariance.json" --plot "$OUT/invariance.png" 2> "$OUT/invariance.txt"
# The same verdict with laws: one curve cd(Re), or one line cm(S), for every
# ball? (datasets/laws/invariance_real_laws.json; docs/REAL_DATA.md.)
for law in cd_re cm_s; do
  case $law in
    cd_re) candidate="cd linear in Re" ;;
    cm_s) candidate="cm linear in S" ;;
  esac
  run $A invariance "$OUT/table_tennis.json" "$OUT/fastballs.json" "$OUT/drops.json" \
    datasets/paper/observations/balls.json --free cd,cm \
    --laws datasets/laws/invariance_real_laws.json --candidate "$candidate" \
    --out "$OUT/invariance_$law.json" --plot "$OUT/invariance_$law.png" \
    2> "$OUT/invariance_$law.txt"
done

if command -v python3 > /dev/null; then
  python3 tools/scripts/real_data_summary.py "$OUT" > "$OUT/summary.md"
  echo "real_data.sh: results in $OUT (summary: $OUT/summary.md)" >&2
else
  echo "real_data.sh: results in $OUT (python3 is absent: no summary.md)" >&2
fi
