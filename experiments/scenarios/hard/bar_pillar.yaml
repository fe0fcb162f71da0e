# Hard suite (issue 15): the bar must detour round a pillar on the straight line.
name: bar_pillar
arena: [6.0, 6.0]
object:
  vertices: [[2.2, 1.275], [3.4, 1.275], [3.4, 1.525], [2.2, 1.525]]
  mass: 3.0
  friction: 0.4
robots:
  - [0.3, 0.3, 0.0]
  - [0.75, 0.3, 0.0]
  - [1.2, 0.3, 0.0]
obstacles:
  - {center: [2.8, 3.2], radius: 0.3}
goal: [2.8, 5.0]
goal_tolerance: 0.1
