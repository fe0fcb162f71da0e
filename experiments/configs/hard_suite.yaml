# hard_suite: the expert (and the random policy, the floor) on the 24 hand-written scenarios of
# experiments/scenarios/hard/ (issue 15's hard suite: crosses, slender bars, small objects,
# stars, notched shapes, travelling backwards and round walls, clutter of 3-5 obstacles, a
# narrow gap, goals near walls and corners), one episode each, torque mode.
#
#   python -m experiments.run experiments/configs/hard_suite.yaml --out docs/results/hard_suite --jobs 2
name: hard_suite
description: >-
  The expert and the random policy on the 24 hand-written scenarios of the hard suite
  (experiments/scenarios/hard/), one episode each, torque mode.
action_mode: torque
scenarios:
  - ../scenarios/hard/cross_open.yaml
  - ../scenarios/hard/cross_clutter.yaml
  - ../scenarios/hard/cross_turned.yaml
  - ../scenarios/hard/hexagon_clutter.yaml
  - ../scenarios/hard/hexagon_wall_end.yaml
  - ../scenarios/hard/bar_lengthwise.yaml
  - ../scenarios/hard/bar_broadside.yaml
  - ../scenarios/hard/bar_pillar.yaml
  - ../scenarios/hard/bar_long_diagonal.yaml
  - ../scenarios/hard/small_square.yaml
  - ../scenarios/hard/small_triangle.yaml
  - ../scenarios/hard/star5_open.yaml
  - ../scenarios/hard/star6_clutter.yaml
  - ../scenarios/hard/u_open_forward.yaml
  - ../scenarios/hard/u_open_back.yaml
  - ../scenarios/hard/l_shape.yaml
  - ../scenarios/hard/t_shape.yaml
  - ../scenarios/hard/backwards.yaml
  - ../scenarios/hard/around_wall.yaml
  - ../scenarios/hard/clutter_4.yaml
  - ../scenarios/hard/clutter_5.yaml
  - ../scenarios/hard/narrow_gap.yaml
  - ../scenarios/hard/goal_near_wall.yaml
  - ../scenarios/hard/goal_in_corner.yaml
tasks: [transport]
policies:
  - expert
  - random
evaluation: {episodes: 1, seed: 0}
