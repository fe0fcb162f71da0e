# The paper's convex run (Dai, Qian, Lee 2018, Section 5, Fig. 6). Robot starts are the paper's;
# the object shape, arena and goal are not given by the paper and are the project's choice
# Object: a triangle fitted (issue 4, docs/planning.md) so that proper_points (R = 0.15 m, default
# k = 0.8 m, delta = 0.02 m, wanted direction 45 deg) gives a different-edges formation (Sec. 2b,
# adjacent edges of a triangle) with u at 42.3 deg and proper points 0.22 m (leader), 0.20 m and
# 0.32 m (followers) from the paper's (1.8, 1.7), (1.0, 1.1), (1.2, 0.2). No formation of the
# paper's method fits those three points better than about 0.16/0.26/0.26 m: its followers always
# share one coordinate along u, the paper's differ by 0.5 m along 45 deg. The goal puts the
# centroid 1 m further along x and y (45 deg), the object then 0.19 m from the east wall.
name: paper_convex
arena: [3.5, 3.5]
object:
  vertices: [[2.307, 0.753], [1.395, 1.551], [0.424, 0.469]]
  mass: 3.0
  friction: 0.4
robots:
  - [0.2, 1.7, 0.0]
  - [0.2, 0.2, 0.0]
  - [0.2, 1.0, 0.0]
obstacles: []
goal: [2.375, 1.924]
goal_tolerance: 0.1
