#!/usr/bin/python3
"""Error against run time: verification scenes with known answers at 4+ resolutions and with
the main numerical options; a table, a log-log plot of error against wall time, and the
observed convergence order (least-squares slope of log error on log dx) per scene and option.

Every run is `sphimpact run SCENE --out DIR --set ... --threads 1 --quiet`; its particle
output (particles.h5part) gives the error and its summary.json the particles, steps and wall
time (the run's own wall_time_this_run_s: setup, steps and output).

Error measures (all relative or normalised, so that the scenes share one plot):
  sod       L1 density error over [0, 1] at t = 0.25 s, sum_i |rho_i - rho_exact(x_i)| m_i/rho_i
            (m_i/rho_i: the particle's length), against the exact Riemann solution
            (bench/exact_riemann.py; p* 0.30313, rho*L 0.42632, rho*R 0.26557). The tube's
            densities are O(1), so this is a relative error.
  wilkins   relative error of the final stress |sigma_xx - (-6.64 GPa)| / 6.64 GPa, sigma_xx
            = s_xx - p the median over the shocked target x in [3, 14] mm at t = 3 us (the
            flyer is made 20 mm thick so that its rear release does not reach the target by
            then; plastic front ~17.7 mm). Also printed, not plotted: the plastic wave speed
            (sigma_xx crossing (0.636 + 6.64)/2 GPa: x/t against 5909 m/s) and the precursor
            speed (crossing of half the HEL, 0.318 GPa: x/t against 6490 m/s).
  plate     relative period error |T - 0.2541 s| / 0.2541 s, T = 2 (c_n - c_1)/(n - 1) from
            the n >= 2 zero crossings c of the tip particle's transverse velocity (tip: the
            particle nearest (0.2, 0) at t = 0; outputs every 2.5 ms, crossings linearly
            interpolated), run to 0.3 s (two crossings, T/4 and 3T/4: half a period).
            4, 5, 6 and 7 particles through the thickness.
  taylor    relative error of the final length |L - 17.35 mm| / 17.35 mm at 80 us, L = y_max -
            y_min + dx (particle centres sit dx/2 inside the faces); 4, 6, 10 and 16 particles
            across the radius. 17.35 mm is the independent FE computation with the same
            Johnson-Cook constants (bench/taylor_fe.py at R/20, the reference of the [taylor][fe]
            test): a discretisation error. The experiment's 16.21 mm (Zerilli-Armstrong 1987)
            is printed beside it; it differs from the model's own answer by +7% (docs/solver.md).

Option sets: one change at a time from each scene's base: kernel (cubic-spline, wendland-c2,
wendland-c4: the two the base does not use), numerics.kernel_gradient_correction toggled,
h_over_dx 1.2 and 1.5 (Sod: 1.2 and 2.0, its base being 1.5), numerics.integrator "midpoint"
(two rate evaluations a step; the base is the default leapfrog). --quick runs 2 resolutions
and the options base, wendland-c4 and midpoint (the plate: base and midpoint).
Outputs under --work-dir: error_vs_time.md (tables), error_vs_time.json, error_vs_time.png.
"""
from __future__ import annotations

import json
import math
import os
import sys
from dataclasses import dataclass, field

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_common as bc  # noqa: E402
from exact_riemann import ExactRiemann, GasState  # noqa: E402

SOD_GAMMA, SOD_X0, SOD_SPACING_RATIO = 1.4, 0.5, 8.0
SOD_LEFT, SOD_RIGHT = GasState(1.0, 0.0, 1.0), GasState(0.125, 0.0, 0.1)

WILKINS_FINAL_STRESS = -6.64e9  # Pa, compression negative
WILKINS_PRECURSOR_STRESS = -0.636e9
WILKINS_PLASTIC_SPEED, WILKINS_PRECURSOR_SPEED = 5909.0, 6490.0  # m/s
WILKINS_WINDOW = (3e-3, 14e-3)  # m: the shocked plateau at 3 us, see the docstring
WILKINS_FLYER = {"kind": "slab", "lo": [-0.02], "hi": [0.0]}

PLATE_PERIOD = 0.2541  # s
PLATE_THICKNESS, PLATE_LENGTH = 0.02, 0.2  # m
# Two velocity zeros (T/4, 3T/4) come by 0.3 s for periods up to 0.4 s (+57%).
PLATE_END_TIME, PLATE_OUTPUT = 0.3, 2.5e-3  # s

