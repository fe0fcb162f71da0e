"""Reproduce the paper's tracking-error figures 7-12 on the numpy plant of Eqs. 2-3.

    python -m experiments.reproduce_paper --out DIR [--short]

Runs the transport phase of the paper's two experiments (Section 5, Eqs. 45-50): the
leader's reference moves in a straight line (45 deg in the convex run, +y in the concave
run) and the followers keep fixed formation offsets (a rigid-body translation). Every robot
goes through the kinematic sliding-mode law (Eq. 34) and the adaptive integral sliding-mode
torque law (Eq. 41) at the paper's dt = 0.1 s, with the torque held over the period while the
plant integrates with 0.01 s substeps. Both presets run two starts: on the reference at rest
(``convex``, ``concave``: the robots have reached their proper points, as in the paper) and
off it (``convex_offset``, ``concave_offset``).

Writes DIR/tracking.json (per preset, run and robot: peak_position_error_m,
steady_position_error_m = RMS over the last half of the run, final_position_error_m,
peak_heading_error_rad and the peak velocity errors) and DIR/<preset>_<run>.png (x, y, theta and v, omega errors against
time, like Figs. 7-12). A benchmark-style script: not collected by pytest.

    python -m experiments.reproduce_paper --env --out DIR [--action-mode torque|velocity] [--short]

The env mode runs the scripted expert (``controllers.expert.ExpertPolicy``) on the pymunk env's
``paper_convex`` and ``paper_concave`` scenarios (seed 0) and writes, per run,
DIR/env_<run>_trajectories.png (like Figs. 6 and 13) and DIR/env_<run>_tracking.png (like
Figs. 7-12: robot-frame errors x_E, y_E, theta_E of Eq. 26 and velocity errors V_d - V of
Eq. 37 during the transport phase(s)), and DIR/env_tracking.json (see ``run_env_mode``).
``--short`` stops each episode ``ENV_SHORT_TRANSPORT_STEPS`` control steps after transport starts.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import pathlib
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np

from controllers.dynamic import AdaptiveISMC
from controllers.kinematic import kinematic_smc, tracking_error
from envs.transport.angles import wrap_angle
from controllers.presets import PRESETS, ControllerPreset
from controllers.rollout import RolloutObserver, rollout
from envs.transport.env import ACTION_MODES
from envs.transport.params import PAPER_ROBOT, RobotParams
from envs.unicycle import Disturbance, UnicyclePlant
from experiments import plots

if TYPE_CHECKING:
    from envs.transport.snapshot import Snapshot

Reference = Callable[[float], tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]
"""t [s] -> (pose (N, 3) [m, m, rad], v (N,) [m/s], omega (N,) [rad/s], dv/dt (N,) [m/s^2])."""

CONTROL_PERIOD = 0.1
"""Control period of both controllers, the paper's dt [s]."""
SUBSTEP = 0.01
"""Plant integration substep, the env's physics step [s]."""
TRANSPORT_SPEED = 0.05
"""Cruise speed of the formation's reference [m/s] (within v_max = 0.08 m/s)."""
RAMP_TIME = 4.0
"""Raised-cosine ramp of the reference speed from rest to TRANSPORT_SPEED [s]."""
DURATION = 30.0
"""Length of each run [s] (the paper's error plots span about 25 s)."""
SHORT_DURATION = 3.0
"""Length of each run with --short [s] (smoke test)."""


@dataclasses.dataclass(frozen=True)
class PaperRun:
    """One of the paper's transport runs (Section 5, docs/method.md#paper-runs)."""

    name: str
    """Run name (the key in tracking.json)."""
    proper_points: tuple[tuple[float, float], ...]
    """Leader first, then followers 1 and 2 [m]; the followers' formation offsets follow."""
    heading: float
    """Transport direction theta_w [rad] (Eqs. 47, 50)."""


CONVEX = PaperRun("convex", ((1.8, 1.7), (1.2, 0.2), (1.0, 1.1)), np.pi / 4)
"""Convex run (Fig. 6, Eqs. 45-47): transport at 45 deg."""
CONCAVE = PaperRun("concave", ((1.9, 1.8), (2.5, 1.0), (1.4, 1.0)), np.pi / 2)
"""Concave run (Fig. 13, Eqs. 48-50): transport along +y."""

