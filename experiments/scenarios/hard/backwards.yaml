# Hard suite (issue 15): the goal lies behind the robots: the object travels toward where they start.
name: backwards
arena: [6.0, 6.0]
object:
  vertices: [[3.2, 3.35], [3.8, 3.35], [3.8, 3.85], [3.2, 3.85]]
  mass: 3.0
  friction: 0.4
robots:
  - [0.3, 0.3, 0.0]
  - [0.75, 0.3, 0.0]
  - [1.2, 0.3, 0.0]
goal: [1.2, 1.4]
goal_tolerance: 0.1
