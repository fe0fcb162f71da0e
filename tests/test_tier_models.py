"""The committed best model of each task tier (docs/results/tiers/<tier>/<policy>/) loads through
the evaluation command and replays its committed episodes, and the committed tiers runs are
complete (a row per tier and policy): docs/results/tiers/ (push, push_turn, approach and the
full task; run again whole on 2026-12-25), docs/results/tiers_push_bc/ (the push tier's BC and
BC -> PPO rows re-trained on the current expert on 2026-12-22; the re-run gives them again, to
the last bit), docs/results/tiers_push_4m/ (PPO on push at 4M steps),
docs/results/tiers_turn_approach_2m/ (PPO on push_turn and approach at 2M steps, beside the
tiers run's 500k rows), tiers_push_turn_4m/ (PPO on push_turn at 4M), tiers_push_turn_bc/ (the
push tier's BC and BC -> PPO units on push_turn), tiers_push_turn_bc_lr/ and
tiers_push_turn_bc_std/ (that BC -> PPO at PPO's learning rate and clip range, and at its
initial log std), tiers_push_turn_bc_std_4m/ (the last at 4M) and the
track tier's runs (the track task on random scenarios): docs/results/tiers_track/,
tiers_track_sac/, tiers_track_sac_shared/, tiers_track_central/, tiers_track_5m/,
tiers_track_central_5m/, tiers_track_central_5m_withheld/, tiers_track_bc_ppo_5m/ and
tiers_track_sac_shared_5m/; the
randomized track run at 5M robot-steps, tiers_track_dr_5m/, against tiers_track_dr/; and the
track tier in torque mode, tiers_track_torque/ (another action mode: its rows stay out of the
tier's table, and the tier's committed model is velocity mode's) with what its clone reads,
tiers_track_torque_ablation/, and its runs at 5M robot-steps, tiers_track_torque_5m/ and
tiers_track_torque_bc_ppo_5m/."""

from __future__ import annotations

import csv
import json
import pathlib
import re

import pytest
import yaml

from baselines.train import load_hyperparams
from envs.transport.families import DEFAULT_MAX_CYCLES
from experiments import evaluate
from experiments.machine import cpu_name, features_text

RESULTS = pathlib.Path(__file__).resolve().parents[1] / "docs" / "results"
TIERS = RESULTS / "tiers"
PICKED = json.loads((TIERS / "models.json").read_text())


def _summary(run: str) -> list[dict]:
    return json.loads((RESULTS / run / "summary.json").read_text())


TRACK_RUNS = ("tiers_track", "tiers_track_sac", "tiers_track_sac_shared", "tiers_track_central", "tiers_track_5m",
              "tiers_track_central_5m", "tiers_track_central_5m_withheld", "tiers_track_bc_ppo_5m",
              "tiers_track_sac_shared_5m")
"""The nominal track tier's runs: the main one, and SAC on the centralized and the shared
wrappers, PPO on the centralized wrapper, PPO on the shared and the centralized wrappers at 5M
robot-steps of simulated time (the centralized one also with the bonus withheld while the
references wait), BC -> PPO and SAC on the shared wrapper at 5M robot-steps, each run on its own
with the SMC anchor."""


EXTRA_RUNS = ("tiers_push_4m", "tiers_turn_approach_2m", "tiers_push_turn_4m", "tiers_push_turn_bc",
              "tiers_push_turn_bc_lr", "tiers_push_turn_bc_std", "tiers_push_turn_bc_std_4m")
"""The runs of their own beside the tiers run on push, push_turn and approach."""