START_OFFSETS = ((-0.05, 0.05, 0.2), (0.05, -0.08, -0.3), (-0.08, -0.05, 0.4))
"""Offset start per robot in its reference's frame: (along [m], left [m], heading [rad])."""


def formation_line_reference(
    proper_points: Sequence[Sequence[float]],
    heading: float,
    speed: float = TRANSPORT_SPEED,
    ramp_time: float = RAMP_TIME,
) -> Reference:
    """Rigid formation translating along ``heading`` [rad] at ``speed`` [m/s] (Eqs. 45-50).

    The along-track distance is d(t) = speed (t - ramp/2 (1 - ...)) from a raised-cosine speed
    ramp v(t) = speed (1 - cos(pi t / ramp)) / 2 for t < ramp_time [s]; omega_w = 0.
    """
    start = np.asarray(proper_points, dtype=float)
    n = start.shape[0]
    direction = np.array([np.cos(heading), np.sin(heading)])
    ones = np.ones(n)

    def reference(t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        if t < ramp_time:
            phase = np.pi * t / ramp_time
            v = 0.5 * speed * (1.0 - np.cos(phase))
            vdot = 0.5 * speed * np.pi / ramp_time * np.sin(phase)
            dist = 0.5 * speed * (t - ramp_time / np.pi * np.sin(phase))
        else:
            v, vdot = speed, 0.0
            dist = speed * (t - 0.5 * ramp_time)
        pose = np.empty((n, 3))
        pose[:, :2] = start + dist * direction
        pose[:, 2] = heading
        return pose, v * ones, 0.0 * ones, vdot * ones

    return reference


def offset_poses(ref_pose: np.ndarray, offsets: Sequence[Sequence[float]]) -> np.ndarray:
    """Poses displaced from ``ref_pose`` (N, 3) by (along, left, heading) offsets in its frame."""
    off = np.asarray(offsets, dtype=float)
    cos_t, sin_t = np.cos(ref_pose[:, 2]), np.sin(ref_pose[:, 2])
    pose = ref_pose.copy()
    pose[:, 0] += cos_t * off[:, 0] - sin_t * off[:, 1]
    pose[:, 1] += sin_t * off[:, 0] + cos_t * off[:, 1]
    pose[:, 2] += off[:, 2]
    return pose


def simulate_tracking(
    preset: ControllerPreset,
    reference: Reference,
    initial_pose: np.ndarray,
    duration: float,
    *,
    robot: RobotParams = PAPER_ROBOT,
    control_period: float = CONTROL_PERIOD,
    substep: float = SUBSTEP,
    mass_scale: float = 1.0,
    inertia_scale: float = 1.0,
    disturbance: Disturbance | None = None,
) -> dict[str, np.ndarray]:
    """Closed loop kinematic SMC -> adaptive ISMC -> plant (Fig. 5), torque held per period.

    The robots start at ``initial_pose`` (N, 3) at rest. Returns arrays over the control
    steps k (t_k = k control_period): ``time`` (K,), ``pose``/``ref_pose`` (K, N, 3),
    ``world_error`` (K, N, 3) = (x_w - x, y_w - y, wrap(theta_w - theta)) [m, m, rad],
    ``velocity_error`` (K, N, 2) = V_d - V (Eq. 37) [m/s, rad/s], ``v_desired`` and
    ``velocity`` (K, N, 2), ``torque`` (K, N, 2) [N m] and ``c_hat`` (K, N).
    """
    initial_pose = np.asarray(initial_pose, dtype=float)
    n = initial_pose.shape[0]
    plant = UnicyclePlant(
        robot, n, substep=substep, mass_scale=mass_scale, inertia_scale=inertia_scale, disturbance=disturbance
    )
    plant.reset(initial_pose)
    ctrl = AdaptiveISMC(preset.dynamic, robot=robot, n_robots=n)
    steps = int(round(duration / control_period))
    out = {
        "time": control_period * np.arange(steps),
        "pose": np.empty((steps, n, 3)),
        "ref_pose": np.empty((steps, n, 3)),
        "v_desired": np.empty((steps, n, 2)),
        "velocity": np.empty((steps, n, 2)),
        "torque": np.empty((steps, n, 2)),
        "c_hat": np.empty((steps, n)),
    }
    v_desired = np.empty((n, 2))
    for k in range(steps):
        ref_pose, v_ref, omega_ref, vdot_ref = reference(k * control_period)
        v_desired[:, 0], v_desired[:, 1] = kinematic_smc(plant.pose, ref_pose, v_ref, omega_ref, vdot_ref, preset.kinematic,
                                                         v_max=robot.v_max, omega_max=robot.omega_max)
        tau = ctrl.step(v_desired, plant.velocity, control_period)
        out["pose"][k] = plant.pose
        out["ref_pose"][k] = ref_pose
        out["v_desired"][k] = v_desired
        out["velocity"][k] = plant.velocity
        out["torque"][k] = tau
        out["c_hat"][k] = ctrl.c_hat
        plant.step(tau, control_period)
    out["world_error"] = out["ref_pose"] - out["pose"]
    out["world_error"][..., 2] = wrap_angle(out["world_error"][..., 2])
    out["velocity_error"] = out["v_desired"] - out["velocity"]
    return out


def tracking_metrics(result: dict[str, np.ndarray]) -> dict[str, dict[str, float]]:
    """Per robot: peak, steady (RMS over the last half) and final position error [m], peak
    heading error [rad], peak |v_d - v| [m/s] and |omega_d - omega| [rad/s]."""
    err = result["world_error"]
    dist = np.hypot(err[..., 0], err[..., 1])
    half = dist.shape[0] // 2
    steady = np.sqrt(np.mean(dist[half:] ** 2, axis=0))
    verr = np.abs(result["velocity_error"])
    return {
        f"robot_{i}": {
            "peak_position_error_m": float(dist[:, i].max()),
            "steady_position_error_m": float(steady[i]),
            "final_position_error_m": float(dist[-1, i]),
            "peak_heading_error_rad": float(np.abs(err[:, i, 2]).max()),
            "peak_v_error_m_s": float(verr[:, i, 0].max()),
            "peak_omega_error_rad_s": float(verr[:, i, 1].max()),
        }
        for i in range(dist.shape[1])
    }


def plot_errors(result: dict[str, np.ndarray], title: str, path: pathlib.Path) -> None:
    """PNG of the x, y, theta errors (Figs. 7-9) and v, omega errors (Figs. 10-12) against time."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels = ("x error [m]", "y error [m]", "theta error [rad]", "v error [m/s]", "omega error [rad/s]")
    series = [result["world_error"][..., j] for j in range(3)] + [result["velocity_error"][..., j] for j in range(2)]
    names = ("leader", "follower 1", "follower 2")
    fig, axes = plt.subplots(len(labels), 1, figsize=(7, 10), sharex=True)
    for ax, label, data in zip(axes, labels, series):
        for i in range(data.shape[1]):
            style = ("-", "--", ":")[i % 3]  # identical robots overlap; the styles keep all visible
            ax.plot(result["time"], data[:, i], style, label=names[i] if i < len(names) else f"robot {i}")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def run_plant_mode(out_dir: pathlib.Path, duration: float) -> dict:
    """Both presets x both paper runs x (on-reference, offset) starts on the numpy plant."""
    out_dir.mkdir(parents=True, exist_ok=True)
    results: dict = {}
    for preset in PRESETS.values():
        results[preset.name] = {}
        for run in (CONVEX, CONCAVE):
            reference = formation_line_reference(run.proper_points, run.heading)
            on_ref = reference(0.0)[0]
            for run_name, start in ((run.name, on_ref), (f"{run.name}_offset", offset_poses(on_ref, START_OFFSETS))):
                result = simulate_tracking(preset, reference, start, duration)
                results[preset.name][run_name] = tracking_metrics(result)
                plot_errors(result, f"{preset.name} preset, {run_name} run", out_dir / f"{preset.name}_{run_name}.png")
    report = {
        "mode": "plant",
        "settings": {
            "duration_s": duration,
            "control_period_s": CONTROL_PERIOD,
            "substep_s": SUBSTEP,
            "transport_speed_m_s": TRANSPORT_SPEED,
            "ramp_time_s": RAMP_TIME,
            "start_offsets_along_left_heading": START_OFFSETS,
            "steady_window": "RMS of the position error over the last half of the run",
            "paper_reported_scale": "leader and follower 2 within about +-5e-3 (m, rad); follower 1 within about +-0.2",
        },
        "results": results,
    }
    (out_dir / "tracking.json").write_text(json.dumps(report, indent=2))
    return report


# ---------------------------------------------------------------------------- env mode

ENV_RUNS = ("paper_convex", "paper_concave")
"""Built-in env scenarios run by ``--env`` (Figs. 6 and 13)."""
ENV_SEED = 0
"""Reset seed of every env run."""
ENV_SHORT_TRANSPORT_STEPS = 100
"""With ``--short``, control steps run after the first transport start (then the episode is cut)."""
PAPER_SCALE = (5e-3, 0.2, 5e-3)
"""The paper's reported tracking-error scale per robot (leader, follower 1, follower 2), Figs. 7-9 [m, rad]."""
PAPER_SCALE_TEXT = "leader and follower 2 within about +-5e-3 (m, rad); follower 1 within about +-0.2"


@dataclasses.dataclass(frozen=True)
class ExpertEpisode:
    """One episode of the scripted expert in the env, as arrays over its K control steps."""

    scenario: str
    """Scenario name."""
    action_mode: str
    """``"torque"`` or ``"velocity"``."""
    seed: int
    """Reset seed."""
    time: np.ndarray
    """(K,) time of each control step since reset [s]."""
    phases: tuple[str, ...]
    """(K,) the expert's phase at each step."""
    poses: np.ndarray
    """(K, 3, 3) robot poses (x [m], y [m], theta [rad])."""
    velocities: np.ndarray
    """(K, 3, 2) measured (v [m/s], omega [rad/s])."""
    commands: np.ndarray
    """(K, 3, 2) the kinematic SMC's (v_d [m/s], omega_d [rad/s])."""
    references: np.ndarray
    """(K, 3, 6) reference rows (x, y, theta, v, omega, vdot); NaN while backing off."""
    object_poses: np.ndarray
    """(K, 3) object (x [m], y [m], phi [rad] since the start)."""
    proper_points: np.ndarray | None
    """(3, 2) the first plan's proper points in robot order [m], or None without a plan."""
    replans: int
    """The expert's re-plan count."""
    success: bool
    """Whether the env reported success."""
    episode_time: float
    """Simulated time at the episode's end [s]."""
    start: Snapshot | None
    """``Snapshot`` at reset (obstacles, arena, goal, robot parameters, initial object corners)."""
    end: Snapshot | None
    """``Snapshot`` at the end."""

    @property
    def transport_mask(self) -> np.ndarray:
        """(K,) bool: steps tracked in the transport phase."""
        return np.array([p == "transport" for p in self.phases])

    @property
    def transport_starts(self) -> list[int]:
        """Step indices where a transport phase begins."""
        mask = self.transport_mask
        return [k for k in range(len(mask)) if mask[k] and (k == 0 or not mask[k - 1])]


class _TransportStop(RolloutObserver):
    """Ends an expert episode ``transport_steps`` control steps after its first transport step
    (None: never)."""

    def __init__(self, policy, transport_steps: int | None):
        self.policy = policy
        self.transport_steps = transport_steps
        self.first_transport: int | None = None
        """Index in ``policy.log`` of the first transport step."""

    def on_step(self, env, actions, rewards, infos) -> bool:
        log = self.policy.log
        if self.first_transport is None and log[-1]["phase"] == "transport":
            self.first_transport = len(log) - 1
        return (self.transport_steps is not None and self.first_transport is not None
                and len(log) - self.first_transport >= self.transport_steps)


def run_expert_episode(scenario: str, action_mode: str = "torque", seed: int = ENV_SEED,
                       transport_steps: int | None = None) -> ExpertEpisode:
    """Run ``ExpertPolicy`` on the env's ``scenario`` from ``reset(seed)`` until the episode ends
    (success or the env's max_cycles), or ``transport_steps`` control steps after the first
    transport start when given."""
    from controllers.expert import ExpertPolicy
    from envs import transport_v1

    if transport_steps is not None and transport_steps < 1:
        raise ValueError(f"transport_steps must be >= 1 or None, got {transport_steps!r}")
    env = transport_v1.parallel_env(scenario=scenario, action_mode=action_mode)
    policy = ExpertPolicy(env)
    run = rollout(env, policy, seed, [_TransportStop(policy, transport_steps)])
    env.close()
    log = policy.log
    nan_rows = np.full((3, 6), np.nan)
    return ExpertEpisode(
        scenario=scenario, action_mode=action_mode, seed=seed,
        time=np.array([e["time"] for e in log]),
        phases=tuple(e["phase"] for e in log),
        poses=np.array([e["poses"] for e in log]),
        velocities=np.array([e["velocities"] for e in log]),
        commands=np.array([e["command"] for e in log]),
        references=np.array([nan_rows if e["reference"] is None else e["reference"] for e in log]),
        object_poses=np.array([e["object_pose"] for e in log]),
        proper_points=np.array(policy.plans[0].proper_points) if policy.plans else None,
        replans=int(policy.replans), success=run.success, episode_time=float(run.end.time), start=run.start, end=run.end,
    )


def transport_errors(episode: ExpertEpisode) -> tuple[np.ndarray, np.ndarray]:
    """Robot-frame tracking errors (K, 3, 3) = (x_E [m], y_E [m], theta_E [rad]) of Eq. 26 and
    velocity errors (K, 3, 2) = V_d - V (Eq. 37) [m/s, rad/s]; NaN outside the transport phase."""
    mask = episode.transport_mask
    pose_error = np.full(episode.poses.shape, np.nan)
    velocity_error = np.full(episode.commands.shape, np.nan)
    if mask.any():
        poses, refs = episode.poses[mask], episode.references[mask, :, :3]
        pose_error[mask] = tracking_error(poses.reshape(-1, 3), refs.reshape(-1, 3)).reshape(poses.shape)
        velocity_error[mask] = episode.commands[mask] - episode.velocities[mask]
    return pose_error, velocity_error


def expert_episode_metrics(episode: ExpertEpisode) -> dict:
    """Per run: success, times, replans; per robot the transport-phase RMS and peak position
    error hypot(x_E, y_E) [m], peak |theta_E| [rad] and peak velocity errors (null without transport)."""
    pose_error, velocity_error = transport_errors(episode)
    mask = episode.transport_mask
    starts = episode.transport_starts
    robots = {}
    for i in range(pose_error.shape[1]):
        metrics: dict = {"role": plots.role_name(i), "paper_scale": PAPER_SCALE[i] if i < len(PAPER_SCALE) else None}
        if mask.any():
            dist = np.hypot(pose_error[mask, i, 0], pose_error[mask, i, 1])
            metrics.update({
                "rms_position_error_m": float(np.sqrt(np.mean(dist**2))),
                "peak_position_error_m": float(dist.max()),
                "peak_heading_error_rad": float(np.abs(pose_error[mask, i, 2]).max()),
                "peak_v_error_m_s": float(np.abs(velocity_error[mask, i, 0]).max()),
                "peak_omega_error_rad_s": float(np.abs(velocity_error[mask, i, 1]).max()),
            })
        else:
            metrics.update(dict.fromkeys(ENV_ROBOT_KEYS[2:]))
        robots[f"robot_{i}"] = metrics
    return {
        "success": episode.success,
        "episode_time_s": episode.episode_time,
        "transport_start_s": round(float(episode.time[starts[0]]), 6) if starts else None,
        "transport_phases": len(starts),
        "transport_steps": int(mask.sum()),
        "replans": episode.replans,
        "robots": robots,
    }


ENV_ROBOT_KEYS = ("role", "paper_scale", "rms_position_error_m", "peak_position_error_m", "peak_heading_error_rad",
                  "peak_v_error_m_s", "peak_omega_error_rad_s")
"""Keys of each robot's entry in env_tracking.json."""
ENV_RUN_KEYS = ("success", "episode_time_s", "transport_start_s", "transport_phases", "transport_steps", "replans", "robots")
"""Keys of each run's entry in env_tracking.json."""


def plot_expert_episode(episode: ExpertEpisode, out_dir: pathlib.Path, name: str) -> None:
    """DIR/env_<name>_trajectories.png and DIR/env_<name>_tracking.png."""
    start = episode.start
    starts = episode.transport_starts
    outcome = f"success at {episode.episode_time:.1f} s" if episode.success else f"no success by {episode.episode_time:.1f} s"
    head = f"{episode.scenario}, {episode.action_mode} mode, seed {episode.seed}: {outcome}, {episode.replans} re-plan(s)"
    plots.plot_trajectories(
        out_dir / f"env_{name}_trajectories.png", title=head, poses=episode.poses, phases=episode.phases,
        object_poses=episode.object_poses, initial_vertices=np.asarray(start.object_vertices),
        initial_centroid=np.asarray(start.object_pose[:2]), transport_index=starts[0] if starts else None,
        proper_points=episode.proper_points, obstacles=start.obstacles, arena=start.arena, goal=np.asarray(start.goal),
        goal_tolerance=start.goal_tolerance, radius=start.robot_params.radius)
    pose_error, velocity_error = transport_errors(episode)
    t0 = episode.time[starts[0]] if starts else 0.0
    keep = episode.time >= t0 if starts else np.zeros(len(episode.time), dtype=bool)
    plots.plot_tracking(
        out_dir / f"env_{name}_tracking.png", title=f"{head}\ntransport phase(s) only; dotted lines: a new transport phase",
        time=episode.time[keep] - t0, pose_error=pose_error[keep], velocity_error=velocity_error[keep],
        transport_starts=[episode.time[k] - t0 for k in starts], paper_scale=PAPER_SCALE)


def run_env_mode(out_dir: pathlib.Path, action_mode: str = "torque", short: bool = False) -> dict:
    """The expert on ``ENV_RUNS`` in the pymunk env: writes the PNGs and DIR/env_tracking.json
    ({"mode": "env", "settings": {...}, "results": {run: ENV_RUN_KEYS, with "robots":
    {robot_i: ENV_ROBOT_KEYS}}}) and returns that dict."""
    if action_mode not in ACTION_MODES:
        raise ValueError(f"action_mode must be one of {ACTION_MODES}, got {action_mode!r}")
    out_dir.mkdir(parents=True, exist_ok=True)
    results = {}
    for scenario in ENV_RUNS:
        episode = run_expert_episode(scenario, action_mode, ENV_SEED, ENV_SHORT_TRANSPORT_STEPS if short else None)
        name = scenario.removeprefix("paper_")
        plot_expert_episode(episode, out_dir, name)
        results[name] = expert_episode_metrics(episode)
    report = {
        "mode": "env",
        "settings": {
            "action_mode": action_mode,
            "seed": ENV_SEED,
            "scenarios": list(ENV_RUNS),
            "short": short,
            "short_transport_steps": ENV_SHORT_TRANSPORT_STEPS if short else None,
            "position_error": "hypot(x_E, y_E) of Eq. 26 to the expert's reference, over the transport-phase steps",
            "paper_reported_scale": PAPER_SCALE_TEXT,
            "robot_roles": {f"robot_{i}": plots.role_name(i) for i in range(3)},
        },
        "results": results,
    }
    (out_dir / "env_tracking.json").write_text(json.dumps(report, indent=2))
    return report


def print_env_report(report: dict) -> None:
    """One line per run and robot."""
    for run, r in report["results"].items():
        print(f"{run:8s} {report['settings']['action_mode']:8s} success {r['success']}  time {r['episode_time_s']:.1f} s  "
              f"transport from {r['transport_start_s']} s  replans {r['replans']}")
        for robot, m in r["robots"].items():
            if m["rms_position_error_m"] is None:
                print(f"    {robot} ({m['role']}): no transport phase")
                continue
            print(f"    {robot} ({m['role']:10s}): rms {m['rms_position_error_m']:.2e} m  peak {m['peak_position_error_m']:.2e} m  "
                  f"heading {m['peak_heading_error_rad']:.2e} rad  (paper: about +-{m['paper_scale']:g})")


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=pathlib.Path, required=True, help="output directory")
    parser.add_argument("--short", action="store_true",
                        help=f"plant: runs of {SHORT_DURATION} s instead of {DURATION} s; env: stop "
                             f"{ENV_SHORT_TRANSPORT_STEPS} steps after transport starts")
    parser.add_argument("--env", action="store_true", help="run the scripted expert in the pymunk env instead of the plant")
    parser.add_argument("--action-mode", choices=ACTION_MODES, default=None,
                        help="env action mode (with --env only; default torque)")
    args = parser.parse_args(argv)
    if args.env:
        print_env_report(run_env_mode(args.out, args.action_mode or "torque", args.short))
        return
    if args.action_mode is not None:
        parser.error("--action-mode needs --env (the plant mode always runs both controllers)")
    report = run_plant_mode(args.out, SHORT_DURATION if args.short else DURATION)
    for preset, runs in report["results"].items():
        for run, robots in runs.items():
            row = "  ".join(
                f"{robot}: peak {m['peak_position_error_m']:.2e} m, steady {m['steady_position_error_m']:.2e} m, "
                f"heading {m['peak_heading_error_rad']:.2e} rad"
                for robot, m in robots.items()
            )
            print(f"{preset:6s} {run:15s} {row}")


if __name__ == "__main__":
    main()
