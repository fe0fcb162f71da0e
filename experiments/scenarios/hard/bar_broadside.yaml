# Hard suite (issue 15): the bar pushed broadside.
name: bar_broadside
arena: [6.0, 6.0]
object:
  vertices: [[2.2, 1.475], [3.4, 1.475], [3.4, 1.725], [2.2, 1.725]]
  mass: 3.0
  friction: 0.4
robots:
  - [0.3, 0.3, 0.0]
  - [0.75, 0.3, 0.0]
  - [1.2, 0.3, 0.0]
goal: [2.8, 4.8]
goal_tolerance: 0.1
