"""The ``propagate`` command line.

Exit codes: 0 success; 1 a run stopped by an admissibility event; 2 bad input
(the message names the flag or key); 130 interrupted.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

EXAMPLES = {
    "solve": "example:\n  propagate solve --model curvature --nu 0.33 --sigma 0.02 --gamma0 0.1 --gamma1 1 --json",
    "run": "example:\n  propagate run runs/nano_ccts.toml",
}


class InputError(Exception):
    """Bad input from the user: printed as one line, exit code 2."""


def _json_value(v):
    if isinstance(v, float) and not math.isfinite(v):
        return str(v)
    return v


def _print_table(rows: dict) -> None:
    width = max(len(k) for k in rows)
    for k, v in rows.items():
        if isinstance(v, list):
            v = "; ".join(v) if v else "none"
        elif isinstance(v, float):
            v = f"{v:.10g}"
        print(f"{k:<{width}}  {v}")


def cmd_solve(args) -> int:
    from quasistatic import solve

    try:
        sol = solve(args.model, nu=args.nu, sigma=args.sigma, gamma0=args.gamma0,
                    gamma1=args.gamma1, formulation=args.formulation, method=args.method,
                    nodes=args.nodes, terms=args.terms, tol=args.tol)
    except ValueError as exc:
        raise InputError(str(exc)) from None
    keys = ("model", "formulation", "method", "resolution", "nu", "sigma", "gamma0", "gamma1",
            "tip_slope", "tip_curvature", "tip_stress", "opening_center", "min_opening",
            "error_estimate", "condition_number", "residual", "elapsed_s", "warnings")
    summary = sol.summary()
    out = {k: summary[k] for k in keys}
    if args.json:
        print(json.dumps({k: _json_value(v) for k, v in out.items()}))
    else:
        extra = {"admissible": summary["admissible"], "b0": summary["b0"],
                 "stress_intensity": summary["stress_intensity"],
                 "tip_energy_flux": summary["tip_energy_flux"]}
        if sol.method == "spline":
            extra["centre_load"] = sol.centre_load
        _print_table({**out, **extra})
    return 0


def cmd_run(args) -> int:
    from .scene import SceneError, load_scene
    from .simulate import simulate

    try:
        scene = load_scene(args.scene)
    except SceneError as exc:
        raise InputError(str(exc)) from None
    history = simulate(scene, progress=not args.quiet and not args.json)
    summary = history.summary()
    if args.json:
        print(json.dumps(summary, default=_json_value))
    else:
        _print_table({k: v for k, v in summary.items() if k != "events"})
        for ev in summary["events"]:
            print(f"  step {ev['step']:>5}  {ev['kind']:<20} a = {ev['half_length']:.6g}  "
                  f"load = {ev['load']:.6g}  {ev['message']}")
    return 1 if history.stopped_by_admissibility else 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="propagate",
        description="Mode-I crack growth with nanoscale surface tension (Sendova 2008).")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("solve", help="solve the static problem at a fixed crack (scaled units)",
                       description="Solve the static problem at a fixed crack length in scaled "
                                   "units (E = 1, half-length 1).",
                       epilog=EXAMPLES["solve"], formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--model", required=True, choices=("lefm", "constant", "curvature"))
    p.add_argument("--nu", required=True, type=float, help="Poisson's ratio, -1 < nu < 0.5")
    p.add_argument("--sigma", required=True, type=float, help="far-field tension / E")
    p.add_argument("--gamma0", type=float, default=0.0, help="gamma0 / (E a) (default 0)")
    p.add_argument("--gamma1", type=float, default=0.0, help="gamma1 / (E a^2) (default 0)")
    p.add_argument("--formulation", choices=("consistent", "printed"), default="consistent",
                   help="shear face condition of model curvature (default consistent)")
    p.add_argument("--method", default="auto",
                   help="auto (default), closed-form, chebyshev, spectral, galerkin, spline")
    res = p.add_mutually_exclusive_group()
    res.add_argument("--nodes", type=int, help="spline intervals N on [0, 1] (method spline)")
    res.add_argument("--terms", type=int, help="series unknowns (chebyshev, spectral, galerkin)")
    p.add_argument("--tol", type=float, help="relative tolerance on the tip quantity")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_solve)

    p = sub.add_parser("run", help="run a growth simulation described by a scene file",
                       description="Run a load-ramp growth simulation described by a TOML scene.",
                       epilog=EXAMPLES["run"], formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scene", help="scene file (TOML), see runs/")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    p.set_defaults(func=cmd_run)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except InputError as exc:
        print(f"propagate {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"propagate {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
