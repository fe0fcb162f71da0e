"""An experiment run's ``REPORT.md`` and ``plots/*.png``, drawn only from the files in the run
folder (``experiments.run`` calls ``write_report`` after the summary).

The report holds the config's name and description, the command, the timing and backend (``timing.json``
when an earlier session wrote it; ``experiments.run`` appends it after the report), the machine
and its CPU features (``experiments.machine``), the summary table (one line per row of
``summary.json``, grouped by scenario and task), and the plots with a line on how to read each:

* ``learning_<scenario>_<task>.png``: SB3's periodic evaluations during training
  (``models/<unit>/eval/evaluations.npz``): success rate and mean return against timesteps,
  mean over training seeds with the seeds' min-max band;
* ``success_rates.png``: the success rate with its 95 % interval per scenario and task, and
  the mean goal distance covered as a marker, expert first, then the learned policies, then the
  anchors (random, forward, zero);
* ``trajectories_<scenario>.png``: the first evaluation episode of the expert and of the best
  learned policy (highest success rate, then shortest mean episode time; the lowest training
  seed's model) on the same axes;
* ``tracking_<scenario>.png`` (``track`` task only): the per-step robot position error to the
  planner's reference (approach and transport), mean over robots, for the expert and each
  learned ``track`` policy.

A plot whose inputs are missing or unreadable is left out with a note in the report; nothing
here raises for a missing file. Every file is written atomically (``envs.files.atomic_write``)
and PNGs of an earlier report that are not drawn again are removed, so the report links exactly
the files under ``plots/``.
"""

from __future__ import annotations

import dataclasses
import io
import json
import pathlib
import re
import time

import numpy as np

from envs.files import atomic_write
from envs.transport.palette import ROBOT_COLOURS

from .config import unit_id
from .evaluate import FIXED_POLICIES
from .machine import features_text, machine_line
from .plots import draw_outline, draw_world, figure_module, frame_arena, object_outline, role_name

POLICY_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:pink", "tab:olive",
                  "tab:cyan", "tab:red")
"""Line colours of the learned policies, in config order (the fixed ones: ``FIXED_COLOURS``)."""
FIXED_COLOURS = {"expert": "black", "random": "0.6", "forward": "0.4", "zero": "0.8"}
"""Colours of the fixed policies (``FIXED_POLICIES``): the expert black, the anchors grey."""


@dataclasses.dataclass
class Figure:
    """One plot of the report: its title, file under ``plots/``, and how to read it."""

    title: str
    file: str
    how_to_read: str


@dataclasses.dataclass
class Section:
    """A group of plots of one kind, with the notes on what was left out."""

    heading: str
    figures: list[Figure] = dataclasses.field(default_factory=list)
    notes: list[str] = dataclasses.field(default_factory=list)


def write_report(exp, run_dir: pathlib.Path, rows: list[dict], results: dict[str, dict], plots: bool = True) -> None:
    """Write ``run_dir/REPORT.md`` and (with ``plots``) ``run_dir/plots/*.png``.

    Args:
        exp: the ``experiments.run.Experiment``.
        run_dir: the run folder.
        rows: the ``summary.json`` rows (``experiments.summary.summary_rows``).
        results: unit id -> evaluation dict (the ``evals/*.json`` files).
        plots: draw the plots (else the report says they were not drawn and leaves ``plots/`` alone).
    """
    run_dir = pathlib.Path(run_dir)
    sections: list[Section] = []
    if plots:
        written: set[str] = set()
        for heading, draw in (("Learning curves", _learning_curves), ("Success rates", _success_bars),
                              ("Trajectories (first evaluation episode)", _trajectories),
                              ("Tracking error (track task)", _tracking)):
            section = Section(heading)
            try:
                draw(exp, run_dir, rows, results, section)
            except Exception as exc:  # a plot must never cost the run its report
                section.notes.append(f"the plots could not be drawn ({type(exc).__name__}: {exc})")
            written.update(f.file for f in section.figures)
            if section.figures or section.notes:
                sections.append(section)
        folder = run_dir / "plots"
        if folder.is_dir():
            for stale in folder.glob("*.png"):
                if stale.name not in written:
                    stale.unlink()
    atomic_write(run_dir / "REPORT.md", _markdown(exp, run_dir, rows, sections, plots))


