"""The committed best model of each task tier (docs/results/tiers/<tier>/<policy>/) loads through
the evaluation command and replays its committed episodes, and the committed tiers runs are
complete (a row per tier and policy): docs/results/tiers/ (push, push_turn, approach and the
full task) and docs/results/tiers_track/ (the track tier: the track task on random scenarios)."""

from __future__ import annotations

import csv
import json
import pathlib

import pytest

from experiments import evaluate

RESULTS = pathlib.Path(__file__).resolve().parents[1] / "docs" / "results"
TIERS = RESULTS / "tiers"
PICKED = json.loads((TIERS / "models.json").read_text())


def tier_rows() -> list[tuple[str, dict]]:
    """(tier, summary row) of both runs; a track-task row is the track tier's."""
    rows = json.loads((TIERS / "summary.json").read_text()) + json.loads((RESULTS / "tiers_track" / "summary.json").read_text())
    return [("track" if row["task"] == "track" else row["scenario"], row) for row in rows]


def test_every_tier_has_one_committed_model_with_its_config():
    summary = tier_rows()
    tiers = {tier for tier, _ in summary}
    assert tiers == {"push", "push_turn", "approach", "random", "track"} == set(PICKED)
    for tier, entry in PICKED.items():
        folders = [p for p in (TIERS / tier).iterdir() if p.is_dir()]
        assert [p.name for p in folders] == [entry["algo"]]  # exactly one policy folder, named as --policy takes it
        assert {"final_model.zip", "config.yml", "training.json"} <= {p.name for p in folders[0].iterdir()}
        # the model is the best learned row's: no learned row of the tier has a higher success rate
        learned = [row for name, row in summary if name == tier and row["training_steps"] is not None]
        best = max(row["success_rate"] for row in learned)
        assert [row for row in learned if row["policy"] == entry["policy"]][0]["success_rate"] == best


@pytest.mark.slow
@pytest.mark.parametrize("tier", sorted(PICKED))
def test_the_committed_model_replays_its_committed_episodes(tier):
    entry = PICKED[tier]
    folder = TIERS / tier / entry["algo"]
    with open(RESULTS / entry.get("run", "tiers") / "episodes.csv", newline="") as handle:
        committed = [row for row in csv.DictReader(handle) if row["unit"] == entry["unit"]]
    committed.sort(key=lambda row: int(row["seed"]))
    episodes = 2
    result = evaluate.evaluate(entry["algo"], entry.get("scenario", tier), episodes, int(committed[0]["seed"]),
                               action_mode=None, model=folder / "final_model.zip", progress=False)
    for got, want in zip(result["per_episode"], committed[:episodes]):
        assert got["success"] == (want["success"] == "True") and got["steps"] == int(want["steps"])
        assert got["final_goal_distance_m"] == pytest.approx(float(want["final_goal_distance_m"]), abs=1e-9)