def tier_rows() -> list[tuple[str, dict]]:
    """(tier, summary row) of the committed runs; a track-task row is the track tier's (the
    learned rows of every run of TRACK_RUNS). The learned rows of tiers_push_bc replace the
    tiers run's rows of the same tier and policy; those of EXTRA_RUNS come beside them:
    tiers_push_4m, tiers_turn_approach_2m and tiers_push_turn_4m (other budgets),
    tiers_push_turn_bc (policies the tiers run trains on push only), tiers_push_turn_bc_lr and
    tiers_push_turn_bc_std (other settings), tiers_push_turn_bc_std_4m (the last at 4M)."""
    redone = [row for row in _summary("tiers_push_bc") if row["training_steps"] is not None]
    replaced = {(row["scenario"], row["policy"]) for row in redone}
    kept = [row for row in _summary("tiers") if (row["scenario"], row["policy"]) not in replaced]
    extra = [row for run in EXTRA_RUNS + TRACK_RUNS[1:]
             for row in _summary(run)
             if row["training_steps"] is not None]
    rows = kept + redone + _summary("tiers_track") + extra
    return [("track" if row["task"] == "track" else row["scenario"], row) for row in rows]


def _cpu(run: str) -> tuple[str, str | None]:
    """The CPU the run's REPORT.md was written on: its machine line's name and its CPU-features
    line (None in the reports written before experiments.machine recorded them)."""
    text = (RESULTS / run / "REPORT.md").read_text()
    (name,) = re.findall(r"^\* Machine: (.*), \d+ CPUs, ", text, flags=re.M)
    features = re.findall(r"^\* CPU features: (.*) \(experiments/machine\.py\)$", text, flags=re.M)
    return name, (features[0] if features else None)


def _same_cpu(one: tuple[str, str | None], other: tuple[str, str | None]) -> bool:
    """Whether two machines are the same kind of CPU (experiments.machine): the same name, and
    the same features where both recorded them. Only then are episodes the same to the last bit."""
    return one[0] == other[0] and (None in (one[1], other[1]) or one[1] == other[1])


def _written_here(run: str) -> bool:
    """Whether the run was written on this kind of CPU (``_same_cpu``)."""
    return _same_cpu(_cpu(run), (cpu_name(), features_text()))


def _episodes(run: str, unit: str) -> list[dict]:
    """The committed episodes of one unit of a run, by reset seed."""
    with open(RESULTS / run / "episodes.csv", newline="") as handle:
        rows = [row for row in csv.DictReader(handle) if row["unit"] == unit]
    return sorted(rows, key=lambda row: int(row["seed"]))


def _training(run: str, unit: str) -> dict:
    """A committed run's training record of one unit (its training.json)."""
    return json.loads((RESULTS / run / "training" / f"{unit}.json").read_text())


def _clone_figures(bc: dict) -> dict:
    """A training record's clone figures (its ``bc`` entry) without the wall times (``*_s``):
    what is the same to the last bit when the same demonstrations are cloned on the same CPU."""
    return {k: v for k, v in bc.items() if not k.endswith("_s")}


def assert_anchors_reproduce(run: str, base: str, anchors: tuple[str, ...], episodes: int) -> None:
    """The deterministic anchors of ``run`` are ``base``'s, run again: on every scenario of
    ``run``, every episode agrees in its success. When both runs were written on the same kind
    of CPU it agrees to the last bit (its steps, collisions and final goal distance); across
    kinds (the Intel Xeon and the AMD EPYC VMs: docs/results.md#determinism-across-cpus) the
    last-bit differences can move the step at which the object comes within the goal tolerance,
    and a contact by a step, so there the steps agree to within ``CROSS_CPU_STEPS`` and the
    collisions to within ``CROSS_CPU_COLLISIONS``."""
    def key(row: dict) -> tuple[str, str, str]:
        return row["scenario"], row["task"], row["policy"]

    again_rows = {key(row): row for row in _summary(run) if row["policy"] in anchors}
    before_rows = {key(row): row for row in _summary(base)}
    assert {policy for _, _, policy in again_rows} == set(anchors)
    for row_key, row in again_rows.items():
        (unit,) = row["units"]
        again, before = _episodes(run, unit), _episodes(base, unit)
        assert len(again) == len(before) == episodes
        assert_same_episodes(again, before, _same_cpu(_cpu(base), _cpu(run)), (run, unit))
        assert row["success_rate"] == before_rows[row_key]["success_rate"]


