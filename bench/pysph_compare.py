#!/usr/bin/python3
"""PySPH side by side: Debian python3-pysph's solid-mechanics examples (oscillating_plate,
rings, taylor_bar) and the same set-ups as our scenes (setups/pysph/*.toml: same particles,
material, h and kernel where we have the option), both serial (OMP_NUM_THREADS=1, our
--threads 1), in one run: particle-steps per second of each, their ratio, and the error of each.

PySPH runs through bench/pysph_driver.py (the unmodified example plus a per-step probe). Its
rate: all particles (walls included, as in ours) x steps / step time, after its setup (which
compiles the example) and the first WARMUP_STEPS steps. Ours: particles x steps / the stage
timers' time ("steps") and / the run's whole wall time including setup and output ("wall").
PySPH steps at a fixed dt far below its CFL limit (plate 1e-5 s, rings 1e-8 s, Taylor 1e-9 s),
ours at CFL 0.3, so the table also gives the wall time per simulated millisecond/microsecond.

Errors (the same measure on both codes):
  oscillating_plate  period of the tip's transverse velocity, T = 2 (c_n - c_1)/(n - 1) over
                     its zero crossings c, against the thin-plate 0.2541 s; both codes run to
                     the same simulated time (full: 0.26 s, two crossings: half a period).
  rings              drift of the mechanical energy, kinetic + elastic sum V (p^2/2K + s:s/4G):
                     max |E(t) - E(0)| / E(0) over the run (PySPH: every 100 steps; ours: at
                     its outputs), both to the same simulated time.
  taylor_bar         none (speed only, see setups/pysph/taylor_bar.toml).
Ours runs twice on the plate: as PySPH (no kernel-gradient correction) and with our
kernel-gradient correction and corrected momentum (numerics.corrected_momentum).
--quick: a few hundred steps of each, speed only (ours then runs as many steps as PySPH, not
the same simulated time; so does the Taylor bar always). Outputs under --work-dir: pysph_compare.md
and pysph_compare.json.
"""
from __future__ import annotations

import json
import math
import os
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_common as bc  # noqa: E402
from error_vs_time import PLATE_PERIOD, period_from_crossings, zero_crossings  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
WARMUP_STEPS = 10
PYTHON = "/usr/bin/python3"
RUBBER_E, RUBBER_NU = 1e7, 0.3975  # setups/pysph/rings.toml, PySPH's rings.py

# name: (our scene, PySPH fixed dt, full steps, quick steps, time unit for the table)
CASES = {
    "oscillating_plate": ("setups/pysph/oscillating_plate.toml", 1e-5, 26000, 300, 1e-3),
    "rings": ("setups/pysph/rings.toml", 1e-8, 2000, 60, 1e-6),
    "taylor_bar": ("setups/pysph/taylor_bar.toml", 1e-9, 3000, 300, 1e-6),
}
# Ours runs its default kick-drift-kick integrator (one evaluation a step, as PySPH's own
# integrators for these examples take; docs/solver.md); each case also with the two-evaluation
# midpoint, the rest as PySPH; and with dormant particles off, so that every particle is
# computed every step as PySPH computes it (with them on, particles at rest or in rigid motion
# are skipped and still count as particle-steps: the rings approach each other in rigid motion
# until they meet, so the quick window of the rings is mostly skipped).
MIDPOINT = {"numerics.integrator": "midpoint"}
EVERY_PARTICLE = {"numerics.dormant_particles": False}
OUR_VARIANTS = {
    "oscillating_plate": {"as PySPH": {}, "as PySPH, every particle": EVERY_PARTICLE,
                          "as PySPH, midpoint": MIDPOINT,
                          "kgc + corrected momentum": {
                              "numerics.kernel_gradient_correction": True,
                              "numerics.corrected_momentum": True}},
    "rings": {"as PySPH": {}, "as PySPH, every particle": EVERY_PARTICLE,
              "as PySPH, midpoint": MIDPOINT},
    "taylor_bar": {"as PySPH": {}, "as PySPH, every particle": EVERY_PARTICLE,
                   "as PySPH, midpoint": MIDPOINT},
}
PLATE_OUTPUT = 2.5e-3  # s between our outputs: the tip history
RINGS_OUTPUTS = 10
SPEED_ONLY_INTERVAL = 1.0  # s: beyond every scene's end time, so output at start and end only