KERNELS = ("cubic-spline", "wendland-c2", "wendland-c4")
TAYLOR_LENGTH = 17.35e-3  # m: FE with the same constants (tests/sph/test_taylor.cpp)
TAYLOR_EXPERIMENT = 16.21e-3  # m: the measured specimen, for the table only
TAYLOR_RADIUS = 3.81e-3
# Resolutions (particles through the plate thickness, across the bar radius): the cost grows as
# n^3 (particles n^2, steps n); these keep the full run within ~15 min at ~3e5 particle-steps/s.
PLATE_THICKNESS_PARTICLES = (4, 5, 6, 7)  # 3 is too soft: T > 0.4 s
TAYLOR_RADIUS_PARTICLES = (4, 6, 10, 16)


@dataclass
class SceneBench:
    """A verification scene: its file, base overrides, resolutions (dx) and error function."""
    key: str
    scene: str
    dxs: list[float]
    resolution_sets: callable  # dx -> overrides
    error: callable            # RunResult, dx -> (error, extra columns dict)
    measure: str
    base: dict = field(default_factory=dict)
    options: dict = field(default_factory=dict)  # name -> overrides on top of base


# The predictor-corrector (two evaluations a step; docs/solver.md), against the base's default
# kick-drift-kick.
MIDPOINT = {"numerics.integrator": "midpoint"}


def standard_options(h_values=(1.2, 1.5), kgc_base=True, kernel_base="wendland-c2") -> dict:
    """The base, the two kernels the base does not use, kgc toggled, two other h/dx, the
    midpoint integrator."""
    kernels = [k for k in KERNELS if k != kernel_base]
    return {
        "base": {},
        **{k: {"numerics.kernel": k} for k in kernels},
        f"kgc {'off' if kgc_base else 'on'}": {
            "numerics.kernel_gradient_correction": not kgc_base},
        **{f"h/dx {h}": {"numerics.h_over_dx": h} for h in h_values},
        "midpoint": MIDPOINT,
    }


# --- error measures --------------------------------------------------------------------------

def sod_l1(x, rho, mass, t) -> float:
    """L1 density error over [0, 1] against the exact Riemann solution at time t."""
    exact = ExactRiemann(SOD_LEFT, SOD_RIGHT, SOD_GAMMA)
    inside = (x >= 0.0) & (x <= 1.0)
    ref = exact.density(x[inside], SOD_X0, t)
    return float(np.sum(np.abs(rho[inside] - ref) * mass[inside] / rho[inside]))


def sod_error(res, dx):
    _, s = bc.read_final(res, ["x", "rho", "mass"])
    return sod_l1(np.asarray(s["x"]), np.asarray(s["rho"]), np.asarray(s["mass"]), s.time), {}


def front_position(x, value, level) -> float:
    """The largest x where `value` (sorted by x) crosses `level` coming from the far end,
    linearly interpolated; NaN if it never does."""
    order = np.argsort(x)
    x, v = x[order], value[order]
    beyond = (v - level) * np.sign(level) >= 0.0  # True where the level is reached
    idx = np.nonzero(beyond)[0]
    if len(idx) == 0 or idx[-1] == len(x) - 1:
        return math.nan
    i = idx[-1]
    f = (level - v[i]) / (v[i + 1] - v[i])
    return float(x[i] + f * (x[i + 1] - x[i]))


def wilkins_measure(x, sigma, t):
    """(final stress plateau, plastic speed, precursor speed) from one profile at time t."""
    window = (x >= WILKINS_WINDOW[0]) & (x <= WILKINS_WINDOW[1])
    final = float(np.median(sigma[window])) if window.any() else math.nan
    mid = 0.5 * (WILKINS_PRECURSOR_STRESS + WILKINS_FINAL_STRESS)
    plastic = front_position(x, sigma, mid) / t
    precursor = front_position(x, sigma, 0.5 * WILKINS_PRECURSOR_STRESS) / t
    return final, plastic, precursor


def wilkins_error(res, dx):
    _, s = bc.read_final(res, ["x", "p", "sxx"])
    x = np.asarray(s["x"])
    sigma = np.asarray(s["sxx"]) - np.asarray(s["p"])
    final, plastic, precursor = wilkins_measure(x, sigma, s.time)
    rel = lambda v, ref: abs(v - ref) / abs(ref)  # noqa: E731
    return rel(final, WILKINS_FINAL_STRESS), {
        "plastic speed err": rel(plastic, WILKINS_PLASTIC_SPEED),
        "precursor speed err": rel(precursor, WILKINS_PRECURSOR_SPEED)}


