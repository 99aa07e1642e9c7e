#!/usr/bin/env bash
# Training and prediction of the forest engine beside OpenCV's RTrees (tofcli forest-bench)
# and scikit-learn's RandomForestClassifier (Debian's python3-sklearn, importable only from
# /usr/bin/python3), on the same .npy matrices, 2 threads each. Usage:
#   scripts/compare-forest-peers.sh [build dir]   (default build/ci)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build/ci}"
if ! /usr/bin/python3 -c "import sklearn" 2> /dev/null; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends python3-sklearn
fi
data=$(mktemp -d)
trap 'rm -rf "$data"' EXIT
"$build/app/tofcli/tofcli" forest-bench --threads 2 --out "$data" | tee "$data/tof.txt"
/usr/bin/python3 - "$data" <<'PY'
import re, sys, time, numpy as np
from sklearn.ensemble import RandomForestClassifier
d = sys.argv[1]
X, y = np.load(d + "/train_x.npy"), np.load(d + "/train_y.npy")
Xt, yt = np.load(d + "/test_x.npy"), np.load(d + "/test_y.npy")
best_fit = best_pred = 1e9
accs = []
for r in range(3):
    rf = RandomForestClassifier(n_estimators=5, max_depth=10, max_samples=0.25, bootstrap=True,
                                max_features="sqrt", n_jobs=2, random_state=r)
    t0 = time.perf_counter(); rf.fit(X, y); best_fit = min(best_fit, time.perf_counter() - t0)
    t0 = time.perf_counter(); p = rf.predict(Xt); best_pred = min(best_pred, time.perf_counter() - t0)
    accs.append(float((p == yt).mean()))
print("scikit-learn   train %.3f s  predict %.1f ms (%.3f us/row)  mean held-out accuracy %.4f"
      % (best_fit, 1000 * best_pred, 1e6 * best_pred / len(yt), sum(accs) / len(accs)))
# The ratios of this run (the issue's targets: training 5x, prediction 10x per row).
ours = re.search(r"tof forest\s+train ([0-9.]+) s\s+predict ([0-9.]+) ms \(([0-9.]+) us/row\)", open(d + "/tof.txt").read())
if ours:
    train, row = float(ours.group(1)), float(ours.group(3))
    print("this run: tof forest trains %.1fx and predicts %.1fx (per row) as fast as scikit-learn"
          % (best_fit / train, 1e6 * best_pred / len(yt) / row))
PY