# ---------------------------------------------------------------------- markdown
def _markdown(exp, run_dir: pathlib.Path, rows: list[dict], sections: list[Section], plots: bool) -> str:
    cfg = exp.resolved
    lines = [f"# Experiment `{exp.name}`", ""]
    if cfg.get("description"):
        lines += [str(cfg["description"]).strip(), ""]
    command = _read_text(run_dir / "command.txt")
    lines += ["## Run", ""]
    lines.append(f"* Command: `{command.strip()}`" if command else "* Command: (no command.txt)")
    lines.append(f"* Run folder: `{run_dir}`")
    lines += _timing_lines(run_dir)
    lines.append(f"* Machine: {machine_line()}")
    lines.append(f"* CPU features: {features_text()} (experiments/machine.py)")
    lines.append(f"* Software: {_versions()}")
    lines.append(f"* Action mode: {exp.action_mode}; training seeds: {', '.join(map(str, exp.training_seeds))}")
    if exp.randomization is not None:
        lines.append(f"* Domain randomization: `{exp.randomization}` (docs/method.md#domain-randomization), in every "
                     "training and evaluation")
    for sc in exp.scenarios:
        lines.append(f"* Scenario `{sc.label}`: evaluation reset seeds {_seed_text(sc.seeds)} ({_count(len(sc.seeds), 'episode')})")
    lines.append("")

    lines += ["## Summary", "",
              "Success rate with its 95 % interval (learned policies with two or more training seeds: the mean of "
              "the seeds' rates and Student's t interval over seeds, or the pooled episodes' Wilson interval when "
              "every seed has the same rate; otherwise the pooled episodes' rate and Wilson interval). Goal distance "
              "covered: the mean fraction (d0 - d_end) / d0 of the object's start distance to the goal that it came "
              "(1 at the goal, 0 unmoved, negative pushed away), with Student's t 95 % interval in the same way (over "
              "seeds, else over the pooled episodes; none for a single episode). Mean episode time in simulated seconds (400 s = timed out); tracking RMSE: robot position "
              "error to the planner's reference during transport (policies with a reference that reached transport); "
              "reference RMSE: the same over every step with a reference, approach included (the track task's "
              "figure, comparable between the expert's controllers and a learned one); collisions: "
              "summed over all evaluation episodes; training steps and wall time: per training seed. The fixed "
              "policies (expert, random, forward, zero) have no task: their row repeats under each task.", ""]
    if rows:
        lines.append("| policy | scenario | task | success (95 % CI) | goal distance covered (95 % CI) | mean episode time "
                     "| tracking RMSE | reference RMSE | collisions | training steps | training wall time |")
        lines.append("|---|---|---|---|---|---|---|---|---|---|---|")
        for row in _grouped(exp, rows):
            lo, hi = row["success_ci95"]
            lines.append(" | ".join([
                f"| {row['policy']}", row["scenario"], row["task"],
                f"{row['success_rate']:.2f} [{lo:.2f}, {hi:.2f}]",
                _covered_text(row),
                f"{row['mean_episode_time_s']:.1f} s",
                _mm(row.get("tracking_rmse_m")),
                _mm(row.get("reference_rmse_m")),
                str(row["collisions"]),
                "–" if row["training_steps"] is None else f"{row['training_steps']:,}",
                "–" if row["training_wall_s"] is None else f"{row['training_wall_s']:.1f} s",
            ]) + " |")
    else:
        lines.append("No unit has been evaluated yet.")
    lines.append("")

    lines += ["## Plots", ""]
    if not plots:
        lines += ["Plots were not drawn for this report.", ""]
    for section in sections:
        lines += [f"### {section.heading}", ""]
        for note in section.notes:
            lines.append(f"* Left out: {note}")
        if section.notes:
            lines.append("")
        for fig in section.figures:
            lines += [f"![{fig.title}](plots/{fig.file})", "", f"*How to read:* {fig.how_to_read}", ""]
    lines += ["## Files", "",
              "`summary.json` (the table's rows), `episodes.csv` (one line per evaluation episode), "
              "`evals/<unit>.json` and `.traj.npz` (each unit's results and first-episode trajectory), "
              "`models/<unit>/` (trained models, SB3 logs), `config.yml` (the resolved config).", ""]
    return "\n".join(lines)


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}" + ("" if n == 1 else "s")


