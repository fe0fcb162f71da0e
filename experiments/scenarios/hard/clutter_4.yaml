# Hard suite (issue 15): a box among four obstacles.
name: clutter_4
arena: [6.0, 6.0]
object:
  vertices: [[1.3, 1.35], [1.9, 1.35], [1.9, 1.85], [1.3, 1.85]]
  mass: 3.0
  friction: 0.4
robots:
  - [0.3, 0.3, 0.0]
  - [0.75, 0.3, 0.0]
  - [1.2, 0.3, 0.0]
obstacles:
  - {center: [3.0, 2.6], radius: 0.35}
  - {vertices: [[1.7395, 3.6577], [2.4082, 3.8646], [2.2605, 4.3423], [1.5918, 4.1354]]}
  - {vertices: [[3.8069, 3.7405], [4.3595, 3.5069], [4.5931, 4.0595], [4.0405, 4.2931]]}
  - {center: [4.6, 2.2], radius: 0.3}
goal: [4.2, 4.8]
goal_tolerance: 0.1
