# Hard suite (issue 15): a gap of 1.5 m between two walls, barely wider than the formation's 1.3 m footprint.
name: narrow_gap
arena: [6.0, 6.0]
object:
  vertices: [[2.75, 1.25], [3.25, 1.25], [3.25, 1.75], [2.75, 1.75]]
  mass: 3.0
  friction: 0.4
robots:
  - [0.3, 0.3, 0.0]
  - [0.75, 0.3, 0.0]
  - [1.2, 0.3, 0.0]
obstacles:
  - {vertices: [[0.0, 2.85], [2.25, 2.85], [2.25, 3.15], [0.0, 3.15]]}
  - {vertices: [[3.75, 2.85], [6.0, 2.85], [6.0, 3.15], [3.75, 3.15]]}
goal: [3.0, 4.8]
goal_tolerance: 0.1
