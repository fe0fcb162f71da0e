# Hard suite (issue 15): a hexagon taken round the end of a wall.
name: hexagon_wall_end
arena: [6.0, 6.0]
object:
  vertices: [[1.9, 1.6], [1.7, 1.9464], [1.3, 1.9464], [1.1, 1.6], [1.3, 1.2536], [1.7, 1.2536]]
  mass: 3.0
  friction: 0.4
robots:
  - [0.3, 0.3, 0.0]
  - [0.75, 0.3, 0.0]
  - [1.2, 0.3, 0.0]
obstacles:
  - {vertices: [[0.0, 3.075], [3.8, 3.075], [3.8, 3.325], [0.0, 3.325]]}
goal: [1.5, 4.8]
goal_tolerance: 0.1