def assert_same_episodes(again: list[dict], before: list[dict], same_cpu: bool, where: tuple) -> None:
    """Two runs' episodes of one deterministic policy, seed by seed (assert_anchors_reproduce)."""
    for a, b in zip(again, before, strict=True):
        at = (*where, a["seed"])
        assert (a["seed"], a["success"]) == (b["seed"], b["success"]), at
        if same_cpu:
            exact = ("steps", "collisions", "final_goal_distance_m")
            assert [a[k] for k in exact] == [b[k] for k in exact], at
        else:
            assert abs(int(a["steps"]) - int(b["steps"])) <= CROSS_CPU_STEPS * int(b["steps"]), at
            assert abs(int(a["collisions"]) - int(b["collisions"])) <= CROSS_CPU_COLLISIONS, at


CROSS_CPU_STEPS = 0.01
"""Relative difference allowed between the step counts of one deterministic episode run on two
kinds of CPU. Seen: none on the push anchors' 200 episodes; on the SMC's 20 track-tier episodes,
1118 against 1119 and 1229 against 1225 steps (0.33 %); on the push_turn and approach anchors'
400, 4 apart by 1-5 steps (0.98 %: the expert's approach episode 17, 510 against 515)."""

CROSS_CPU_COLLISIONS = 1
"""Difference allowed between the collision counts of one deterministic episode run on two
kinds of CPU. Seen: one of the push_turn and approach anchors' 400 episodes (full forward on
approach scenario 4, which drives into the walls: 4 against 3), none elsewhere."""


def test_the_push_rerun_s_imitation_rows_are_the_tiers_run_s_and_its_anchors_reproduce():
    """tiers_push_bc re-ran the push tier's BC and BC -> PPO units of the tiers run (the same
    units: names, budgets, seeds) on the current expert (2026-12-22, an AMD EPYC). The tiers run
    was run again whole on 2026-12-25 (the same kind of CPU), and its BC and BC -> PPO rows are
    tiers_push_bc's in every figure but the wall time, episode by episode to the last bit: the
    same demonstrations, clones and fine-tuning. Its expert and full-forward rows are the tiers
    run's push rows, to the last bit too."""
    redone = {row["policy"]: row for row in _summary("tiers_push_bc")}
    assert set(redone) == {"expert", "forward", "bc", "bc_ppo"}
    tiers = {row["policy"]: row for row in _summary("tiers") if row["scenario"] == "push"}
    assert _same_cpu(_cpu("tiers_push_bc"), _cpu("tiers"))
    for label in ("bc", "bc_ppo"):
        figures = lambda row: {k: v for k, v in row.items() if k != "training_wall_s"}
        assert figures(redone[label]) == figures(tiers[label]) and redone[label]["seeds"] == [0, 1, 2]
        for unit in tiers[label]["units"]:
            assert _episodes("tiers_push_bc", unit) == _episodes("tiers", unit), unit
            before, again = _training("tiers_push_bc", unit), _training("tiers", unit)
            assert again["timesteps"] == before["timesteps"], unit
            if label == "bc":
                assert _clone_figures(again["bc"]) == _clone_figures(before["bc"]), unit
    assert_anchors_reproduce("tiers_push_bc", "tiers", ("expert", "forward"), 100)


def test_the_2m_push_turn_and_approach_run_trains_the_tiers_run_s_units_and_its_anchors_reproduce():
    """tiers_turn_approach_2m trained the tiers run's push_turn and approach PPO units (the same
    unit names and seeds) at 2M steps instead of 500k, and its expert and full-forward rows are
    the tiers run's, run again (both on an AMD EPYC since the tiers run's re-run of 2026-12-25:
    to the last bit)."""
    rows = _summary("tiers_turn_approach_2m")
    assert {(row["scenario"], row["policy"]) for row in rows} == {
        (tier, policy) for tier in ("push_turn", "approach") for policy in ("expert", "forward", "ppo")}
    old = {(row["scenario"], row["policy"]): row for row in _summary("tiers")}
    for row in rows:
        if row["policy"] == "ppo":
            before = old[(row["scenario"], "ppo")]
            assert row["units"] == before["units"] and row["seeds"] == before["seeds"] == [0, 1, 2]
            assert row["training_steps"] >= 2_000_000 and before["training_steps"] < 600_000
    assert_anchors_reproduce("tiers_turn_approach_2m", "tiers", ("expert", "forward"), 100)


