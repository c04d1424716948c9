"""The design study's runs four ways: here one after another, on sb-sim's rayon pool of 1 and 2
threads, and on a Dask LocalCluster of 2 worker processes; runs per second of each, and a check
that every way gives the same rows.

The runs are those of ``switchblade study --singles`` over noise seeds: Table I and each single
change of the study (m_C, L_C, L_T, mu_k = mu_s, c_T = c_s, sigma_S, four factors each), each
candidate climbing the 0.178 m step on its own plan (``sb.plan``) with the modelled sensors and
the Kalman filter, seeds 1..N with encoder errors on the even ones.

    python examples/python/design_study_throughput.py [--seeds 20] [--candidates 25]

(needs the test requirements: pandas, distributed)
"""

import argparse

import switchblade as sb
from four_runners import run_four_ways

#: The study's changes (sb-sim design_study::CHANGES), and what changes with each.
CHANGES = (
    ("m_C", (0.9, 0.75, 0.5, 0.25), ()),
    ("L_C", (1.1, 1.25, 1.5, 2.0), ()),
    ("L_T", (0.9, 0.75, 0.5, 0.25), ()),
    ("mu_k", (0.9, 0.75, 0.5, 0.25), ("mu_s",)),
    ("c_T", (0.9, 0.75, 0.5, 0.25), ("c_s",)),
    ("sigma_S", (1.1, 1.25, 1.5, 2.0), ()),
)


def candidates():
    """(label, parameter overrides) for Table I and each single change."""
    base = sb.Params()
    yield "Table I", {}
    for name, factors, companions in CHANGES:
        for f in factors:
            yield f"{name} x{f}", {n: getattr(base, n) * f for n in (name, *companions)}


def points(seeds: int, limit: int):
    """The sweep points: each candidate with a plan, over the seeds."""
    out = []
    for label, overrides in list(candidates())[:limit]:
        try:
            plan = sb.plan(sb.Params(**overrides))
        except sb.PlanError:
            continue  # no path for this robot: nothing to fly (the study reports it)
        for seed in range(1, seeds + 1):
            out.append({"scenario": "climb", "params": overrides, "plan": plan, "seed": seed,
                        "encoder_errors": seed % 2 == 0, "candidate": label})
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--candidates", type=int, default=25)
    args = ap.parse_args()
    pts = points(args.seeds, args.candidates)
    labels = [p.pop("candidate") for p in pts]
    reference = run_four_ways(pts, warm=2)
    per = reference.assign(candidate=labels).groupby("candidate", sort=False)["completed"].agg(["sum", "count"])
    print(f"identical rows from every runner; {int(reference['completed'].sum())} of {len(pts)} runs completed")
    for label, row in per.iterrows():
        print(f"  {label:<14} {int(row['sum'])}/{int(row['count'])}")


if __name__ == "__main__":
    main()
