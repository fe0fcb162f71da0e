# Hard suite (issue 15): a small triangle (side 0.35 m).
name: small_triangle
arena: [6.0, 6.0]
object:
  vertices: [[2.5, 1.8], [2.3268, 1.5], [2.6732, 1.5]]
  mass: 1.0
  friction: 0.4
robots:
  - [0.3, 0.3, 0.0]
  - [0.75, 0.3, 0.0]
  - [1.2, 0.3, 0.0]
goal: [4.2, 4.5]
goal_tolerance: 0.1
