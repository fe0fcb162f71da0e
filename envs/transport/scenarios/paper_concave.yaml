# The paper's concave run (Dai, Qian, Lee 2018, Section 5, Fig. 13). Robot starts and obstacle
# centres are the paper's; the object shape, obstacle radii, arena and goal are not given by the
# paper and are the project's choice (PLACEHOLDER shape: the planner issue tunes it so that the
# proper points match the paper's).
name: paper_concave
arena: [4.5, 6.5]
object:
  vertices: [[1.3, 1.15], [2.6, 1.15], [2.6, 1.75], [2.1, 1.75], [1.95, 1.6], [1.8, 1.75], [1.3, 1.75]]
  mass: 3.0
  friction: 0.4
robots:
  - [0.2, 1.7, 0.0]
  - [0.2, 0.2, 0.0]
  - [0.2, 1.0, 0.0]
obstacles:
  - {center: [0.7, 2.6], radius: 0.25}
  - {center: [0.7, 3.5], radius: 0.25}
goal: [1.95, 5.3]
goal_tolerance: 0.1
