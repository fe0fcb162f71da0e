# Hard suite (issue 15): a U whose opening faces away from the goal.
name: u_open_back
arena: [6.0, 6.0]
object:
  vertices: [[3.0, 2.25], [2.0, 2.25], [2.0, 1.55], [2.2, 1.55], [2.2, 2.05], [2.8, 2.05], [2.8, 1.55], [3.0, 1.55]]
  mass: 3.0
  friction: 0.4
robots:
  - [0.3, 0.3, 0.0]
  - [0.75, 0.3, 0.0]
  - [1.2, 0.3, 0.0]
goal: [2.5, 4.8]
goal_tolerance: 0.1