@pytest.mark.parametrize("run, tier, label, base", [
    ("tiers_push_4m", "push", "ppo", "tiers"),
    ("tiers_push_turn_4m", "push_turn", "ppo", "tiers_turn_approach_2m"),
    ("tiers_push_turn_bc_std_4m", "push_turn", "bc_ppo_std", "tiers_push_turn_bc_std"),
])
def test_a_4m_run_trains_the_2m_units_twice_as_long_and_its_anchors_reproduce(run, tier, label, base):
    """tiers_push_4m, tiers_push_turn_4m and tiers_push_turn_bc_std_4m trained the ``label`` units
    of ``tier`` that ``base`` trained at 2M steps (the same unit names, seeds and hyperparameters
    file; on push_turn the PPO units are the tiers run's too, at 500k) at 4M, a BC -> PPO from
    the same demonstrations and clones (to the last bit), and their expert and full-forward rows
    are the tiers run's, run again (all on an AMD EPYC: to the last bit)."""
    configs = [yaml.safe_load((RESULTS / name / "config.yml").read_text()) for name in (run, base)]
    files = [[p["hyperparams"] for p in c["policies"] if p["label"] == label] for c in configs]
    assert files[0] == files[1] and len(files[0]) == 1 and files[0][0].startswith("experiments/configs/")
    rows = {row["policy"]: row for row in _summary(run)}
    assert set(rows) == {"expert", "forward", label}
    assert {(row["scenario"], row["task"]) for row in rows.values()} == {(tier, "transport")}
    (before,) = [row for row in _summary(base) if row["policy"] == label and row["scenario"] == tier]
    assert rows[label]["units"] == before["units"] and rows[label]["seeds"] == before["seeds"] == [0, 1, 2]
    assert rows[label]["training_steps"] >= 4_000_000 and before["training_steps"] == 2_007_040
    same = ("algo", "wrapper", "scenario", "action_mode", "seed")
    for unit in before["units"]:
        again, first = _training(run, unit), _training(base, unit)
        assert {k: again[k] for k in same} == {k: first[k] for k in same}, unit
        assert ("bc" in again) == ("bc" in first) == (label == "bc_ppo_std"), unit
        if "bc" in first:
            assert _clone_figures(again["bc"]) == _clone_figures(first["bc"]), unit
    assert_anchors_reproduce(run, "tiers", ("expert", "forward"), 100)


def test_the_push_turn_imitation_run_trains_the_push_tier_s_units_on_push_turn_and_its_anchors_reproduce():
    """tiers_push_turn_bc trained the push tier's BC and BC -> PPO units (the same budgets and
    seeds, tiers_push_bc's) on push_turn. Its expert and full-forward rows are the tiers run's
    push_turn rows run again and tiers_turn_approach_2m's (all three on an AMD EPYC: to the last
    bit)."""
    rows = {row["policy"]: row for row in _summary("tiers_push_turn_bc")}
    assert set(rows) == {"expert", "forward", "bc", "bc_ppo"}
    assert {(row["scenario"], row["task"]) for row in rows.values()} == {("push_turn", "transport")}
    push = {row["policy"]: row for row in _summary("tiers_push_bc")}
    for label in ("bc", "bc_ppo"):
        assert rows[label]["units"] == [unit.replace("-push-", "-push_turn-") for unit in push[label]["units"]]
        assert rows[label]["seeds"] == push[label]["seeds"] == [0, 1, 2]
    assert rows["bc_ppo"]["training_steps"] == push["bc_ppo"]["training_steps"] == 2_007_040
    for unit in rows["bc"]["units"]:
        clone = _training("tiers_push_turn_bc", unit)
        assert clone["scenario"] == "push_turn" and clone["bc"]["demo_steps"] >= 60_000
    for base in ("tiers", "tiers_turn_approach_2m"):
        assert_anchors_reproduce("tiers_push_turn_bc", base, ("expert", "forward"), 100)


