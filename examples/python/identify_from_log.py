"""A worked analysis to copy: identify a robot's parameters from logs, as the paper's in-situ
characterization did (§IV-A), and fly the identified model.

    python examples/python/identify_from_log.py [--out DIR] [--supported 6] [--edge 10]

1. ``sb.excite``: the identification runs, recorded as an MCAP log (the robot on a fixture with
   multisine commands, then balancing on an edge with multisines on the feed-forward), with the
   modelled sensors: the log holds what the robot's own estimator saw, not the truth.
2. ``sb.identify``: sigma_S, zeta_S, sigma_T, zeta_T, J_SM, J_TM, J_C, J_T, J_S, mu_k and c_T
   from the log's /estimate channel, given the measured masses and lengths, with 2-sigma
   intervals; printed beside Table I (which the simulated robot is), written as DIR/params.toml
   (``switchblade <command> --params DIR/params.toml`` reads it).
3. The balance scenario designed with the identified parameters, on the true robot.
"""

import argparse
from pathlib import Path

import switchblade as sb


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("out"))
    ap.add_argument("--supported", type=float, default=6.0, help="fixture part [s]")
    ap.add_argument("--edge", type=float, default=10.0, help="edge part [s]")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    log = args.out / "excitation.mcap"
    rec = sb.excite(log, supported_duration=args.supported, edge_duration=args.edge)
    print(f"excitation: {rec['messages']} messages in {log}")

    found = sb.identify([log])
    table_one = sb.Params()
    print(f"{'parameter':<9} {'identified':>11} {'± 2σ':>9} {'Table I':>9} {'error':>7}")
    for name, value in found["params"].items():
        truth = getattr(table_one, name)
        print(f"{name:<9} {value:11.4f} {found['two_sigma'][name]:9.4f} {truth:9.4f} {100 * (value / truth - 1):6.1f}%")
    print(f"condition number {found['condition_number']:.3g}, {found['rows']} equations")
    (args.out / "params.toml").write_text(found["file"])

    identified = sb.Params(**found["params"])
    run = sb.simulate("balance", params=identified, plant_params=table_one)
    print(f"balance designed with the identified parameters, on the Table I robot: {run['end']}, "
          f"RMS tread error {run['table2']['rms_tread_error']:.4f} rad")


if __name__ == "__main__":
    main()
