# The paper's concave run (Dai, Qian, Lee 2018, Section 5, Fig. 13). Robot starts and obstacle
# centres are the paper's; the object shape, obstacle radii, arena and goal are not given by the
# paper and are the project's choice.
# Object (issue 4, docs/planning.md): a 1.3 m x 0.6 m block with a 90-degree V notch in its top
# edge, apex at (1.9, 1.588). proper_points (R = 0.15 m, default k = 0.8 m, delta = 0.02 m, wanted
# direction +y) gives the same-edge formation on the bottom edge with the leader nested in the
# notch (Sec. 2c, d_XR = R / sin 45 deg): (1.9, 1.8), (1.4, 1.0), (2.5, 1.0), the paper's points
# to within 0.2 mm. The goal's x is the object's centroid x (1.952), so transport runs along +y.
name: paper_concave
arena: [4.5, 6.5]
object:
  vertices: [[1.3, 1.15], [2.6, 1.15], [2.6, 1.75], [2.062, 1.75], [1.9, 1.588], [1.738, 1.75], [1.3, 1.75]]
  mass: 3.0
  friction: 0.4
robots:
  - [0.2, 1.7, 0.0]
  - [0.2, 0.2, 0.0]
  - [0.2, 1.0, 0.0]
obstacles:
  - {center: [0.7, 2.6], radius: 0.25}
  - {center: [0.7, 3.5], radius: 0.25}
goal: [1.952, 5.3]
goal_tolerance: 0.1
