# Hard suite (issue 15): a T (1.0 m x 0.8 m, 0.25 m thick).
name: t_shape
arena: [6.0, 6.0]
object:
  vertices: [[2.475, 1.4], [2.725, 1.4], [2.725, 1.95], [3.1, 1.95], [3.1, 2.2], [2.1, 2.2], [2.1, 1.95], [2.475, 1.95]]
  mass: 3.0
  friction: 0.4
robots:
  - [0.3, 0.3, 0.0]
  - [0.75, 0.3, 0.0]
  - [1.2, 0.3, 0.0]
goal: [2.0, 4.7]
goal_tolerance: 0.1
