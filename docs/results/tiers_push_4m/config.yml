name: tiers_push_4m
description: The push tier with PPO from scratch at 4M steps per seed (three seeds),
  on tiers.yaml's 100 held-out push scenarios, with the expert and full-forward anchors.
action_mode: torque
scenarios:
- name: push
  label: push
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
- name: ppo
  label: ppo
  wrapper: central
  timesteps:
  - - push
    - 4000000
  hyperparams: experiments/configs/tiers_ppo.yml
  tasks:
  - transport
training_seeds:
- 0
- 1
- 2
evaluation:
  episodes: 3
  seed: 0