def run_pysph(name: str, steps: int, tf: float, work: str) -> dict:
    work = os.path.abspath(work)  # the driver runs in `work`: a relative --json would land below it
    os.makedirs(work, exist_ok=True)
    out = os.path.join(work, f"pysph_{name}.json")
    cmd = [PYTHON, os.path.join(HERE, "pysph_driver.py"), name, "--max-steps", str(steps),
           "--tf", repr(tf), "--json", out, "--work-dir", work]
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=work,
                          env=dict(os.environ, OMP_NUM_THREADS="1"))
    if proc.returncode != 0 or not os.path.isfile(out):
        tail = proc.stderr.strip().splitlines()[-1:] or ["no message"]
        raise bc.PostError(f"PySPH {name} failed (exit {proc.returncode}): {tail[0]}")
    with open(out) as f:
        return json.load(f)


def pysph_rate(rec: dict, clock: str = "wall") -> tuple[float, float]:
    """(particle-steps/s after the warm-up, step seconds measured) on the wall or CPU clock."""
    n = sum(rec["particles"].values())
    c = rec[clock]
    if len(c) <= WARMUP_STEPS + 1:
        return math.nan, math.nan
    seconds = c[-1] - c[WARMUP_STEPS]
    return n * (len(c) - 1 - WARMUP_STEPS) / seconds, seconds


def mechanical_energy(steps, K: float, G: float) -> list[tuple[float, float]]:
    """(t, kinetic + elastic energy) of every output step of our run (2D plane)."""
    out = []
    for s in steps:
        f = {k: np.asarray(s[k]) for k in ("mass", "rho", "vx", "vy", "p", "sxx", "syy",
                                            "szz", "sxy")}
        kin = 0.5 * f["mass"] * (f["vx"] ** 2 + f["vy"] ** 2)
        ss = f["sxx"] ** 2 + f["syy"] ** 2 + f["szz"] ** 2 + 2.0 * f["sxy"] ** 2
        el = f["mass"] / f["rho"] * (f["p"] ** 2 / (2.0 * K) + ss / (4.0 * G))
        out.append((s.time, float(np.sum(kin + el))))
    return out


def energy_drift(history) -> float:
    e0 = history[0][1]
    return max(abs(e - e0) for _, e in history) / e0 if e0 > 0 else math.nan


def rubber_moduli() -> tuple[float, float]:
    return (RUBBER_E / (3.0 * (1.0 - 2.0 * RUBBER_NU)), RUBBER_E / (2.0 * (1.0 + RUBBER_NU)))


def pysph_error(name: str, rec: dict) -> tuple[str, float, float]:
    """(measure, value, relative error) of the PySPH run."""
    if name == "oscillating_plate":
        period = period_from_crossings(zero_crossings(rec["t"], rec["tip_v"]))
        return "period s", period, abs(period - PLATE_PERIOD) / PLATE_PERIOD
    if name == "rings":
        drift = energy_drift(list(zip(rec["energy_t"], rec["energy"])))
        return "energy drift", drift, drift
    return "-", math.nan, math.nan


def our_error(name: str, res: bc.RunResult) -> tuple[str, float, float]:
    if name == "oscillating_plate":
        run, steps = bc.read_steps(res, ["x", "y", "vy", "id", "kind"])
        x0, y0 = np.asarray(steps[0]["x"]), np.asarray(steps[0]["y"])
        tip = np.asarray(steps[0]["id"])[np.argmin(np.hypot(x0 - 0.2, y0))]
        t = [s.time for s in steps]
        v = [float(np.asarray(s["vy"])[np.asarray(s["id"]) == tip][0]) for s in steps]
        period = period_from_crossings(zero_crossings(t, v))
        return "period s", period, abs(period - PLATE_PERIOD) / PLATE_PERIOD
    if name == "rings":
        _, steps = bc.read_steps(res)
        drift = energy_drift(mechanical_energy(steps, *rubber_moduli()))
        return "energy drift", drift, drift
    return "-", math.nan, math.nan


def our_schedule(name: str, steps: int, tf: float, quick: bool) -> dict:
    """Run overrides for our side. With an error to compare: PySPH's simulated time, outputs
    for the observable. Speed only (--quick, Taylor): as many steps as PySPH's, within the
    scene's end time, output at the start and the end only."""
    if quick or name == "taylor_bar":
        return {"run.max_steps": steps, "run.output_interval": SPEED_ONLY_INTERVAL}
    interval = PLATE_OUTPUT if name == "oscillating_plate" else tf / RINGS_OUTPUTS
    return {"run.end_time": tf, "run.output_interval": interval}


