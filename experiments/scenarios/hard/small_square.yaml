# Hard suite (issue 15): a small object: a 0.3 m square, as wide as a robot.
name: small_square
arena: [6.0, 6.0]
object:
  vertices: [[2.35, 1.45], [2.65, 1.45], [2.65, 1.75], [2.35, 1.75]]
  mass: 3.0
  friction: 0.4
robots:
  - [0.3, 0.3, 0.0]
  - [0.75, 0.3, 0.0]
  - [1.2, 0.3, 0.0]
goal: [2.5, 4.8]
goal_tolerance: 0.1