def _covered_text(row: dict) -> str:
    """A summary row's goal distance covered with its interval ("–" for evaluations without it)."""
    mean, ci = row.get("mean_goal_distance_covered"), row.get("goal_distance_covered_ci95")
    if mean is None:
        return "–"
    return f"{mean:.2f}" if ci is None else f"{mean:.2f} [{ci[0]:.2f}, {ci[1]:.2f}]"


def _mm(metres) -> str:
    return "–" if metres is None else f"{1e3 * metres:.1f} mm"


def _grouped(exp, rows: list[dict]) -> list[dict]:
    """Rows by scenario and task (config order), expert first, learned in config order, then the
    anchors in ``FIXED_POLICIES`` order (random, forward, zero)."""
    scen = {s.label: i for i, s in enumerate(exp.scenarios)}
    task = {t: i for i, t in enumerate(exp.tasks)}
    order = {p.label: i for i, p in enumerate(exp.policies)}
    anchor = {name: 1 + i for i, name in enumerate(FIXED_POLICIES) if name != "expert"}
    rank = lambda r: 0 if r["algo"] == "expert" else anchor.get(r["algo"], 1)
    return sorted(rows, key=lambda r: (scen.get(r["scenario"], 99), task.get(r["task"], 99), rank(r),
                                       order.get(r["policy"], 99)))


def _timing_lines(run_dir: pathlib.Path) -> list[str]:
    lines = [f"* Report written: {time.strftime('%Y-%m-%d %H:%M:%S')}"]
    config = run_dir / "config.yml"
    if config.is_file():
        lines.append(f"* Started: {time.strftime('%Y-%m-%d %H:%M:%S', time.localtime(config.stat().st_mtime))}")
    sessions = None
    text = _read_text(run_dir / "timing.json")
    if text:
        try:
            sessions = json.loads(text)
            total = sum(float(s["wall_time_s"]) for s in sessions)
            last = sessions[-1]["finished"]
        except (ValueError, KeyError, TypeError, IndexError):
            sessions = None
    if sessions:
        kinds = ", ".join(f"{float(x['wall_time_s']):.1f} s" + _session_kind(x) for x in sessions)
        end = f"the last finished {last}" if last else "the last stopped"
        lines.append(f"* Wall time of the units: {total:.1f} s in {len(sessions)} session(s) ({kinds}); {end} "
                     f"(timing.json)")
        where = sessions[-1]
        if "backend" in where:  # older runs did not record it
            lines.append(f"* Backend of the last session: {where['backend']}, {where.get('cpus')} CPUs on "
                         f"{where.get('nodes')} node(s), --jobs {where.get('jobs')}")
    else:
        lines.append("* Wall time: not recorded (timing.json is written as the units finish)")
    return lines


def _session_kind(session: dict) -> str:
    """How a timing.json session ran, for the report: resumed, and stopped (with no finish
    time: its wall time is up to its last finished unit)."""
    kind = ["resumed"] if session.get("resumed") else []
    if "finished" in session and session["finished"] is None:
        done, total = session.get("units_done"), session.get("units")
        kind.append(f"stopped after {done} of {total} units" if done is not None else "stopped")
    return f" ({', '.join(kind)})" if kind else ""


def _versions() -> str:
    from importlib import metadata

    found = []
    for name in ("stable-baselines3", "torch", "pettingzoo", "pymunk", "numpy"):
        try:
            found.append(f"{name} {metadata.version(name)}")
        except metadata.PackageNotFoundError:
            pass
    return ", ".join(found) or "(no package versions found)"


def _seed_text(seeds) -> str:
    seeds = list(seeds)
    if len(seeds) > 2 and seeds == list(range(seeds[0], seeds[-1] + 1)):
        return f"{seeds[0]}-{seeds[-1]}"
    return ", ".join(map(str, seeds))


def _read_text(path: pathlib.Path) -> str | None:
    try:
        return path.read_text()
    except OSError:
        return None


# ---------------------------------------------------------------------- plot helpers
def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_-]+", "_", text)


def _save(fig, plt, run_dir: pathlib.Path, name: str, dpi: int = 100) -> None:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    atomic_write(run_dir / "plots" / name, buf.getvalue())


