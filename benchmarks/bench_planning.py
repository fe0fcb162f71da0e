"""Benchmark of plan_path (Lazy Theta* and Theta*) against the visibility-graph optimum.

Prints, over a seeded set of random maps (``benchmarks.random_maps``, 6 m x 6 m,
10 obstacles, 0.2 m clearance, 0.05 m grid): planning time per call (median, 90th percentile,
max; grid building included, as plan_path does it), line-of-sight checks and node expansions,
and the path-length ratio to the exact shortest path, with and without the exact-geometry
refinement. A second block uses maps without the narrow-gap filter (``min_gap = 0``).

    .venv/bin/python -m benchmarks.bench_planning --maps 100 --seed 0
    .venv/bin/python -m benchmarks.bench_planning --maps 0 --plot docs/planning_example.png
    .venv/bin/python -m benchmarks.bench_planning --maps 0 --scenarios 100 --seed 0
    .venv/bin/python -m benchmarks.bench_planning --maps 0 --track-resets 40 --seed 1000

``--track-resets N`` times N resets of the ``track`` task (random scenarios, reset seeds from
``--seed``, velocity mode, the track tier's training options), each the expert's first plan of
a new scenario: the planning that every early end of a track training episode pays for.
"""

from __future__ import annotations

import argparse
import dataclasses
import platform
import time

import numpy as np

from controllers.planning.geometry import FreeSpace
from benchmarks.random_maps import BENCH_MAPS, RandomMapParams, random_map
from controllers.planning.theta_star import NoPathError, search
from controllers.planning.visibility import visibility_shortest_path


def run(params: RandomMapParams, n_maps: int, seed: int, resolution: float) -> None:
    rng = np.random.default_rng(seed)
    rows = {(alg, refine): {"t": [], "ratio": [], "los": [], "exp": []}
            for alg in ("lazy", "theta") for refine in (True, False)}
    vg_times = []
    misses = 0
    for _ in range(n_maps):
        obstacles, start, goal = random_map(rng, params)
        items = [(ob, params.clearance) for ob in obstacles]
        space = FreeSpace(items, params.arena, params.clearance, resolution)
        t0 = time.perf_counter()
        _, best = visibility_shortest_path(space, start, goal)
        vg_times.append(time.perf_counter() - t0)
        results = {}
        try:
            for key in rows:
                t0 = time.perf_counter()
                results[key] = (search(FreeSpace(items, params.arena, params.clearance, resolution), start, goal, *key),
                                time.perf_counter() - t0)
        except NoPathError:
            misses += 1  # the exact graph threads a gap the grid cannot: no grid path
            continue
        for key, (result, elapsed) in results.items():
            r = rows[key]
            r["t"].append(elapsed)
            r["ratio"].append(result.length / best)
            r["los"].append(result.los_checks)
            r["exp"].append(result.expansions)
    print(f"maps={n_maps} seed={seed} resolution={resolution} m min_gap={params.min_gap} m")
    print(f"{'algorithm':<22}{'median ms':>10}{'p90 ms':>9}{'max ms':>9}{'mean ratio':>12}{'max ratio':>11}"
          f"{'LOS/call':>10}{'expanded':>10}")
    for (alg, refine), r in rows.items():
        t = np.array(r["t"]) * 1e3
        name = f"{'Lazy Theta*' if alg == 'lazy' else 'Theta*'}{' + refine' if refine else ''}"
        print(f"{name:<22}{np.median(t):>10.1f}{np.percentile(t, 90):>9.1f}{t.max():>9.1f}"
              f"{np.mean(r['ratio']):>12.4f}{np.max(r['ratio']):>11.4f}{np.mean(r['los']):>10.0f}{np.mean(r['exp']):>10.0f}")
    print(f"visibility graph (reference): median {np.median(vg_times) * 1e3:.1f} ms; "
          f"maps where the grid found no path but the exact graph did: {misses}")


