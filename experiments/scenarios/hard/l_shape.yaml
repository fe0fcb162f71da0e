# Hard suite (issue 15): an L (1.0 m x 0.8 m, 0.25 m thick).
name: l_shape
arena: [6.0, 6.0]
object:
  vertices: [[2.1, 1.4], [3.1, 1.4], [3.1, 1.65], [2.35, 1.65], [2.35, 2.2], [2.1, 2.2]]
  mass: 3.0
  friction: 0.4
robots:
  - [0.3, 0.3, 0.0]
  - [0.75, 0.3, 0.0]
  - [1.2, 0.3, 0.0]
goal: [3.8, 4.6]
goal_tolerance: 0.1
