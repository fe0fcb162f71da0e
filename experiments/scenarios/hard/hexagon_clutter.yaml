# Hard suite (issue 15): a hexagon (radius 0.45 m) among the same three obstacles.
name: hexagon_clutter
arena: [6.0, 6.0]
object:
  vertices: [[2.25, 1.6], [2.025, 1.9897], [1.575, 1.9897], [1.35, 1.6], [1.575, 1.2103], [2.025, 1.2103]]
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
goal: [3.6, 5.0]
goal_tolerance: 0.1
