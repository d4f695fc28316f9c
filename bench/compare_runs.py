#!/usr/bin/python3
"""Compare two sphimpact runs field by field, output step by output step: are they the same bits?

    /usr/bin/python3 bench/compare_runs.py out/a out/b

For checking that a change of code or of build flags leaves the results alone. Why not `cmp` of
particles.h5part: that file holds only external links to steps/step_*.h5 (a killed run leaves
the steps written so far readable), and the step files carry HDF5 object times, so neither the
master file nor the step files compare byte for byte. Particles are matched by id. Prints, per
field, "same bits" or the largest difference relative to the field's largest magnitude, and
exits 0 when every field of every step is the same bits, 1 otherwise, 2 on bad input.
"""
from __future__ import annotations

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "post"))
import h5part_read  # noqa: E402


def particle_file(run_dir: str) -> str:
    path = os.path.join(run_dir, "particles.h5part")
    if not os.path.isfile(path):
        raise FileNotFoundError(f"{run_dir}: no particles.h5part there (not a run directory)")
    return path


def compare(a_dir: str, b_dir: str) -> bool:
    a_path, b_path = particle_file(a_dir), particle_file(b_dir)
    a_steps, b_steps = h5part_read.step_indices(a_path), h5part_read.step_indices(b_path)
    if a_steps != b_steps:
        print(f"different output steps: {len(a_steps)} against {len(b_steps)}")
        return False
    worst: dict[str, float] = {}
    for index in a_steps:
        a, b = h5part_read.read_step(a_path, index), h5part_read.read_step(b_path, index)
        if a.time != b.time:
            worst["(output time)"] = max(worst.get("(output time)", 0.0),
                                         abs(a.time - b.time) / max(abs(b.time), 1e-300))
        ia, ib = np.argsort(a["id"], kind="stable"), np.argsort(b["id"], kind="stable")
        if not np.array_equal(a["id"][ia], b["id"][ib]):
            print(f"step {index}: the particle ids differ")
            return False
        for name in sorted(set(a.fields) | set(b.fields)):
            if name not in a.fields or name not in b.fields:
                worst[name] = np.inf
                continue
            u, v = a[name][ia], b[name][ib]
            if np.array_equal(u, v, equal_nan=True):
                worst.setdefault(name, 0.0)
                continue
            scale = max(float(np.nanmax(np.abs(v))), np.finfo(float).tiny)
            worst[name] = max(worst.get(name, 0.0), float(np.nanmax(np.abs(u - v))) / scale)
    for name, d in worst.items():
        print(f"  {name:>14s}: " + ("same bits" if d == 0.0 else f"differs, {d:.3e} of its largest"))
    identical = all(d == 0.0 for d in worst.values())
    print(f"{len(a_steps)} output steps: " + ("the same bits" if identical else "different"))
    return identical


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("a", help="a run's output directory")
    p.add_argument("b", help="the other run's output directory")
    args = p.parse_args()
    try:
        return 0 if compare(args.a, args.b) else 1
    except (OSError, KeyError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
