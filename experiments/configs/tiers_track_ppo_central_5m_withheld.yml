# PPO from scratch on the centralized wrapper for experiments/configs/tiers_track_central_5m_withheld.yaml:
# tiers_track_ppo_central_5m.yml unchanged but for the tracking bonus, which is withheld from
# every robot on a step whose references wait for a lagging robot (TrackingWeights.held_bonus:
# false). At 5M robot-steps two of that run's three seeds kept one robot just far enough behind
# for the references to wait and collected the other robots' bonus to the 4,000-step limit
# (docs/results.md, the track tier); this file removes that reward and changes nothing else.
track:
  base: tiers_track_ppo_central_5m.yml
  tracking: {held_bonus: false}