def zero_crossings(t, v) -> list[float]:
    """Times where v changes sign, linearly interpolated."""
    out = []
    for i in range(1, len(v)):
        if (v[i - 1] > 0.0) != (v[i] > 0.0) and v[i] != v[i - 1]:
            out.append(t[i - 1] + (t[i] - t[i - 1]) * v[i - 1] / (v[i - 1] - v[i]))
    return out


def period_from_crossings(c) -> float:
    """Zero crossings of a velocity come every half period: T = 2 (c_n - c_1) / (n - 1)."""
    return 2.0 * (c[-1] - c[0]) / (len(c) - 1) if len(c) >= 2 else math.nan


def plate_error(res, dx):
    run, steps = bc.read_steps(res, ["x", "y", "vy", "id"])
    first = steps[0]
    x0, y0 = np.asarray(first["x"]), np.asarray(first["y"])
    tip_id = np.asarray(first["id"])[np.argmin(np.hypot(x0 - PLATE_LENGTH, y0))]
    t, v = [], []
    for s in steps:
        row = np.nonzero(np.asarray(s["id"]) == tip_id)[0]
        t.append(s.time)
        v.append(float(np.asarray(s["vy"])[row[0]]))
    c = zero_crossings(t, v)
    period = period_from_crossings(c)
    return abs(period - PLATE_PERIOD) / PLATE_PERIOD, {"period s": period}


def taylor_error(res, dx):
    _, s = bc.read_final(res, ["y"])
    y = np.asarray(s["y"])
    length = float(y.max() - y.min() + dx)
    return abs(length - TAYLOR_LENGTH) / TAYLOR_LENGTH, {
        "length mm": length * 1e3,
        "vs experiment": (length - TAYLOR_EXPERIMENT) / TAYLOR_EXPERIMENT}


# --- the scenes ------------------------------------------------------------------------------

def scenes() -> list[SceneBench]:
    return [
        SceneBench("sod", "setups/verification/sod.toml", [0.005, 0.0025, 0.00125, 0.000625],
                   lambda dx: {"numerics.dx": dx, "bodies.right.dx": SOD_SPACING_RATIO * dx},
                   sod_error, "L1 density",
                   options=standard_options(h_values=(1.2, 2.0), kgc_base=False,
                                            kernel_base="cubic-spline")),
        SceneBench("wilkins", "setups/verification/wilkins_flyer_plate.toml",
                   [4e-4, 2e-4, 1e-4, 5e-5], lambda dx: {"numerics.dx": dx},
                   wilkins_error, "final stress rel.",
                   base={"bodies.flyer.shape": WILKINS_FLYER}, options=standard_options()),
        SceneBench("plate", "setups/verification/oscillating_plate.toml",
                   [PLATE_THICKNESS / n for n in PLATE_THICKNESS_PARTICLES],
                   lambda dx: {"numerics.dx": dx}, plate_error, "period rel.",
                   base={"run.end_time": PLATE_END_TIME, "run.output_interval": PLATE_OUTPUT},
                   options={**standard_options(),
                            "corrected momentum": {"numerics.corrected_momentum": True}}),
        SceneBench("taylor", "setups/verification/taylor_bar_rz.toml",
                   [TAYLOR_RADIUS / n for n in TAYLOR_RADIUS_PARTICLES],
                   lambda dx: {"numerics.dx": dx}, taylor_error, "final length rel.",
                   base={"run.output_interval": 8e-5},
                   options={**standard_options(),
                            "balsara, no art. stress": {"numerics.balsara": True,
                                                        "numerics.artificial_stress": 0.0}}),
    ]


QUICK_OPTIONS = ("base", "wendland-c4", "midpoint")
STATUS_WIDTH = 90  # characters of a failed run's message kept in the table (all in the JSON)
QUICK_RESOLUTIONS = 2