def pipeline(n_scenarios: int, seed: int) -> None:
    """Proper points + assignment + transport + approach on the env's random scenarios, one
    wanted direction (centroid to goal): success count per outcome and time per scenario."""
    import collections

    import shapely

    from controllers.planning import assign_robots, plan_approach, plan_transport, proper_points
    from envs.transport.params import PAPER_ROBOT
    from envs.transport.generator import random_scenario

    R = PAPER_ROBOT.radius
    rng = np.random.default_rng(seed)
    outcomes: collections.Counter = collections.Counter()
    times = []
    for _ in range(n_scenarios):
        sc = random_scenario(rng, robot_radius=R)
        V = np.asarray(sc.object_vertices, dtype=float)
        obstacles = sc.obstacles
        starts = np.asarray(sc.robots, dtype=float)
        goal = np.asarray(sc.goal, dtype=float)
        t0 = time.perf_counter()
        try:
            f = proper_points(V, R, goal - np.asarray(shapely.Polygon(V).centroid.coords[0]),
                              obstacles=obstacles, arena=sc.arena)
            pts = f.points[list(assign_robots(starts, f.points, obstacles, sc.arena, V, R))]
            ref = plan_transport(pts, V, goal, obstacles, sc.arena, R, PAPER_ROBOT.v_max, PAPER_ROBOT.omega_max)
            plan_approach(starts, pts, ref.initial_headings, V, obstacles, sc.arena, R, PAPER_ROBOT.v_max, PAPER_ROBOT.omega_max)
            outcomes[f"ok: {f.kind}, transport {'straight' if len(ref.path) == 2 else 'with turns'}"] += 1
        except ValueError as err:  # NoFormationError and NoPathError are ValueErrors
            outcomes[f"{type(err).__name__}: {str(err)[:70]}"] += 1
        times.append(time.perf_counter() - t0)
    print(f"env random scenarios: {n_scenarios}, seed {seed}; median {np.median(times) * 1e3:.0f} ms, "
          f"max {np.max(times) * 1e3:.0f} ms per scenario")
    for what, count in outcomes.most_common():
        print(f"  {count:4d}  {what}")


def plot(path: str, seed: int) -> None:
    """Draw the first seeded map (grid, inflated obstacles, Lazy Theta* and visibility-graph
    paths) and the two paper formations with their transport paths into ``path`` (PNG)."""
    from pathlib import Path

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import shapely
    import yaml

    from controllers.planning import assign_robots, plan_transport, proper_points
    from envs.transport.params import PAPER_ROBOT
    from envs.transport.scenario import CircleObstacle

    fig, axes = plt.subplots(1, 3, figsize=(15, 5.2))
    obstacles, start, goal = random_map(np.random.default_rng(seed), BENCH_MAPS)
    space = FreeSpace([(ob, BENCH_MAPS.clearance) for ob in obstacles], BENCH_MAPS.arena, BENCH_MAPS.clearance, 0.05)
    ax = axes[0]
    ax.imshow(space.blocked, origin="lower", extent=(0, space.nx * 0.05, 0, space.ny * 0.05), cmap="Greys", alpha=0.4)
    for ob in space.inflated:
        ax.plot(*ob.polygon.exterior.xy, color="tab:blue", lw=0.6)
    vg, best = visibility_shortest_path(space, start, goal)
    raw = search(space, start, goal, "lazy", refine=False)
    fine = search(space, start, goal, "lazy")
    ax.plot(*raw.path.T, "x--", color="tab:orange", label=f"Lazy Theta* {raw.length / best:.4f}x")
    ax.plot(*fine.path.T, "-", color="tab:red", label=f"+ refine {fine.length / best:.4f}x")
    ax.plot(*vg.T, ":", color="tab:green", label="visibility graph (optimum)")
    ax.set_title(f"random map, seed {seed}: grid cells blocked (grey)")
    ax.legend(loc="lower left", fontsize=8)
    scen_dir = Path(__file__).resolve().parents[1] / "envs" / "transport" / "scenarios"
    R = PAPER_ROBOT.radius
    for ax, name in zip(axes[1:], ("paper_convex", "paper_concave")):
        sc = yaml.safe_load((scen_dir / f"{name}.yaml").read_text())
        V = np.asarray(sc["object"]["vertices"], dtype=float)
        obs = [CircleObstacle(tuple(o["center"]), o["radius"]) for o in sc.get("obstacles") or []]
        starts = np.asarray(sc["robots"], dtype=float)
        c0 = np.asarray(shapely.Polygon(V).centroid.coords[0])
        f = proper_points(V, R, np.asarray(sc["goal"]) - c0, obstacles=obs, arena=sc["arena"])
        pts = f.points[list(assign_robots(starts, f.points, obs, sc["arena"], V, R))]
        ref = plan_transport(pts, V, sc["goal"], obs, sc["arena"], R, PAPER_ROBOT.v_max, PAPER_ROBOT.omega_max)
        ax.fill(*np.vstack([V, V[:1]]).T, alpha=0.3, color="tab:brown")
        for i, (p, s0) in enumerate(zip(pts, starts)):
            ax.add_patch(plt.Circle(p, R, fill=False, color=f"C{i}"))
            ax.add_patch(plt.Circle(s0[:2], R, fill=False, ls="--", color=f"C{i}"))
            track = np.array([ref.sample(t)[i, :2] for t in np.linspace(0, ref.duration, 60)])
            ax.plot(*track.T, color=f"C{i}", lw=0.8)
        for ob in obs:
            ax.add_patch(plt.Circle(ob.center, ob.radius, color="grey"))
        ax.set_xlim(0, sc["arena"][0])
        ax.set_ylim(0, sc["arena"][1])
        ax.set_title(f"{name}: {f.kind}, robots 0/1/2 = C0/C1/C2")
    for ax in axes:
        ax.set_aspect("equal")
    fig.tight_layout()
    fig.savefig(path, dpi=70)


