#!/usr/bin/python3
"""Throughput: particle-steps per second per core for the 2D axisymmetric glass scene
(setups/glass_block.toml: strength and damage) and a 3D scene (setups/verification/
taylor_bar_3d.toml: copper, Johnson-Cook), at about 1e4, 1e5 and 1e6 particles, on 1 and 2
threads; then the savings of skipping what a scene does not need.

Size: dx is scaled from the scene's own (dx = dx0 (N0 / N)^(1/D), N0 from `sphimpact check`).
Each size runs run.max_steps steps with output only at the start and the end: STEPS
(STEPS_AT_1E6 at 1e6; QUICK_STEPS in quick mode), and in full mode at least MIN_PARTICLE_STEPS
particle-steps (200 steps at 1e4), so that the run's one-off start (the first neighbour build,
the row slices' first calls) is as small a share at 1e4 as at 1e5. Each case runs 3 times (1 at
1e6) with the fastest kept (the machine's clock wanders by 10-20% between minutes), and with
dormant particles off: in the first steps the wave has
reached only a few rows of the glass, and the dormant rows would be counted as particle-steps
at almost no cost (at 1e5: 2.9e6 with them against 7.2e5 without). The rates are those of the
full computation; what dormancy saves is its own row of the savings table. Reported per run:
  - particle-steps/s per core from the solver's stage timers (particles x steps / sum of
    summary.json stage_seconds / threads), from the run's whole wall time (setup and output
    included; the summary's particle_steps_per_second / threads), and per CPU second of the
    process (setup and output included; steadier on a shared machine);
  - parallel efficiency on 2 threads: rate(2) / (2 rate(1)), from the stage-timer rates;
  - neighbours per particle: the solver does not output its count, so it is counted here from
    the first output (other particles within the kernel support 2h of each, k-d tree);
  - share of each stage timer in the step time, and "other" = wall - steps (setup, output);
  - peak memory per particle: /usr/bin/time -v "Maximum resident set size" / particles.
Savings (glass scene, 1 thread), each a pair of runs that differ in one key:
  - numerics.dormant_particles true / false, on the first microseconds and on the whole run
    (with a check that both end in the same state: largest position difference); in full
    mode also at the scene's dx and at half the first rows' dx, and over half and twice
    the first microseconds (DORMANT_SWEEP);
  - numerics.neighbour_skin 0 (rebuild every step) / default;
  - output about once per step (run.output_interval = the default run's median dt, so
    that the clip to the output time barely changes the steps) / the scene's default.
State fields per scene (what "fields exist only for materials that need them" saves): each
scene of FIELD_SCENES runs one step and its checkpoint.h5 is read (it holds every registered
field, ghost rows included): bytes of state per row, and the optional fields the scene's
materials did not ask for, against the union of all of them.
Outputs under --work-dir: throughput.md and throughput.json.
"""
from __future__ import annotations

import json
import math
import os
import re
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_common as bc  # noqa: E402

GLASS = "setups/glass_block.toml"
TAYLOR_3D = "setups/verification/taylor_bar_3d.toml"
SIZES = (1e4, 1e5, 1e6)
# (label, scene, dimension, extra keys). The base rows run the default kick-drift-kick
# integrator (one rate evaluation a step; docs/solver.md). Both scenes also with the
# two-evaluation midpoint (numerics.integrator = "midpoint", the default until 2026-12-21) at
# every size, and the glass scene with the lagged midpoint (one evaluation a step too, but
# unstable on the Taylor bar at CFL 0.3) at 1e5 only.
LAGGED = "glass RZ, lagged-midpoint"
MIDPOINT_SETS = {"numerics.integrator": "midpoint"}
SCENES = (("glass RZ", GLASS, 2, {}), ("taylor 3D", TAYLOR_3D, 3, {}),
          (LAGGED, GLASS, 2, {"numerics.integrator": "lagged-midpoint"}),
          ("glass RZ, midpoint", GLASS, 2, MIDPOINT_SETS),
          ("taylor 3D, midpoint", TAYLOR_3D, 3, MIDPOINT_SETS))
