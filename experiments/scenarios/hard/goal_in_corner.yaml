# Hard suite (issue 15): a goal in the upper-right corner, 0.5 m from both walls.
name: goal_in_corner
arena: [6.0, 6.0]
object:
  vertices: [[1.7, 1.35], [2.3, 1.35], [2.3, 1.85], [1.7, 1.85]]
  mass: 3.0
  friction: 0.4
robots:
  - [0.3, 0.3, 0.0]
  - [0.75, 0.3, 0.0]
  - [1.2, 0.3, 0.0]
goal: [5.5, 5.5]
goal_tolerance: 0.1
