# Hard suite (issue 15): a goal 0.5 m from the top wall.
name: goal_near_wall
arena: [6.0, 6.0]
object:
  vertices: [[2.2, 1.35], [2.8, 1.35], [2.8, 1.85], [2.2, 1.85]]
  mass: 3.0
  friction: 0.4
robots:
  - [0.3, 0.3, 0.0]
  - [0.75, 0.3, 0.0]
  - [1.2, 0.3, 0.0]
goal: [3.2, 5.5]
goal_tolerance: 0.1