FULL_SIZES = {LAGGED: (1e5,)}
QUICK_SIZES = {"glass RZ": (1e4, 1e5), "taylor 3D": (1e4,), LAGGED: (1e4,),
               "glass RZ, midpoint": (1e4, 1e5), "taylor 3D, midpoint": (1e4,)}
THREADS = (1, 2)
# The rate settles after a few steps at 1e5 (the neighbour lists are built on the first and
# then reused within the skin); 1e6 particles take 10 to keep the full run within its budget.
# At 1e4, 20 steps are too few: on the glass scene the first build alone was 9% of them on one
# thread and scales 1.3x on two (0.0117 / 0.0089 s), the balanced row slices take ~10 calls to
# settle, so the 2-thread efficiency of 20 steps (0.77) measured mostly the start (0.84-0.92
# over 200 steps, sessions 14-15). Full mode therefore gives every size at least
# MIN_PARTICLE_STEPS particle-steps; quick mode keeps QUICK_STEPS.
STEPS, QUICK_STEPS, STEPS_AT_1E6 = 20, 10, 10
MIN_PARTICLE_STEPS = 2e6
REPEATS, REPEATS_AT_1E6 = 3, 1  # runs per case, the fastest kept (best_of)
# Savings: the glass run's first microseconds (the wave has crossed ~1/4 of the block by
# 2 us) and its whole run; --quick uses the scene's dx and shorter windows.
EARLY_TIME, QUICK_EARLY_TIME = 2e-6, 1e-6
WHOLE_DX, EARLY_DX = 5e-4, 2.5e-4
SKIN_TIME, OUTPUT_TIME = 3e-6, 1e-6
# Full mode also: the dormant saving against resolution (the scene's own dx and half of
# EARLY_DX, over EARLY_TIME) and against the window (EARLY_DX over half and twice EARLY_TIME).
# The active zone is the wave plus a numerical precursor a fixed number of kernel supports
# wide, so the saving grows with resolution and shrinks as the wave crosses the block.
DORMANT_SWEEP = ((WHOLE_DX, EARLY_TIME), (EARLY_DX / 2, EARLY_TIME),
                 (EARLY_DX, EARLY_TIME / 2), (EARLY_DX, EARLY_TIME * 2))
QUICK_WHOLE_TIME = 5e-6
# Scenes whose materials need different optional state: a gas (no deviator, damage, entropy or
# plastic strain), an elastic-plastic metal without damage, the two damage seed scenes.
FIELD_SCENES = (("sod (ideal gas)", "setups/verification/sod.toml"),
                ("wilkins (aluminium, no damage)", "setups/verification/wilkins_flyer_plate.toml"),
                ("glass block (seed)", GLASS),
                ("concrete slab (seed)", "setups/concrete_slab.toml"))
PARTICLES_LINE = re.compile(r"^particles\s+(\d+)\s+total", re.M)
LOG_STEP = re.compile(r"^step\s+\d+\s+t\s+\S+\s+dt\s+(\S+)")


def scene_particles(binary: str, scene: str, sets: dict | None = None) -> int:
    """Total particle count that `sphimpact check` reports for the scene."""
    cmd = [binary, "check", scene]
    for k, v in (sets or {}).items():
        cmd += ["--set", f"{k}={bc.toml_value(v)}"]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    counts = [int(m.group(1)) for m in PARTICLES_LINE.finditer(proc.stdout)]
    if proc.returncode != 0 or not counts:
        raise bc.PostError(f"{scene}: `sphimpact check` failed or printed no particle count: "
                           f"{proc.stderr.strip() or proc.stdout.strip()}")
    return counts[0]


def scene_dx(scene: str) -> float:
    with open(scene) as f:
        text = f.read()
    m = re.search(r"^\s*dx\s*=\s*([0-9.eE+-]+)", text.split("[numerics]", 1)[1], re.M)
    if not m:
        raise bc.PostError(f"{scene}: no numerics.dx found")
    return float(m.group(1))


def run_dts(res: bc.RunResult) -> list[float]:
    with open(os.path.join(res.out, "run.log")) as f:
        return [float(m.group(1)) for line in f if (m := LOG_STEP.match(line))]


