# Hard suite (issue 15): the object must go round a long wall to a goal behind it.
name: around_wall
arena: [6.0, 6.0]
object:
  vertices: [[0.9, 1.35], [1.5, 1.35], [1.5, 1.85], [0.9, 1.85]]
  mass: 3.0
  friction: 0.4
robots:
  - [0.3, 0.3, 0.0]
  - [0.75, 0.3, 0.0]
  - [1.2, 0.3, 0.0]
obstacles:
  - {vertices: [[0.0, 3.05], [4.0, 3.05], [4.0, 3.35], [0.0, 3.35]]}
goal: [1.2, 4.9]
goal_tolerance: 0.1
