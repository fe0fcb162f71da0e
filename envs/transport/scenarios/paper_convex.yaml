# The paper's convex run (Dai, Qian, Lee 2018, Section 5, Fig. 6). Robot starts are the paper's;
# the object shape, arena and goal are not given by the paper and are the project's choice
# (PLACEHOLDER shape: the planner issue tunes it so that the proper points match the paper's).
name: paper_convex
arena: [3.5, 3.5]
object:
  vertices: [[1.35, 0.53], [1.77, 0.95], [1.35, 1.37], [0.93, 0.95]]
  mass: 3.0
  friction: 0.4
robots:
  - [0.2, 1.7, 0.0]
  - [0.2, 0.2, 0.0]
  - [0.2, 1.0, 0.0]
obstacles: []
goal: [2.6, 2.2]
goal_tolerance: 0.1