def step_rate(res: bc.RunResult, threads: int) -> float:
    t = res.step_seconds
    return res.particles * res.steps / t / threads if t > 0 else math.nan


def wall_rate(res: bc.RunResult, threads: int) -> float:
    return res.particles * res.steps / res.wall / threads if res.wall > 0 else math.nan


def cpu_rate(res: bc.RunResult) -> float:
    """Particle-steps per CPU second (setup and output included): per core by construction,
    and steadier than wall time when the machine is shared."""
    return res.particles * res.steps / res.cpu if res.cpu > 0 else math.nan


def neighbours(res: bc.RunResult) -> float:
    run, s = bc.read_steps_first(res, ["x", "y", "z", "h"])
    return bc.neighbours_per_particle(run.positions(s), np.asarray(s["h"]))


def best_of(repeats: int, binary, scene, out, sets, threads) -> bc.RunResult:
    """The run with the shortest step time of `repeats` identical runs: the machine's clock
    wanders by 10-20% from one minute to the next (2-3 s runs of the same case measured 2.64 to
    3.25 s), and the fastest run is the one least disturbed."""
    best = None
    for _ in range(repeats):
        res = bc.run_scene(binary, scene, out, sets, threads=threads, measure_memory=True)
        if not res.ok:
            return res
        if best is None or res.step_seconds < best.step_seconds:
            best = res
    return best


def throughput_runs(args, binary) -> tuple[list[list], list[list]]:
    rows, shares = [], []
    steps = QUICK_STEPS if args.quick else STEPS
    for label, rel, dim, extra in SCENES:
        scene = bc.scene_path(rel)
        dx0 = scene_dx(scene)
        n0 = scene_particles(binary, scene)
        for n in (QUICK_SIZES if args.quick else FULL_SIZES).get(label, SIZES):
            dx = dx0 * (n0 / n) ** (1.0 / dim)
            rate1 = math.nan
            for threads in THREADS:
                folder = label.replace(",", "").replace(" ", "_")
                out = os.path.join(args.work_dir, "throughput", folder, f"n{int(n)}_t{threads}")
                n_steps = STEPS_AT_1E6 if n >= 1e6 else steps
                if not args.quick:
                    n_steps = max(n_steps, math.ceil(MIN_PARTICLE_STEPS / n))
                sets = {"numerics.dx": dx, "run.max_steps": n_steps, "run.output_interval": 1.0,
                        "numerics.dormant_particles": False, **extra}
                res = best_of(REPEATS_AT_1E6 if n >= 1e6 else (1 if args.quick else REPEATS),
                              binary, scene, out, sets, threads)
                if not res.ok:
                    rows.append([label, int(n), res.particles, threads, res.steps, res.wall,
                                 math.nan, math.nan, math.nan, math.nan, math.nan, math.nan,
                                 res.message])
                    continue
                r = step_rate(res, threads)
                rate1 = r if threads == 1 else rate1
                eff = r / rate1 if threads > 1 and math.isfinite(rate1) else math.nan
                nb = neighbours(res) if threads == 1 else math.nan
                rows.append([label, int(n), res.particles, threads, res.steps, res.wall, r,
                             wall_rate(res, threads), cpu_rate(res), eff, nb,
                             res.max_rss_bytes / res.particles, "ok"])
                step_t = res.step_seconds
                shares.append([label, res.particles, threads, step_t,
                               *[100.0 * res.stages.get(k, 0.0) / step_t for k in STAGES],
                               100.0 * sum(v for k, v in res.stages.items() if k not in STAGES)
                               / step_t, max(res.wall - step_t, 0.0)])
                print(f"  {label} n={res.particles} threads={threads}: {r:.3e} "
                      f"particle-steps/s/core (steps), {res.wall:.1f} s wall", flush=True)
    return rows, shares


STAGES = ("neighbours", "sums", "material", "forces", "integrate", "health", "dormancy")


def max_position_difference(a: bc.RunResult, b: bc.RunResult) -> float:
    """Largest distance between the same particle (by id) in the final outputs of a and b."""
    ra, sa = bc.read_final(a, ["x", "y", "z", "id"])
    rb, sb = bc.read_final(b, ["x", "y", "z", "id"])
    pa, pb = ra.positions(sa), rb.positions(sb)
    ia, ib = np.argsort(np.asarray(sa["id"])), np.argsort(np.asarray(sb["id"]))
    if len(ia) != len(ib):
        return math.inf
    return float(np.max(np.linalg.norm(pa[ia] - pb[ib], axis=1)))