def load_npz(path: pathlib.Path) -> dict | None:
    """The arrays of ``path``, or None when it is missing or unreadable."""
    if not path.is_file():
        return None
    try:  # opened here: np.load leaves the file it opened open when the zip is torn
        with open(path, "rb") as fh, np.load(fh) as f:
            return {k: np.asarray(f[k]) for k in f.files}
    except Exception:  # a torn or foreign file (BadZipFile, ValueError, OSError ...)
        return None


def _learned(exp) -> list:
    return [p for p in exp.policies if not p.fixed]


def _colour(exp, label: str) -> str:
    for p in exp.policies:
        if p.label == label and p.name in FIXED_COLOURS:
            return FIXED_COLOURS[p.name]
    labels = [p.label for p in _learned(exp)]
    return POLICY_COLOURS[labels.index(label) % len(POLICY_COLOURS)] if label in labels else "0.3"


# ---------------------------------------------------------------------- 1. learning curves
def _learning_curves(exp, run_dir, rows, results, section: Section) -> None:
    from matplotlib.ticker import FuncFormatter

    learned = _learned(exp)
    if not learned:
        section.notes.append("no learned policy in this config")
        return
    without: list[str] = []
    for sc in exp.scenarios:
        for task in exp.tasks:
            curves = []
            for p in learned:
                if task not in p.tasks:
                    continue
                runs = []
                for seed in exp.training_seeds:
                    data = load_npz(run_dir / "models" / unit_id(p.label, sc.label, task, seed) / "eval" / "evaluations.npz")
                    if data is not None and "timesteps" in data and "results" in data and len(data["timesteps"]):
                        runs.append(data)
                if runs:
                    curves.append((p.label, runs))
                else:
                    without.append(f"{p.label} ({sc.label}, {task})")
            if not curves:
                continue
            has_success = any("successes" in r and r["successes"].size for _, runs in curves for r in runs)
            plt = figure_module()
            panels = 2 if has_success else 1
            fig, axes = plt.subplots(1, panels, figsize=(5.2 * panels + 1.6, 3.8), squeeze=False)
            axes = axes[0]
            for label, runs in curves:
                colour = _colour(exp, label)
                if has_success:
                    _band(axes[0], [(r["timesteps"], np.mean(r["successes"], axis=1)) for r in runs if "successes" in r],
                          colour, label)
                _band(axes[-1], [(r["timesteps"], np.mean(r["results"], axis=1)) for r in runs], colour, label)
            if has_success:
                axes[0].set_ylabel("evaluation success rate")
                axes[0].set_ylim(-0.05, 1.05)
            axes[-1].set_ylabel("evaluation mean return")
            for ax in axes:
                ax.set_xlabel("training timesteps (thousands)")
                ax.xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{x / 1000:g}"))
                ax.grid(True, alpha=0.3)
            axes[-1].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
            fig.suptitle(f"{sc.label}, task {task}: SB3 evaluations during training "
                         f"(mean over {_count(len(exp.training_seeds), 'training seed')}, band: min-max)", fontsize=10)
            fig.tight_layout()
            name = f"learning_{_slug(sc.label)}_{_slug(task)}.png"
            _save(fig, plt, run_dir, name)
            section.figures.append(Figure(
                f"learning curves, {sc.label}, {task}", name,
                "each line is the mean over training seeds of SB3's periodic evaluation during training "
                "(deterministic actions, the hyperparameters' eval_episodes on the training scenario, the same reset "
                "seeds at every evaluation, none of them an evaluation seed of this report); the band spans the "
                "seeds' minimum and maximum. Success rate (when the env reports it) and mean episode return (the "
                "team reward; per robot for the shared wrapper) against training timesteps."))
    if without:
        section.notes.append(f"no evaluations.npz (no periodic evaluation during training, e.g. bc, or eval_freq "
                             f"above the budget) for: {', '.join(without)}")


def _band(ax, series: list[tuple[np.ndarray, np.ndarray]], colour: str, label: str) -> None:
    """Mean and min-max band over seeds; seeds evaluated at other timesteps are interpolated onto
    the common timesteps of the first seed within the range all seeds cover."""
    if not series:
        return
    grid = np.asarray(series[0][0], dtype=float)
    low = max(float(np.min(t)) for t, _ in series)
    high = min(float(np.max(t)) for t, _ in series)
    grid = grid[(grid >= low) & (grid <= high)]
    if grid.size == 0:  # the seeds do not overlap: draw each on its own
        for t, y in series:
            ax.plot(t, y, color=colour, linewidth=1.2, marker=".", label=label)
            label = None
        return
    stack = np.array([np.interp(grid, np.asarray(t, dtype=float), y) for t, y in series])
    ax.plot(grid, stack.mean(axis=0), color=colour, linewidth=1.6, marker=".",
            label=f"{label} ({len(series)} seed{'s' if len(series) > 1 else ''})")
    if len(series) > 1:
        ax.fill_between(grid, stack.min(axis=0), stack.max(axis=0), color=colour, alpha=0.2, linewidth=0)


