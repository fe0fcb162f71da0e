name: hard_suite
description: The expert and the random policy on the 24 hand-written scenarios of
  the hard suite (experiments/scenarios/hard/), one episode each, torque mode.
action_mode: torque
scenarios:
- name: experiments/scenarios/hard/cross_open.yaml
  label: cross_open
  seeds:
  - 0
- name: experiments/scenarios/hard/cross_clutter.yaml
  label: cross_clutter
  seeds:
  - 0
- name: experiments/scenarios/hard/cross_turned.yaml
  label: cross_turned
  seeds:
  - 0
- name: experiments/scenarios/hard/hexagon_clutter.yaml
  label: hexagon_clutter
  seeds:
  - 0
- name: experiments/scenarios/hard/hexagon_wall_end.yaml
  label: hexagon_wall_end
  seeds:
  - 0
- name: experiments/scenarios/hard/bar_lengthwise.yaml
  label: bar_lengthwise
  seeds:
  - 0
- name: experiments/scenarios/hard/bar_broadside.yaml
  label: bar_broadside
  seeds:
  - 0
- name: experiments/scenarios/hard/bar_pillar.yaml
  label: bar_pillar
  seeds:
  - 0
- name: experiments/scenarios/hard/bar_long_diagonal.yaml
  label: bar_long_diagonal
  seeds:
  - 0
- name: experiments/scenarios/hard/small_square.yaml
  label: small_square
  seeds:
  - 0
- name: experiments/scenarios/hard/small_triangle.yaml
  label: small_triangle
  seeds:
  - 0
- name: experiments/scenarios/hard/star5_open.yaml
  label: star5_open
  seeds:
  - 0
- name: experiments/scenarios/hard/star6_clutter.yaml
  label: star6_clutter
  seeds:
  - 0
- name: experiments/scenarios/hard/u_open_forward.yaml
  label: u_open_forward
  seeds:
  - 0
- name: experiments/scenarios/hard/u_open_back.yaml
  label: u_open_back
  seeds:
  - 0
- name: experiments/scenarios/hard/l_shape.yaml
  label: l_shape
  seeds:
  - 0
- name: experiments/scenarios/hard/t_shape.yaml
  label: t_shape
  seeds:
  - 0
- name: experiments/scenarios/hard/backwards.yaml
  label: backwards
  seeds:
  - 0
- name: experiments/scenarios/hard/around_wall.yaml
  label: around_wall
  seeds:
  - 0
- name: experiments/scenarios/hard/clutter_4.yaml
  label: clutter_4
  seeds:
  - 0
- name: experiments/scenarios/hard/clutter_5.yaml
  label: clutter_5
  seeds:
  - 0
- name: experiments/scenarios/hard/narrow_gap.yaml
  label: narrow_gap
  seeds:
  - 0
- name: experiments/scenarios/hard/goal_near_wall.yaml
  label: goal_near_wall
  seeds:
  - 0
- name: experiments/scenarios/hard/goal_in_corner.yaml
  label: goal_in_corner
  seeds:
  - 0
tasks:
- transport
policies:
- name: expert
  label: expert
  wrapper: central
  timesteps: null
  hyperparams: null
  tasks: []
- name: random
  label: random
  wrapper: central
  timesteps: null
  hyperparams: null
  tasks: []
training_seeds:
- 0
evaluation:
  episodes: 1
  seed: 0