def pair(args, binary, name, sets_common, a_sets, b_sets, repeats=1):
    """Runs a and b (each the fastest of `repeats`, by wall time)."""
    scene = bc.scene_path(GLASS)
    runs = []
    for tag, extra in (("a", a_sets), ("b", b_sets)):
        out = os.path.join(args.work_dir, "savings", name.replace(" ", "_"), tag)
        tries = [bc.run_scene(binary, scene, out, {**sets_common, **extra}, threads=1)
                 for _ in range(repeats)]
        ok = [r for r in tries if r.ok]
        runs.append(min(ok, key=lambda r: r.wall) if ok else tries[-1])
    return runs


def savings_row(name, a, b, note="") -> list:
    """a: the saving switched on (or the default), b: off."""
    if not (a.ok and b.ok):
        return [name, a.particles, a.steps, b.steps, a.wall, b.wall, math.nan, math.nan,
                math.nan, a.message or b.message]
    per_a, per_b = a.wall / max(a.steps, 1), b.wall / max(b.steps, 1)
    return [name, a.particles, a.steps, b.steps, a.wall, b.wall, b.wall / a.wall,
            per_b / per_a, b.cpu / a.cpu, note]


def savings_runs(args, binary) -> list[list]:
    rows = []
    early_dx = WHOLE_DX if args.quick else EARLY_DX
    early_t = QUICK_EARLY_TIME if args.quick else EARLY_TIME
    whole = {"numerics.dx": WHOLE_DX}
    if args.quick:
        whole["run.end_time"] = QUICK_WHOLE_TIME
    for label, common in ((f"dormant, first {early_t * 1e6:g} us",
                           {"numerics.dx": early_dx, "run.end_time": early_t}),
                          ("dormant, whole run" + (" (5 us)" if args.quick else ""), whole)):
        a, b = pair(args, binary, label, common, {"numerics.dormant_particles": True},
                    {"numerics.dormant_particles": False}, repeats=1 if args.quick else 2)
        diff = max_position_difference(a, b) if a.ok and b.ok else math.nan
        rows.append(savings_row(label, a, b, f"max position difference {diff:.3e} m"))
        print(f"  {label}: {rows[-1][6]:.3g}x", flush=True)
    for dx, t in () if args.quick else DORMANT_SWEEP:
        label = f"dormant, first {t * 1e6:g} us, dx {dx * 1e3:g} mm"
        a, b = pair(args, binary, label, {"numerics.dx": dx, "run.end_time": t},
                    {"numerics.dormant_particles": True}, {"numerics.dormant_particles": False})
        rows.append(savings_row(label, a, b))
        print(f"  {label}: {rows[-1][6]:.3g}x", flush=True)
    t = QUICK_EARLY_TIME if args.quick else SKIN_TIME
    common = {"numerics.dx": WHOLE_DX, "run.end_time": t}
    a, b = pair(args, binary, "skin", common, {}, {"numerics.neighbour_skin": 0.0})
    rows.append(savings_row(f"neighbour skin default / 0, {t * 1e6:g} us", a, b,
                            f"neighbours stage {a.stages.get('neighbours', 0):.3g} s / "
                            f"{b.stages.get('neighbours', 0):.3g} s"))
    print(f"  skin: {rows[-1][6]:.3g}x", flush=True)
    # Output about every step: the default run's median dt as the interval (steps clipped to
    # the output times change a little; the per-step and per-output costs are what count).
    common = {"numerics.dx": WHOLE_DX, "run.end_time": OUTPUT_TIME}
    scene = bc.scene_path(GLASS)
    a = bc.run_scene(binary, scene, os.path.join(args.work_dir, "savings", "output", "a"),
                     common, threads=1)
    interval = float(np.median(run_dts(a))) if a.ok else 1e-8
    b = bc.run_scene(binary, scene, os.path.join(args.work_dir, "savings", "output", "b"),
                     {**common, "run.output_interval": interval}, threads=1)
    outputs = len(bc.open_output(b).steps) if b.ok else 0
    extra = outputs - (len(bc.open_output(a).steps) if a.ok else 0)
    per_output = (b.wall - b.step_seconds - a.wall + a.step_seconds) / max(extra, 1)
    rows.append(savings_row(f"output default / every step, {OUTPUT_TIME * 1e6:g} us", a, b,
                            f"{outputs} outputs; per output {per_output:.3g} s" if b.ok else ""))
    print(f"  output: {rows[-1][6]:.3g}x", flush=True)
    return rows