def run_all(args) -> list[dict]:
    binary = bc.check_binary(args.binary)
    rows = []
    for sb in scenes():
        if args.scenes and sb.key not in args.scenes:
            continue
        scene = bc.scene_path(sb.scene)
        dxs = sb.dxs[:QUICK_RESOLUTIONS] if args.quick else sb.dxs
        for name, opt in sb.options.items():
            if args.quick and name not in QUICK_OPTIONS:
                continue
            if sb.key == "plate" and args.quick and name not in ("base", "midpoint"):
                continue  # the plate is the slowest scene: base and midpoint in a smoke run
            for level, dx in enumerate(dxs):
                out = os.path.join(args.work_dir, "error_vs_time", sb.key,
                                   name.replace(" ", "_").replace("/", ""), f"r{level}")
                sets = {**sb.base, **sb.resolution_sets(dx), **opt}
                res = bc.run_scene(binary, scene, out, sets, threads=1)
                row = {"scene": sb.key, "options": name, "dx": dx, "particles": res.particles,
                       "steps": res.steps, "wall": res.wall, "cpu": res.cpu, "measure": sb.measure,
                       "error": math.nan, "extra": {}, "status": "ok" if res.ok else res.message}
                if res.ok:
                    try:
                        row["error"], row["extra"] = sb.error(res, dx)
                    except (bc.PostError, OSError, KeyError, ValueError, IndexError) as e:
                        row["status"] = f"error measure failed: {e}"
                rows.append(row)
                print(f"  {sb.key:8s} {name:24s} dx {dx:.3e}: {res.particles} particles, "
                      f"{res.steps} steps, {res.wall:.2f} s wall, {res.cpu:.2f} s cpu, "
                      f"error {row['error']:.4g} "
                      f"{row['status'] if row['status'] != 'ok' else ''}", flush=True)
    return rows


def orders(rows) -> list[list]:
    out = []
    for key in dict.fromkeys((r["scene"], r["options"]) for r in rows):
        sel = [r for r in rows if (r["scene"], r["options"]) == key]
        out.append([key[0], key[1], bc.fit_order([r["dx"] for r in sel],
                                                 [r["error"] for r in sel]),
                    len([r for r in sel if math.isfinite(r["error"])])])
    return out


def report(rows) -> str:
    extra_keys = list(dict.fromkeys(k for r in rows for k in r["extra"]))
    head = ["scene", "options", "dx m", "particles", "steps", "wall s", "cpu s", "measure",
            "error", *extra_keys, "status"]
    body = [[r["scene"], r["options"], r["dx"], r["particles"], r["steps"], r["wall"], r["cpu"],
             r["measure"], r["error"], *[r["extra"].get(k, math.nan) for k in extra_keys],
             r["status"][:STATUS_WIDTH]] for r in rows]
    text = "## Error against wall time (1 thread)\n\n" + bc.table(head, body) + "\n\n"
    text += "## Observed convergence order (slope of log error on log dx)\n\n"
    text += bc.table(["scene", "options", "order", "points"], orders(rows)) + "\n"
    return text


def plot(rows, path: str, clock: str = "wall") -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    keys = list(dict.fromkeys(r["scene"] for r in rows))
    fig, axes = plt.subplots(1, len(keys), figsize=(4.2 * len(keys), 4.0), squeeze=False)
    for ax, key in zip(axes[0], keys):
        sel = [r for r in rows if r["scene"] == key]
        for name in dict.fromkeys(r["options"] for r in sel):
            pts = [(r[clock], r["error"]) for r in sel if r["options"] == name
                   and math.isfinite(r["error"]) and r["error"] > 0 and r[clock] > 0]
            if pts:
                ax.loglog(*zip(*pts), marker="o", label=name)
        ax.set_title(f"{key}: {sel[0]['measure']}")
        ax.set_xlabel(f"{clock} time, s (1 thread)")
        ax.set_ylabel("error")
        ax.grid(True, which="both", alpha=0.3)
        if ax.get_lines():
            ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None) -> int:
    p = bc.post_common.script_parser(__doc__)
    bc.add_common_arguments(p)
    p.add_argument("--scenes", nargs="*", choices=[s.key for s in scenes()],
                   help="only these scenes (default: all)")
    p.add_argument("--clock", choices=("wall", "cpu"), default="wall",
                   help="time axis of the plot: the runs' wall time (default) or their CPU "
                        "time (steadier on a shared machine)")
    args = p.parse_args(argv)
    rows = run_all(args)
    text = report(rows)
    print("\n" + text)
    base = os.path.join(args.work_dir, "error_vs_time")
    bc.write_text(base + ".md", text)
    bc.write_text(base + ".json", json.dumps(rows, indent=1, default=str))
    if rows:
        plot(rows, base + ".png", args.clock)
        print(f"wrote {base}.md, .json, .png")
    return 0


if __name__ == "__main__":
    sys.exit(bc.post_common.run_cli(main))