def _flat(mapping: dict, prefix: str = "") -> dict:
    """A nested mapping's leaves by dotted key (``model.policy_kwargs.log_std_init``)."""
    out = {}
    for key, value in mapping.items():
        if isinstance(value, dict):
            out.update(_flat(value, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = value
    return out


@pytest.mark.parametrize("run, label, hyperparams, changed", [
    ("tiers_push_turn_bc_lr", "bc_ppo_lr", "tiers_bc_ppo_lr.yml",
     {"model.learning_rate": (1e-4, 3e-4), "model.clip_range": (0.1, 0.2)}),
    ("tiers_push_turn_bc_std", "bc_ppo_std", "tiers_bc_ppo_std.yml",
     {"model.policy_kwargs.log_std_init": (-1.5, -0.5)}),
])
def test_a_push_turn_bc_ppo_variant_changes_only_its_settings_and_keeps_the_clone(run, label, hyperparams, changed):
    """tiers_push_turn_bc_lr (PPO from scratch's learning rate and clip range) and
    tiers_push_turn_bc_std (its initial log std) trained tiers_push_turn_bc's BC -> PPO units
    (the same seeds, demonstrations and clone, labelled ``label``) with hyperparameters that
    differ from the recipe, tiers_bc_ppo.yml, in ``changed`` alone. BC fits the action mean, so
    the clones are that run's to the last bit, and the expert and full-forward rows are the
    tiers run's (all on an AMD EPYC: to the last bit)."""
    rows = {row["policy"]: row for row in _summary(run)}
    assert set(rows) == {"expert", "forward", label}
    before = {row["policy"]: row for row in _summary("tiers_push_turn_bc")}["bc_ppo"]
    assert rows[label]["units"] == [unit.replace("bc_ppo-", f"{label}-") for unit in before["units"]]
    assert rows[label]["training_steps"] == before["training_steps"] == 2_007_040
    configs = RESULTS.parents[1] / "experiments" / "configs"
    variant, recipe = (_flat(load_hyperparams("bc_ppo", "transport", "central", configs / name))
                       for name in (hyperparams, "tiers_bc_ppo.yml"))
    assert set(variant) == set(recipe)
    assert {key: (recipe[key], variant[key]) for key in variant if variant[key] != recipe[key]} == changed
    for unit in before["units"]:
        again = _training(run, unit.replace("bc_ppo-", f"{label}-"))
        first = _training("tiers_push_turn_bc", unit)
        assert _clone_figures(again["bc"]) == _clone_figures(first["bc"]) and again["bc"]["demo_steps"] >= 60_000, unit
    assert_anchors_reproduce(run, "tiers", ("expert", "forward"), 100)


def test_the_separate_track_runs_share_the_track_tier_s_scenarios_and_smc_anchor():
    """The SAC (centralized and shared), centralized-PPO and 5M-robot-step track runs (PPO
    shared and centralized, BC -> PPO) evaluate on the track tier's 20 scenarios, and their SMC
    rows are the track tier's, episode by episode."""
    for run in TRACK_RUNS[1:]:
        rows = _summary(run)
        assert {(row["scenario"], row["task"]) for row in rows} == {("random", "track")}
        assert [row["policy"] for row in rows if row["training_steps"] is None] == ["expert"]
        assert_anchors_reproduce(run, "tiers_track", ("expert",), 20)


def test_the_withheld_bonus_run_trains_the_central_5m_run_s_units_with_that_option_alone():
    """tiers_track_central_5m_withheld trained tiers_track_central_5m's PPO units (the same unit
    names, seeds and game steps) with the hyperparameters that differ from that run's by
    ``held_bonus: false`` alone (the shipped-config test checks the files), and its SMC row is
    that run's (an AMD EPYC, as this run: to the last bit there)."""
    config = yaml.safe_load((RESULTS / "tiers_track_central_5m_withheld" / "config.yml").read_text())
    (ppo,) = [p for p in config["policies"] if p["label"] == "ppo"]
    assert ppo["hyperparams"] == "experiments/configs/tiers_track_ppo_central_5m_withheld.yml"
    rows = {row["policy"]: row for row in _summary("tiers_track_central_5m_withheld")}
    before = {row["policy"]: row for row in _summary("tiers_track_central_5m")}
    assert set(rows) == set(before) == {"expert", "ppo"}
    assert rows["ppo"]["units"] == before["ppo"]["units"] and rows["ppo"]["seeds"] == [0, 1, 2]
    assert rows["ppo"]["training_steps"] == before["ppo"]["training_steps"] == 1_667_072
    assert_anchors_reproduce("tiers_track_central_5m_withheld", "tiers_track_central_5m", ("expert",), 20)


def test_the_5m_sac_run_trains_the_shared_sac_run_s_units_longer_in_resumed_sessions():
    """tiers_track_sac_shared_5m trained tiers_track_sac_shared's SAC units (the same unit names
    and seeds) at 5M robot-steps instead of 1.5M with tiers_track_sac_shared_5m.yml (the shipped-
    config test checks that it differs by its checkpoints alone), stopped and resumed twice:
    each seed's training.json ends its sessions at its timesteps, each starting where the one
    before ended, and its wall time spans the stopped sessions too. Its checkpoints came before
    they recorded their sessions (baselines.train), so the list starts at the checkpoint its
    last session resumed from. Its SMC row is tiers_track_sac_shared's (both written on an AMD
    EPYC: to the last bit)."""
    config = yaml.safe_load((RESULTS / "tiers_track_sac_shared_5m" / "config.yml").read_text())
    (sac,) = [p for p in config["policies"] if p["label"] == "sac_shared"]
    assert sac["hyperparams"] == "experiments/configs/tiers_track_sac_shared_5m.yml" and sac["timesteps"] == 5_000_000
    rows = {row["policy"]: row for row in _summary("tiers_track_sac_shared_5m")}
    before = {row["policy"]: row for row in _summary("tiers_track_sac_shared")}
    assert set(rows) == set(before) == {"expert", "sac_shared"}
    assert rows["sac_shared"]["units"] == before["sac_shared"]["units"] and rows["sac_shared"]["seeds"] == [0, 1, 2]
    assert rows["sac_shared"]["training_steps"] >= 5_000_000 and before["sac_shared"]["training_steps"] == 1_500_000
    for unit in rows["sac_shared"]["units"]:
        trained = _training("tiers_track_sac_shared_5m", unit)
        sessions = trained["sessions"]
        assert trained["resumed"] and 0 < sessions[0]["start_timesteps"] < 5_000_000
        assert all(a["end_timesteps"] == b["start_timesteps"] for a, b in zip(sessions, sessions[1:])), unit
        assert sessions[-1]["end_timesteps"] == trained["timesteps"] >= 5_000_000
        assert trained["wall_time_s"] > sum(s["learn_s"] for s in sessions) + 3600  # the earlier sessions' hours
    assert_anchors_reproduce("tiers_track_sac_shared_5m", "tiers_track_sac_shared", ("expert",), 20)


def test_the_randomized_5m_track_run_fine_tunes_the_randomized_tier_s_units_and_its_anchor_reproduces():
    """tiers_track_dr_5m trained tiers_track_dr's BC -> PPO units (the same unit names and seeds)
    at 5M robot-steps instead of 1.5M, and its SMC row is tiers_track_dr's, run again on the
    same randomized scenarios (tiers_track_dr on an Intel Xeon, this run on an AMD EPYC)."""
    rows = {row["policy"]: row for row in _summary("tiers_track_dr_5m")}
    assert set(rows) == {"expert", "bc_ppo_shared"}
    assert {(row["scenario"], row["task"]) for row in rows.values()} == {("random", "track")}
    (before,) = [row for row in _summary("tiers_track_dr") if row["policy"] == "bc_ppo_shared"]
    after = rows["bc_ppo_shared"]
    assert after["units"] == before["units"] and after["seeds"] == before["seeds"] == [0, 1, 2]
    assert after["training_steps"] >= 5_000_000 and before["training_steps"] < 1_600_000
    assert_anchors_reproduce("tiers_track_dr_5m", "tiers_track_dr", ("expert",), 20)


def test_the_torque_track_run_trains_the_track_tier_s_units_and_its_smc_is_the_expert_in_torque_mode():
    """tiers_track_torque trained the track tier's bc_shared, bc_ppo_shared and ppo_shared units
    (the same unit names, seeds and RL budgets) in torque mode, each network reading its
    robot's own velocity as well. Its SMC row, the kinematic SMC and the adaptive ISMC on the
    planner's references, is the expert in torque mode: the tiers run's expert on its first 20
    random scenarios, run again (to the last bit where both were written on one kind of CPU)."""
    config = yaml.safe_load((RESULTS / "tiers_track_torque" / "config.yml").read_text())
    assert config["action_mode"] == "torque" and config["tasks"] == ["track"]
    rows = {row["policy"]: row for row in _summary("tiers_track_torque")}
    assert set(rows) == {"expert", "zero", "bc_shared", "bc_ppo_shared", "ppo_shared"}
    assert {(row["scenario"], row["task"]) for row in rows.values()} == {("random", "track")}
    velocity = {row["policy"]: row for row in _summary("tiers_track")}
    for label in ("bc_shared", "bc_ppo_shared", "ppo_shared"):
        assert rows[label]["units"] == velocity[label]["units"] and rows[label]["seeds"] == [0, 1, 2]
    for label in ("bc_ppo_shared", "ppo_shared"):
        assert rows[label]["training_steps"] == velocity[label]["training_steps"]
    (expert,) = [row for row in _summary("tiers") if (row["scenario"], row["policy"]) == ("random", "expert")]
    again, before = _episodes("tiers_track_torque", rows["expert"]["units"][0]), _episodes("tiers", expert["units"][0])
    assert [int(row["seed"]) for row in again] == list(range(20))
    assert_same_episodes(again, before[:20], _same_cpu(_cpu("tiers"), _cpu("tiers_track_torque")), ("tiers_track_torque",))


def test_the_torque_ablation_clones_the_torque_run_s_demonstrations_and_its_own_velocity_clone_is_that_run_s():
    """tiers_track_torque_ablation clones each seed's demonstrations twice: bc_shared (the six
    reference fields and the own velocity) is tiers_track_torque's unit of that name, so its
    episodes and its SMC row's are that run's first five (to the last bit on one kind of CPU);
    bc_shared_reference (the six fields alone) clones the very same demonstration steps."""
    rows = {row["policy"]: row for row in _summary("tiers_track_torque_ablation")}
    assert set(rows) == {"expert", "bc_shared", "bc_shared_reference"}
    torque = {row["policy"]: row for row in _summary("tiers_track_torque")}
    assert rows["bc_shared"]["units"] == torque["bc_shared"]["units"]
    for seed in (0, 1, 2):
        demos = [_training("tiers_track_torque_ablation", f"{label}-track-random-s{seed}")["bc"]["demo_steps"]
                 for label in ("bc_shared", "bc_shared_reference")]
        assert demos[0] == demos[1], seed
    same_cpu = _same_cpu(_cpu("tiers_track_torque"), _cpu("tiers_track_torque_ablation"))
    for unit in rows["bc_shared"]["units"] + rows["expert"]["units"]:
        again, before = _episodes("tiers_track_torque_ablation", unit), _episodes("tiers_track_torque", unit)
        assert [int(row["seed"]) for row in again] == list(range(5))
        assert_same_episodes(again, before[:5], same_cpu, ("tiers_track_torque_ablation", unit))


@pytest.mark.parametrize("run,label", [("tiers_track_torque_5m", "ppo_shared"),
                                       ("tiers_track_torque_bc_ppo_5m", "bc_ppo_shared")])
def test_a_torque_5m_run_trains_the_torque_run_s_units_longer_and_its_smc_row_is_that_run_s(run, label):
    """tiers_track_torque_5m and tiers_track_torque_bc_ppo_5m: tiers_track_torque's ppo_shared
    and bc_ppo_shared units (the same seeds, torque mode, the same network inputs) trained for
    5M robot-steps of RL. On one kind of CPU a BC -> PPO unit clones the very demonstrations
    that run's did (seed by seed: the same steps and the same clone's validation losses), and
    the SMC row is that run's, run again on its 20 scenarios (assert_anchors_reproduce)."""
    config = yaml.safe_load((RESULTS / run / "config.yml").read_text())
    assert config["action_mode"] == "torque" and config["tasks"] == ["track"]
    rows = {row["policy"]: row for row in _summary(run)}
    assert set(rows) == {"expert", label}
    torque = {row["policy"]: row for row in _summary("tiers_track_torque")}
    assert rows[label]["units"] == torque[label]["units"] and rows[label]["seeds"] == [0, 1, 2]
    assert rows[label]["training_steps"] == 5_001_216 > torque[label]["training_steps"]
    same_cpu = _same_cpu(_cpu("tiers_track_torque"), _cpu(run))
    for unit in rows[label]["units"]:
        trained, before = _training(run, unit), _training("tiers_track_torque", unit)
        assert (trained["action_mode"], trained["task"], trained["wrapper"], trained["timesteps"]) == (
            "torque", "track", "shared", 5_001_216)
        assert ("bc" in trained) == ("bc" in before) == (label == "bc_ppo_shared"), unit
        if "bc" in before and same_cpu:  # the same demonstrations and clone: every figure but the wall times
            assert _clone_figures(trained["bc"]) == _clone_figures(before["bc"]), unit
            assert "demo_steps" in _clone_figures(before["bc"]), unit
    assert_anchors_reproduce(run, "tiers_track_torque", ("expert",), 20)


def test_every_tier_has_one_committed_model_with_its_config():
    summary = tier_rows()
    tiers = {tier for tier, _ in summary}
    assert tiers == {"push", "push_turn", "approach", "random", "track"} == set(PICKED)
    for tier, entry in PICKED.items():
        folders = [p for p in (TIERS / tier).iterdir() if p.is_dir()]
        assert [p.name for p in folders] == [entry["algo"]]  # exactly one policy folder, named as --policy takes it
        assert {"final_model.zip", "config.yml", "training.json"} <= {p.name for p in folders[0].iterdir()}
        # the model is the best learned row's: no learned row of the tier has a higher success rate
        # (its row found by run and unit: two track runs both have a ppo_shared row)
        learned = [row for name, row in summary if name == tier and row["training_steps"] is not None]
        best = max(row["success_rate"] for row in learned)
        (picked,) = [row for row in _summary(entry.get("run", "tiers")) if entry["unit"] in row["units"]]
        assert picked["policy"] == entry["policy"] and picked["success_rate"] == best


@pytest.mark.slow
@pytest.mark.parametrize("tier", sorted(PICKED))
def test_the_committed_model_replays_its_committed_episodes(tier):
    """Its first two episodes through the evaluation command. On the kind of CPU that wrote the
    run (_written_here): the same success, steps and final goal distance. On another kind the
    episodes can part (last-bit differences that a learned policy's closed loop amplifies: on an
    AMD EPYC the approach model committed before 2026-12-25 failed an episode it solved on the
    Intel Xeon that wrote it, docs/results.md#determinism-across-cpus), so there it checks only
    that the model loads and plays both episodes to an end within the tier's step limit."""
    entry = PICKED[tier]
    run, scenario = entry.get("run", "tiers"), entry.get("scenario", tier)
    folder = TIERS / tier / entry["algo"]
    committed = _episodes(run, entry["unit"])
    episodes = 2
    result = evaluate.evaluate(entry["algo"], scenario, episodes, int(committed[0]["seed"]),
                               action_mode=None, model=folder / "final_model.zip", progress=False)
    assert [got["seed"] for got in result["per_episode"]] == [int(want["seed"]) for want in committed[:episodes]]
    if not _written_here(run):
        limit = DEFAULT_MAX_CYCLES[scenario]
        assert all(1 <= got["steps"] <= limit and isinstance(got["success"], bool) for got in result["per_episode"])
        return
    for got, want in zip(result["per_episode"], committed[:episodes]):
        assert got["success"] == (want["success"] == "True") and got["steps"] == int(want["steps"])
        assert got["final_goal_distance_m"] == pytest.approx(float(want["final_goal_distance_m"]), abs=1e-9)
