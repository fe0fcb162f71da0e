# Hard suite (issue 15): a 1.6 m x 0.3 m bar (aspect 5.3) to a goal 45 degrees off its axis.
name: bar_long_diagonal
arena: [6.0, 6.0]
object:
  vertices: [[1.2, 1.45], [2.8, 1.45], [2.8, 1.75], [1.2, 1.75]]
  mass: 3.0
  friction: 0.4
robots:
  - [0.3, 0.3, 0.0]
  - [0.75, 0.3, 0.0]
  - [1.2, 0.3, 0.0]
goal: [4.6, 4.2]
goal_tolerance: 0.1
