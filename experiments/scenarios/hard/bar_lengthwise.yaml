# Hard suite (issue 15): a slender bar (1.2 m x 0.25 m, aspect 4.8) pushed along its length.
name: bar_lengthwise
arena: [6.0, 6.0]
object:
  vertices: [[2.925, 1.0], [2.925, 2.2], [2.675, 2.2], [2.675, 1.0]]
  mass: 3.0
  friction: 0.4
robots:
  - [0.3, 0.3, 0.0]
  - [0.75, 0.3, 0.0]
  - [1.2, 0.3, 0.0]
goal: [2.8, 4.8]
goal_tolerance: 0.1