def state_fields(res: bc.RunResult) -> tuple[int, float, set[str]]:
    """(rows, state bytes per row, field names) of a run's checkpoint.h5."""
    import h5py  # noqa: PLC0415 (only this table reads HDF5 directly)
    with h5py.File(os.path.join(res.out, "checkpoint.h5"), "r") as f:
        fields = f["fields"]
        rows = int(fields["id"].shape[0])
        total = sum(fields[k].size * fields[k].dtype.itemsize for k in fields)
        return rows, total / rows, set(fields)


def field_runs(args, binary) -> list[list]:
    runs = []
    for label, rel in FIELD_SCENES:
        out = os.path.join(args.work_dir, "fields", label.split()[0])
        res = bc.run_scene(binary, bc.scene_path(rel), out, {"run.max_steps": 1}, threads=1)
        runs.append((label, res))
    union = set().union(*(state_fields(r)[2] for _, r in runs if r.ok))
    rows = []
    for label, res in runs:
        if not res.ok:
            rows.append([label, math.nan, math.nan, res.message])
            continue
        n, per_row, names = state_fields(res)
        absent = sorted(union - names)
        rows.append([label, n, per_row, ", ".join(absent) or "-"])
        print(f"  fields {label}: {per_row:.0f} B per row", flush=True)
    return rows


def report(rows, shares, saves, fields=()) -> str:
    text = "## Throughput (particle-steps per second per core)\n\n"
    text += bc.table(["scene", "target N", "particles", "threads", "steps", "wall s",
                      "rate (steps)", "rate (wall)", "rate (cpu)", "par. eff.", "neighbours",
                      "peak B/particle", "status"], rows) + "\n\n"
    text += "## Share of the step time per stage (%), and time outside the steps\n\n"
    text += bc.table(["scene", "particles", "threads", "step s", *STAGES, "other stages",
                      "setup+output s"], shares) + "\n\n"
    text += "## Savings of skipping what a scene does not need (glass scene, 1 thread)\n\n"
    text += bc.table(["pair (on / off)", "particles", "steps on", "steps off", "wall on s",
                      "wall off s", "speed-up", "per-step speed-up", "cpu speed-up", "note"],
                     saves) + "\n"
    if fields:
        text += ("\n## State fields per scene (registered only for the materials that need "
                 "them)\n\n")
        text += bc.table(["scene", "rows (with ghosts)", "state B per row",
                          "optional fields not registered"], fields) + "\n"
    return text


def main(argv=None) -> int:
    p = bc.post_common.script_parser(__doc__)
    bc.add_common_arguments(p)
    p.add_argument("--skip-savings", action="store_true", help="throughput table only")
    p.add_argument("--skip-throughput", action="store_true", help="savings table only")
    args = p.parse_args(argv)
    binary = bc.check_binary(args.binary)
    rows, shares = ([], []) if args.skip_throughput else throughput_runs(args, binary)
    saves = [] if args.skip_savings else savings_runs(args, binary)
    fields = [] if args.skip_savings else field_runs(args, binary)
    text = report(rows, shares, saves, fields)
    print("\n" + text)
    base = os.path.join(args.work_dir, "throughput")
    bc.write_text(base + ".md", text)
    bc.write_text(base + ".json", json.dumps({"throughput": rows, "stage_shares": shares,
                                              "savings": saves, "fields": fields}, indent=1, default=str))
    print(f"wrote {base}.md, .json")
    return 0


if __name__ == "__main__":
    sys.exit(bc.post_common.run_cli(main))
