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
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import pathlib
from collections.abc import Callable, Sequence

import numpy as np

from controllers.dynamic import AdaptiveISMC
from controllers.kinematic import kinematic_smc, wrap_angle
from controllers.presets import PRESETS, ControllerPreset
from envs.transport.params import PAPER_ROBOT, RobotParams
from envs.unicycle import Disturbance, UnicyclePlant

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
    """One of the paper's transport runs (Section 5, METHOD.md section 7)."""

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
        v_desired[:, 0], v_desired[:, 1] = kinematic_smc(plant.pose, ref_pose, v_ref, omega_ref, vdot_ref, preset.kinematic)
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


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=pathlib.Path, required=True, help="output directory")
    parser.add_argument("--short", action="store_true", help=f"runs of {SHORT_DURATION} s instead of {DURATION} s")
    args = parser.parse_args(argv)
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
