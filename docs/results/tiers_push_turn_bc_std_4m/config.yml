name: tiers_push_turn_bc_std_4m
description: BC -> PPO on push_turn with PPO from scratch's initial exploration at
  4M PPO steps per seed (three seeds), on tiers.yaml's 100 held-out push_turn scenarios,
  with the expert and full-forward anchors.
action_mode: torque
scenarios:
- name: push_turn
  label: push_turn
  seeds:
  - 0
  - 1
  - 2
  - 3
  - 4
  - 5
  - 6
  - 7
  - 8
  - 9
  - 10
  - 11
  - 12
  - 13
  - 14
  - 15
  - 16
  - 17
  - 18
  - 19
  - 20
  - 21
  - 22
  - 23
  - 24
  - 25
  - 26
  - 27
  - 28
  - 29
  - 30
  - 31
  - 32
  - 33
  - 34
  - 35
  - 36
  - 37
  - 38
  - 39
  - 40
  - 41
  - 42
  - 43
  - 44
  - 45
  - 46
  - 47
  - 48
  - 49
  - 50
  - 51
  - 52
  - 53
  - 54
  - 55
  - 56
  - 57
  - 58
  - 59
  - 60
  - 61
  - 62
  - 63
  - 64
  - 65
  - 66
  - 67
  - 68
  - 69
  - 70
  - 71
  - 72
  - 73
  - 74
  - 75
  - 76
  - 77
  - 78
  - 79
  - 80
  - 81
  - 82
  - 83
  - 84
  - 85
  - 86
  - 87
  - 88
  - 89
  - 90
  - 91
  - 92
  - 93
  - 94
  - 95
  - 96
  - 97
  - 98
  - 99
tasks:
- transport
policies:
- name: expert
  label: expert
  wrapper: central
  timesteps: null
  hyperparams: null
  tasks: []
- name: forward
  label: forward
  wrapper: central
  timesteps: null
  hyperparams: null
  tasks: []
- name: bc_ppo
  label: bc_ppo_std
  wrapper: central
  timesteps:
  - - push_turn
    - 4000000
  hyperparams: experiments/configs/tiers_bc_ppo_std.yml
  tasks:
  - transport
training_seeds:
- 0
- 1
- 2
evaluation:
  episodes: 3
  seed: 0
