#!/usr/bin/env python3
"""An exact certificate of a RankSVM fit (DESIGN §4), independent of f64.

    swarm-ppl rank fit FILE --c-convention sum --model model.json
    python3 scripts/exact-certificate.py FILE model.json

Reads the SVM^rank file (pairs within each qid, the higher target
preferred, equal targets no pair: SVM^rank's rule) and the model's w, α and
C_eff, and evaluates in rational arithmetic (every f64 is an exact
fraction): (P)'s objective P(w) = ½‖w‖² + C·Σ max(0, 1 − ⟨w, d_p⟩), and the
dual D(α) = Σα − ½‖Σ α_p d_p‖², which for any α in [0, C] is a lower bound
on the optimum (weak duality). So the optimum lies in [D(α), P(w)] whatever
rounding the solver did. Prints one line of JSON.
"""
import json
import sys
from collections import defaultdict
from fractions import Fraction


def pairs_of(path):
    """(preferred, other) feature dicts, in the file's order of qids."""
    by_qid = defaultdict(list)
    with open(path) as f:
        for line in f:
            fields = line.split("#", 1)[0].split()
            if not fields:
                continue
            target, qid = float(fields[0]), fields[1]
            features = {}
            for token in fields[2:]:
                index, value = token.split(":")
                features[int(index) - 1] = Fraction(float(value))
            by_qid[qid].append((target, features))
    pairs = []
    for items in by_qid.values():
        for i, (ti, fi) in enumerate(items):
            for tj, fj in items[:i]:
                if ti > tj:
                    pairs.append((fi, fj))
                elif tj > ti:
                    pairs.append((fj, fi))
    return pairs


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: exact-certificate.py TRAIN_FILE MODEL_JSON")
    pairs = pairs_of(sys.argv[1])
    with open(sys.argv[2]) as f:
        model = json.load(f)["model"]
    w = [Fraction(x) for x in model["w"]]
    alpha = [Fraction(a) for a in model["alpha"]]
    c = Fraction(model["c_effective"])
    if len(alpha) != len(pairs):
        sys.exit(f"{sys.argv[2]}: {len(alpha)} dual variables for {len(pairs)} pairs")

    def dot(features, v):
        return sum((x * v[i] for i, x in features.items() if i < len(v)), Fraction(0))

    margins = [dot(p, w) - dot(o, w) for p, o in pairs]
    primal = sum(x * x for x in w) / 2 + c * sum(max(Fraction(0), 1 - m) for m in margins)
    dims = max([len(w)] + [i + 1 for p, o in pairs for i in list(p) + list(o)])
    w_alpha = [Fraction(0)] * dims
    for a, (p, o) in zip(alpha, pairs):
        for i, x in p.items():
            w_alpha[i] += a * x
        for i, x in o.items():
            w_alpha[i] -= a * x
    dual = sum(alpha) - sum(x * x for x in w_alpha) / 2
    print(json.dumps({
        "train": sys.argv[1],
        "pairs": len(pairs),
        "objective_reported": model["objective"],
        "primal_exact": float(primal),
        "dual_exact": float(dual),
        "relative_gap_exact": float((primal - dual) / primal) if primal else 0.0,
    }))


if __name__ == "__main__":
    main()
