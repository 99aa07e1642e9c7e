#!/usr/bin/env bash
# Training and prediction of the forest engine, with random thresholds and with the histogram
# threshold search, beside OpenCV's RTrees (tofcli forest-bench), scikit-learn's
# RandomForestClassifier (Debian's python3-sklearn) and, when python3-xgboost is installed,
# XGBoost's histogram random forest (XGBRFClassifier, tree_method "hist"), on the same .npy
# matrices, 2 threads each (the Python packages are importable only from /usr/bin/python3).
# Usage:
#   scripts/compare-forest-peers.sh [build dir] [bins]   (defaults: build/ci, 64)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build/ci}"
bins="${2:-64}"
if ! /usr/bin/python3 -c "import sklearn" 2> /dev/null; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends python3-sklearn
fi
data=$(mktemp -d)
trap 'rm -rf "$data"' EXIT
"$build/app/tofcli/tofcli" forest-bench --threads 2 --out "$data" | tee "$data/tof-random.txt"
# The same data again (generated from fixed seeds); RTrees once is enough.
"$build/app/tofcli/tofcli" forest-bench --threads 2 --no-opencv --threshold-search histogram --bins "$bins" |
  tee "$data/tof-histogram.txt"
/usr/bin/python3 - "$data" "$bins" <<'PY'
import re, sys, time, numpy as np
from sklearn.ensemble import RandomForestClassifier
d, bins = sys.argv[1], int(sys.argv[2])
X, y = np.load(d + "/train_x.npy"), np.load(d + "/train_y.npy")
Xt, yt = np.load(d + "/test_x.npy"), np.load(d + "/test_y.npy")

def run(make, name):
    best_fit = best_pred = 1e9
    accs = []
    for r in range(3):
        model = make(r)
        t0 = time.perf_counter(); model.fit(X, y); best_fit = min(best_fit, time.perf_counter() - t0)
        t0 = time.perf_counter(); p = model.predict(Xt); best_pred = min(best_pred, time.perf_counter() - t0)
        accs.append(float((p == yt).mean()))
    print("%-14s train %.3f s  predict %.1f ms (%.3f us/row)  mean held-out accuracy %.4f"
          % (name, best_fit, 1000 * best_pred, 1e6 * best_pred / len(yt), sum(accs) / len(accs)))
    return best_fit, 1e6 * best_pred / len(yt)

peers = {"scikit-learn": run(lambda r: RandomForestClassifier(
    n_estimators=5, max_depth=10, max_samples=0.25, bootstrap=True, max_features="sqrt", n_jobs=2,
    random_state=r), "scikit-learn")}
try:
    import xgboost
    # The same forest as far as XGBoost has one: 5 trees per class in one round, depth 10, a
    # quarter of the rows per tree, 10 of the 100 columns per node, `bins` histogram bins.
    peers["XGBoost"] = run(lambda r: xgboost.XGBRFClassifier(
        n_estimators=5, max_depth=10, subsample=0.25, colsample_bynode=0.1, tree_method="hist",
        max_bin=bins, n_jobs=2, random_state=r), "xgboost rf")
except ImportError:
    print("(XGBoost not installed: apt-get install python3-xgboost to compare with its histogram forest)")
# The ratios of this run (the issue's targets against scikit-learn: training 5x, prediction 10x per row).
for search in ("random", "histogram"):
    ours = re.search(r"tof forest\s+train ([0-9.]+) s\s+predict ([0-9.]+) ms \(([0-9.]+) us/row\)",
                     open("%s/tof-%s.txt" % (d, search)).read())
    if not ours:
        continue
    train, row = float(ours.group(1)), float(ours.group(3))
    for name, (fit, pred_row) in peers.items():
        print("this run, %s thresholds: tof forest trains %.1fx and predicts %.1fx (per row) as fast as %s"
              % (search, fit / train, pred_row / row, name))
PY