# ---------------------------------------------------------------------- 2. success bars
def _success_bars(exp, run_dir, rows, results, section: Section) -> None:
    if not rows:
        section.notes.append("no summary rows (nothing evaluated)")
        return
    plt = figure_module()
    ordered = _grouped(exp, rows)
    n_sc, n_task = len(exp.scenarios), len(exp.tasks)
    width = max(len([r for r in ordered if r["scenario"] == s.label and r["task"] == t])
                for s in exp.scenarios for t in exp.tasks)
    fig, axes = plt.subplots(n_sc, n_task, figsize=(n_task * max(3.6, 0.7 * width + 1.5), 3.4 * n_sc), squeeze=False)
    for i, sc in enumerate(exp.scenarios):
        for j, task in enumerate(exp.tasks):
            ax = axes[i][j]
            group = [r for r in ordered if r["scenario"] == sc.label and r["task"] == task]
            x = np.arange(len(group))
            rate = np.array([r["success_rate"] for r in group])
            lo = np.array([r["success_ci95"][0] for r in group])
            hi = np.array([r["success_ci95"][1] for r in group])
            ax.bar(x, rate, color=[_colour(exp, r["policy"]) for r in group], alpha=0.85)
            ax.errorbar(x, rate, yerr=np.vstack([np.clip(rate - lo, 0, None), np.clip(hi - rate, 0, None)]),
                        fmt="none", ecolor="black", capsize=4, linewidth=1.2)
            for k, r in enumerate(group):
                ax.annotate(f"{r['success_rate']:.2f}", (k, 1.02), ha="center", va="bottom", fontsize=8)
            covered = [(k, r["mean_goal_distance_covered"]) for k, r in enumerate(group)
                       if r.get("mean_goal_distance_covered") is not None]
            if covered:
                ax.scatter(*zip(*covered), marker="D", s=22, facecolor="white", edgecolor="black", zorder=3)
            ax.set_xticks(x, [r["policy"] for r in group], rotation=30, ha="right", fontsize=8)
            ax.set_ylim(min([0.0] + [c - 0.05 for _, c in covered]), 1.15)
            ax.set_ylabel("success rate (bar), goal distance\ncovered (diamond)" if covered else "success rate",
                          fontsize=8 if covered else None)
            ax.set_title(f"{sc.label} ({_count(len(sc.seeds), 'episode')}), task {task}", fontsize=9)
            ax.grid(True, axis="y", alpha=0.3)
            if not group:
                ax.text(0.5, 0.5, "not evaluated", ha="center", va="center", transform=ax.transAxes)
    fig.tight_layout()
    _save(fig, plt, run_dir, "success_rates.png")
    section.figures.append(Figure(
        "success rates", "success_rates.png",
        "one panel per scenario (rows) and task (columns); a bar is a policy's success rate over the evaluation "
        "episodes (learned policies: the mean over training seeds; the value is printed above), the whiskers its "
        "95 % interval as in the summary table; the white diamond is the mean goal distance covered (the "
        "fraction of the object's start distance to the goal that it came, same axis). Expert first, then the "
        "learned policies, then the anchors (random, forward, zero); the fixed policies' bars repeat in every task "
        "column."))


# ---------------------------------------------------------------------- 3. trajectories
def _best_learned(rows: list[dict], scenario: str) -> dict | None:
    learned = [r for r in rows if r["scenario"] == scenario and r["algo"] not in FIXED_POLICIES]
    if not learned:
        return None
    return min(learned, key=lambda r: (-r["success_rate"], r["mean_episode_time_s"]))


def _fixed_label(exp, name: str) -> str | None:
    return next((p.label for p in exp.policies if p.name == name), None)


