# Hard suite (issue 15): the plus among a circle and two polygons (like the issue's 0-of-1 case).
name: cross_clutter
arena: [6.0, 6.0]
object:
  vertices: [[1.65, 1.15], [1.95, 1.15], [1.95, 1.45], [2.25, 1.45], [2.25, 1.75], [1.95, 1.75], [1.95, 2.05], [1.65, 2.05], [1.65, 1.75], [1.35, 1.75], [1.35, 1.45], [1.65, 1.45]]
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
