# Hard suite (issue 15): a plus-shaped object (arms 0.9 m x 0.3 m), no obstacles.
name: cross_open
arena: [6.0, 6.0]
object:
  vertices: [[2.35, 1.35], [2.65, 1.35], [2.65, 1.65], [2.95, 1.65], [2.95, 1.95], [2.65, 1.95], [2.65, 2.25], [2.35, 2.25], [2.35, 1.95], [2.05, 1.95], [2.05, 1.65], [2.35, 1.65]]
  mass: 3.0
  friction: 0.4
robots:
  - [0.3, 0.3, 0.0]
  - [0.75, 0.3, 0.0]
  - [1.2, 0.3, 0.0]
goal: [2.5, 4.8]
goal_tolerance: 0.1
