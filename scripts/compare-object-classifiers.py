#!/usr/bin/python3
"""scikit-learn's k-NN, SVM and random forest on a ToF Workbench descriptor table, on exactly
the folds ToF Workbench used (the CSV's 'fold' column: folds by object instance or by view).

Make the CSV with
    tofcli objects crossval INPUTS --descriptors-csv table.csv ...   (the folds of that run)
or  tofcli objects describe INPUTS --csv table.csv [--folds 10 --folds-by instance]
then
    /usr/bin/python3 scripts/compare-object-classifiers.py table.csv [--json out.json]

Or learn on one table and test on others (seed 001's protocol, `tofcli objects crossval --test-on`),
every table described with the same model's codebook so their dsift columns agree:
    tofcli objects train TRAIN -o m.json
    tofcli objects describe TRAIN --codebook-from m.json --csv train.csv
    tofcli objects describe TEST --codebook-from m.json --csv test.csv
    /usr/bin/python3 scripts/compare-object-classifiers.py train.csv --test test.csv [--test test2.csv ...]
(the 'fold' columns are then ignored; the tables' descriptor columns must be the same).

Columns are <kind>_<i> (hod, sd, hs, dsift, scd, cld, ehd, hu, shape), then instance, view, fold,
class. The descriptor sets are those of `tofcli objects crossval` (the third seed's Table 2 and the
first seed's), restricted to the kinds the table holds. Debian 12: apt install python3-sklearn.
"""
import argparse
import csv
import json
import sys

import numpy as np
from sklearn.ensemble import RandomForestClassifier
from sklearn.neighbors import KNeighborsClassifier
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.svm import SVC

DEFAULT_SETS = ("HOD=hod;SD=sd;3D=hod,sd;2D=hs,dsift;ALL001=hod,sd,hs,dsift;"
                "SH=hu,shape;EHD=ehd;SCD=scd;SESH=scd,ehd,hu,shape;CLD58=cld;SCESH=scd,cld,ehd,hu,shape")


def parse_sets(text):
    sets = []
    for item in filter(None, text.split(";")):
        name, _, kinds = item.partition("=")
        if not kinds:
            kinds, name = name, name.replace(",", "+")
        sets.append((name, kinds.split(",")))
    return sets


def read_table(path):
    """(descriptor column names, X, classes y, folds) of a tofcli descriptor CSV."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or len(rows) < 2:
        sys.exit(f"{path}: no rows")
    header, data = rows[0], rows[1:]
    for col in ("instance", "view", "fold", "class"):
        if col not in header:
            sys.exit(f"{path}: no '{col}' column (write it with tofcli objects describe --csv or crossval --descriptors-csv)")
    n_desc = header.index("instance")
    X = np.array([[float(v) for v in r[:n_desc]] for r in data], dtype=np.float64)
    if not np.all(np.isfinite(X)):
        sys.exit(f"{path}: a descriptor value is not finite")
    y = np.array([r[header.index("class")] for r in data])
    folds = np.array([int(r[header.index("fold")]) for r in data])
    return header[:n_desc], X, y, folds



def usable_sets(sets_arg, names, kinds_present):
    """The descriptor sets asked for whose kinds the table has: (name, kinds, column indices)."""
    for set_name, kinds in parse_sets(sets_arg):
        if all(k in kinds_present for k in kinds):
            yield set_name, kinds, [i for i, c in enumerate(names) if c.split("_")[0] in kinds]

def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("--sets", default=DEFAULT_SETS, help="NAME=kind,kind;... (default: tofcli objects crossval's)")
    ap.add_argument("--json", help="write the accuracies here")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--k", type=int, default=3, help="k-NN neighbours (ToF Workbench's default: 3)")
    ap.add_argument("--test", action="append", default=[], metavar="CSV",
                    help="learn on every row of the first table and test on this one's (repeat for several; no folds)")
    args = ap.parse_args()

    names, X, y, folds = read_table(args.csv)
    kinds_present = sorted({c.split("_")[0] for c in names})
    tests = []
    for path in args.test:
        t_names, t_X, t_y, _ = read_table(path)
        if t_names != names:
            sys.exit(f"{path}: its descriptor columns are not those of {args.csv} (describe both with the same --descriptors "
                     f"and --codebook-from)")
        unseen = sorted(set(t_y) - set(y))
        if unseen:
            print(f"note: {path}: classes not in {args.csv} (always wrong): {', '.join(unseen)}")
        tests.append((path, t_X, t_y))

    classifiers = {
        "knn": lambda: make_pipeline(StandardScaler(), KNeighborsClassifier(n_neighbors=args.k)),
        "svm": lambda: make_pipeline(StandardScaler(), SVC(kernel="rbf", C=10.0, gamma="scale", random_state=args.seed)),
        "rf": lambda: RandomForestClassifier(n_estimators=100, random_state=args.seed, n_jobs=1),
    }
    if tests:
        train_test(args, classifiers, names, kinds_present, X, y, tests)
        return
    results = []
    unique_folds = sorted(set(folds))
    print(f"{args.csv}: {len(y)} objects, {len(set(y))} classes, {len(unique_folds)} folds (the table's 'fold' column)")
    print(f"{'Accuracy(%)':<12}" + "".join(f" {c:>8}" for c in classifiers) + "   kinds")
    for set_name, kinds, cols in usable_sets(args.sets, names, kinds_present):
        line = f"{set_name:<12}"
        for cname, make in classifiers.items():
            correct = 0
            for f in unique_folds:
                train, test = folds != f, folds == f
                if len(set(y[train])) < 2:
                    sys.exit(f"fold {f}: fewer than two classes to train on")
                model = make().fit(X[train][:, cols], y[train])
                correct += int((model.predict(X[test][:, cols]) == y[test]).sum())
            acc = correct / len(y)
            results.append({"set": set_name, "kinds": ",".join(kinds), "classifier": cname, "correct": correct,
                            "total": int(len(y)), "accuracy": acc})
            line += f" {100 * acc:8.2f}"
        print(line + "   " + ",".join(kinds))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"csv": args.csv, "objects": int(len(y)), "folds": len(unique_folds), "cells": results}, f, indent=1)


def train_test(args, classifiers, names, kinds_present, X, y, tests):
    """Each set x classifier fitted once on the whole first table, scored on each test table."""
    print(f"{args.csv}: {len(y)} objects, {len(set(y))} classes (learn); " +
          "; ".join(f"T{i + 1} = {p}: {len(t_y)} objects" for i, (p, _, t_y) in enumerate(tests)))
    print(f"{'Accuracy(%)':<12}" + "".join(f" {c + ' T' + str(i + 1):>9}" for c in classifiers for i in range(len(tests))) +
          "   kinds")
    results = []
    for set_name, kinds, cols in usable_sets(args.sets, names, kinds_present):
        line = f"{set_name:<12}"
        for cname, make in classifiers.items():
            model = make().fit(X[:, cols], y)
            for path, t_X, t_y in tests:
                correct = int((model.predict(t_X[:, cols]) == t_y).sum())
                acc = correct / len(t_y)
                results.append({"test": path, "set": set_name, "kinds": ",".join(kinds), "classifier": cname,
                                "correct": correct, "total": int(len(t_y)), "accuracy": acc})
                line += f" {100 * acc:9.2f}"
        print(line + "   " + ",".join(kinds))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"train": args.csv, "objects": int(len(y)), "tests": [p for p, _, _ in tests], "cells": results}, f, indent=1)


if __name__ == "__main__":
    main()