def compare(args) -> list[list]:
    binary = bc.check_binary(args.binary)
    rows = []
    for name, (scene_rel, dt, full, quick, unit) in CASES.items():
        if args.cases and name not in args.cases:
            continue
        steps = quick if args.quick else full
        tf = steps * dt
        work = os.path.join(args.work_dir, "pysph_compare", name)
        rec = run_pysph(name, steps, tf * (1.0 + 1e-9), work)
        p_rate, p_seconds = pysph_rate(rec)
        p_cpu_rate, _ = pysph_rate(rec, "cpu")
        p_n = sum(rec["particles"].values())
        measure, p_value, p_err = (pysph_error(name, rec) if not args.quick
                                   else ("-", math.nan, math.nan))
        per_unit = p_seconds / (rec["t"][-1] - rec["t"][WARMUP_STEPS]) * unit
        rows.append([name, "PySPH 1.0b1", p_n, rec["neighbours"], len(rec["t"]), rec["t"][-1],
                     p_seconds, p_rate, math.nan, p_cpu_rate, per_unit, measure, p_value, p_err,
                     1.0, 1.0])
        print(f"  PySPH {name}: {p_n} particles, {p_rate:.3e} particle-steps/s", flush=True)
        scene = bc.scene_path(scene_rel)
        for variant, sets in OUR_VARIANTS[name].items():
            out = os.path.join(work, "ours_" + variant.replace(" ", "_").replace("+", "and"))
            run_sets = {**our_schedule(name, steps, tf, args.quick), **sets}
            res = bc.run_scene(binary, scene, out, run_sets, threads=1)
            if not res.ok:
                rows.append([name, f"sphimpact {variant}", res.particles, math.nan, res.steps,
                             math.nan, res.wall, math.nan, math.nan, math.nan, math.nan,
                             res.message, math.nan, math.nan, math.nan, math.nan])
                continue
            rate_steps = res.particles * res.steps / res.step_seconds
            rate_wall = res.particles * res.steps / res.wall
            rate_cpu = res.particles * res.steps / res.cpu
            _, first = bc.read_steps_first(res, ["x", "y", "h"])
            nb = bc.neighbours_per_particle(
                np.column_stack([first["x"], first["y"]]), np.asarray(first["h"]))
            measure, value, err = (our_error(name, res) if not args.quick
                                   else ("-", math.nan, math.nan))
            sim = float(res.summary.get("simulated_time_s", tf))
            rows.append([name, f"sphimpact {variant}", res.particles, nb, res.steps, sim,
                         res.wall, rate_steps, rate_wall, rate_cpu, res.wall / sim * unit,
                         measure, value, err, rate_steps / p_rate, rate_cpu / p_cpu_rate])
            print(f"  ours {name} ({variant}): {res.particles} particles, {rate_steps:.3e} "
                  f"particle-steps/s, ratio {rate_steps / p_rate:.1f}", flush=True)
    return rows


def report(rows) -> str:
    head = ["case", "code", "particles", "neighbours", "steps", "sim. time s", "wall s",
            "rate (steps)", "rate (wall)", "rate (cpu)", "wall per ms or us", "measure", "value",
            "error", "ratio (steps/wall)", "ratio (cpu)"]
    return ("## PySPH side by side (serial, same set-up and particle count)\n\n"
            "rate: particle-steps per second (PySPH: after setup and warm-up, wall or CPU clock; "
            "ours: stage timers, whole wall, whole CPU). ratio (steps/wall): our stage-timer rate "
            "/ PySPH's wall rate; ratio (cpu): CPU rates, ours including setup and output. "
            "\"wall per ms or us\": wall seconds per simulated ms (plate) or us (rings, "
            "Taylor).\n\n"
            + bc.table(head, rows) + "\n")


def main(argv=None) -> int:
    p = bc.post_common.script_parser(__doc__)
    bc.add_common_arguments(p)
    p.add_argument("--cases", nargs="*", choices=list(CASES), help="only these (default: all)")
    args = p.parse_args(argv)
    rows = compare(args)
    text = report(rows)
    print("\n" + text)
    base = os.path.join(args.work_dir, "pysph_compare")
    bc.write_text(base + ".md", text)
    bc.write_text(base + ".json", json.dumps(rows, indent=1, default=str))
    print(f"wrote {base}.md, .json")
    return 0


if __name__ == "__main__":
    sys.exit(bc.post_common.run_cli(main))