def track_resets(n_resets: int, seed: int) -> None:
    """Seconds per ``reset`` of the track task's ParallelEnv on random scenarios ``seed`` ..
    ``seed + n_resets - 1``, with the training options of tiers_track_ppo.yml; one reset before,
    not timed (numba's kernel compiles on first use)."""
    from baselines.tasks import make_parallel
    from baselines.train import load_hyperparams, tracking_weights

    options = tracking_weights(load_hyperparams("ppo", "track", "shared", "experiments/configs/tiers_track_ppo.yml"))
    env = make_parallel("track", scenario="random", action_mode="velocity", tracking=options)
    env.reset(seed=seed + n_resets)
    times = []
    for k in range(n_resets):
        t0 = time.perf_counter()
        env.reset(seed=seed + k)
        times.append(time.perf_counter() - t0)
    env.close()
    print(f"track task resets (random scenarios {seed}-{seed + n_resets - 1}, velocity mode, training options): "
          f"mean {np.mean(times) * 1e3:.0f} ms, median {np.median(times) * 1e3:.0f} ms, "
          f"max {np.max(times) * 1e3:.0f} ms per reset")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--maps", type=int, default=100, help="number of random maps")
    parser.add_argument("--seed", type=int, default=0, help="seed of the map generator")
    parser.add_argument("--resolution", type=float, default=0.05, help="grid cell side [m]")
    parser.add_argument("--scenarios", type=int, default=0, help="also run the whole planning pipeline on this "
                        "many of the env's random scenarios")
    parser.add_argument("--track-resets", type=int, default=0, help="also time this many resets of the track "
                        "task (each plans a new random scenario)")
    parser.add_argument("--plot", default=None, help="also draw an example map and the paper formations (PNG path)")
    args = parser.parse_args()
    if args.plot:
        plot(args.plot, args.seed)
    from experiments.machine import cpu_name, features_text

    print(f"machine: {platform.node()} {cpu_name()} ({features_text()}), python {platform.python_version()}")
    if args.scenarios > 0:
        pipeline(args.scenarios, args.seed)
    if args.track_resets > 0:
        track_resets(args.track_resets, args.seed)
    if args.maps > 0:
        run(BENCH_MAPS, args.maps, args.seed, args.resolution)
        run(dataclasses.replace(BENCH_MAPS, min_gap=0.0), args.maps, args.seed, args.resolution)


if __name__ == "__main__":
    main()