def _world(exp, sc):
    """The reset snapshot of the first evaluation episode (obstacles, arena, goal, robot radius)."""
    from envs import transport_v1

    env = transport_v1.parallel_env(scenario=sc.spec, action_mode=exp.action_mode)
    try:
        env.reset(seed=sc.seeds[0])
        return env.unwrapped.snapshot()
    finally:
        env.close()


def _trajectories(exp, run_dir, rows, results, section: Section) -> None:
    expert = _fixed_label(exp, "expert")
    for sc in exp.scenarios:
        entries = []  # (label, trajectory, style)
        if expert is not None:
            traj = load_npz(run_dir / "evals" / f"{expert}-{sc.label}.traj.npz")
            if traj is not None and "robot_poses" in traj:
                entries.append((expert if expert == "expert" else f"{expert} (expert)", traj, "-", "black"))
            else:
                section.notes.append(f"{sc.label}: no expert trajectory (evals/{expert}-{sc.label}.traj.npz)")
        best = _best_learned(rows, sc.label)
        if best is not None:
            uid = unit_id(best["policy"], sc.label, best["task"], min(best["seeds"]))
            traj = load_npz(run_dir / "evals" / f"{uid}.traj.npz")
            if traj is not None and "robot_poses" in traj:
                entries.append((f"{best['policy']}, {best['task']} (best learned, seed {min(best['seeds'])}, "
                                f"success {best['success_rate']:.2f})", traj, "--", "tab:purple"))
            else:
                section.notes.append(f"{sc.label}: no trajectory of the best learned policy (evals/{uid}.traj.npz)")
        if not entries:
            continue
        try:
            snap = _world(exp, sc)
            obstacles, radius = snap.obstacles, snap.robot_params.radius
        except Exception as exc:  # e.g. a scenario file moved since the run: draw without obstacles
            section.notes.append(f"{sc.label}: obstacles not drawn, the scenario could not be rebuilt "
                                 f"({type(exc).__name__}: {exc})")
            from envs.transport.params import RobotParams

            obstacles, radius = (), RobotParams().radius
        plt = figure_module()
        from matplotlib.lines import Line2D
        from matplotlib.patches import Circle

        arena = tuple(float(a) for a in entries[0][1]["arena"])
        fig, ax = plt.subplots(figsize=(6.5 * arena[0] / arena[1] + 3.4, 6.5))
        draw_world(ax, obstacles, arena, np.asarray(entries[0][1]["goal"]), float(entries[0][1]["goal_tolerance"]))
        first = entries[0][1]
        draw_outline(ax, first["object_vertices"], fill="0.88", color="0.45", linestyle="--", linewidth=1.2, zorder=2)
        for i in range(first["robot_poses"].shape[1]):
            ax.add_patch(Circle(first["robot_poses"][0, i, :2], radius, fill=False, edgecolor=ROBOT_COLOURS[i % 3],
                                linewidth=1.0, zorder=3))
        handles = [Line2D([], [], color="0.45", linestyle="--", label="object at start")]
        for label, traj, style, colour in entries:
            poses, objects = traj["robot_poses"], traj["object_pose"]
            for i in range(poses.shape[1]):
                ax.plot(poses[:, i, 0], poses[:, i, 1], style, color=ROBOT_COLOURS[i % 3], linewidth=1.3, zorder=3)
                ax.add_patch(Circle(poses[-1, i, :2], radius, facecolor=ROBOT_COLOURS[i % 3], alpha=0.2,
                                    edgecolor=ROBOT_COLOURS[i % 3], linestyle=style, zorder=3))
            ax.plot(objects[:, 0], objects[:, 1], ":", color=colour, linewidth=1.4, zorder=4)
            draw_outline(ax, object_outline(traj["object_vertices"], objects[0, :2], objects[-1]), color=colour,
                         linestyle=style, linewidth=2.0, zorder=4)
            end = "reached the goal" if _reached(traj) else f"{traj['time'][-1]:.0f} s, goal not reached"
            handles.append(Line2D([], [], color=colour, linestyle=style, linewidth=2.0,
                                  label=f"{label}: object at end ({end}); dotted: centroid path"))
        for i in range(first["robot_poses"].shape[1]):
            handles.append(Line2D([], [], color=ROBOT_COLOURS[i % 3], label=f"robot_{i} ({role_name(i)}) path"))
        handles.append(Line2D([], [], color="tab:red", marker="*", linestyle="none", markersize=10, label="goal"))
        ax.legend(handles=handles, fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
        frame_arena(ax, arena, f"{sc.label}: first evaluation episode (reset seed {sc.seeds[0]})")
        fig.tight_layout()
        name = f"trajectories_{_slug(sc.label)}.png"
        _save(fig, plt, run_dir, name, dpi=110)
        styles = [("the expert solid" if style == "-" else "the best learned policy (highest success rate, then "
                   "shortest mean episode time; its lowest training seed's model) dashed") for _, _, style, _ in entries]
        section.figures.append(Figure(
            f"trajectories, {sc.label}", name,
            f"the first evaluation episode (reset seed {sc.seeds[0]}), {' and '.join(styles)}"
            f"{' on the same axes' if len(entries) > 1 else ''}. Robot paths in the robot's colour, open discs at the start and shaded ones at the "
            "end; the object's centroid path dotted and its outline at the end in the policy's colour; grey: "
            "obstacles and the object at the start; red star and dashed circle: the goal and its tolerance."))
    unplotted = [sc.label for sc in exp.scenarios if _best_learned(rows, sc.label) is None]
    if unplotted and _learned(exp):
        section.notes.append(f"no evaluated learned policy on: {', '.join(unplotted)} (expert only)")


def _reached(traj: dict) -> bool:
    final = traj["object_pose"][-1, :2]
    return bool(np.hypot(*(np.asarray(traj["goal"]) - final)) <= float(traj["goal_tolerance"]))


# ---------------------------------------------------------------------- 4. tracking
def _tracking(exp, run_dir, rows, results, section: Section) -> None:
    if "track" not in exp.tasks:
        return  # no track task: no section
    expert = _fixed_label(exp, "expert")
    for sc in exp.scenarios:
        curves = []
        candidates = [] if expert is None else [(expert if expert == "expert" else f"{expert} (expert)",
                                                 f"{expert}-{sc.label}", "black")]
        candidates += [(f"{p.label} (track, seed {min(exp.training_seeds)})",
                        unit_id(p.label, sc.label, "track", min(exp.training_seeds)), _colour(exp, p.label))
                       for p in _learned(exp) if "track" in p.tasks]
        missing = []
        for label, uid, colour in candidates:
            traj = load_npz(run_dir / "evals" / f"{uid}.traj.npz")
            errors = None if traj is None else traj.get("tracking_errors")
            if errors is None or errors.ndim != 2 or errors.shape[0] == 0:
                missing.append(label.split(" (")[0])
                continue
            dt = float(np.diff(traj["time"][:2])[0]) if len(traj.get("time", ())) > 1 else 0.1
            curves.append((label, errors, dt, colour))
        if missing:
            section.notes.append(f"{sc.label}: no tracking errors (no planner reference, or no trajectory file) for "
                                 f"{', '.join(missing)}")
        if not curves:
            continue
        plt = figure_module()
        fig, ax = plt.subplots(figsize=(9, 3.8))
        for label, errors, dt, colour in curves:
            t = np.arange(errors.shape[0]) * dt
            ax.plot(t, 1e3 * errors.mean(axis=1), color=colour, linewidth=1.3,
                    label=f"{label}: RMS {1e3 * np.sqrt(np.mean(errors ** 2)):.1f} mm")
            ax.fill_between(t, 1e3 * errors.min(axis=1), 1e3 * errors.max(axis=1), color=colour, alpha=0.15, linewidth=0)
        ax.set_xlabel("time with a reference (s; back-off steps left out)")
        ax.set_ylabel("position error to reference (mm)")
        ax.set_yscale("symlog", linthresh=10.0)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
        ax.set_title(f"{sc.label}: tracking error in the first evaluation episode (reset seed {sc.seeds[0]})", fontsize=10)
        fig.tight_layout()
        name = f"tracking_{_slug(sc.label)}.png"
        _save(fig, plt, run_dir, name)
        section.figures.append(Figure(
            f"tracking error, {sc.label}", name,
            "each robot's distance to its reference from the paper's planner at every step with a reference "
            "(approach and transport, 0.1 s apart; back-off steps after a failed plan are left out, so the time axis "
            "joins the pieces) in the first evaluation episode: the line is the mean over the three robots, the "
            "band their min-max; the legend gives the RMS over robots and steps (the summary's reference RMSE for "
            "that episode). The y axis is linear below 10 mm and logarithmic above."))


__all__ = ["write_report"]
