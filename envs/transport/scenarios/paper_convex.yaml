# The paper's convex run (Dai, Qian, Lee 2018, Section 5, Fig. 6). Robot starts are the paper's;
# the object shape, arena and goal are not given by the paper and are the project's choice
# Object: a 1.2 m x 0.92 m rectangle turned 45 deg, placed so that proper_points (R = 0.15 m,
# default k = 0.8 m, delta = 0.02 m, wanted direction 45 deg) gives a same-edge formation
# (Sec. 2a) pushing exactly along 45 deg, with the followers' midpoint at the paper followers'
# midpoint (1.1, 0.65): leader 0.247 m, followers 0.295 m and 0.295 m from the paper's
# (1.8, 1.7), (1.2, 0.2), (1.0, 1.1). No formation of the paper's method fits those points much
# better (its followers share one coordinate along u; the paper's differ by 0.5 m along 45 deg):
# a triangle fitted to them gets 0.22 / 0.32 / 0.20 m, but its followers push through the
# triangle's circumcentre, not its centroid, so it turns while pushed and the expert needed a
# re-plan and tracked to 18 mm RMS; the symmetric rectangle pushes straight (6 mm RMS,
# docs/planning.md). The goal moves the centroid 0.75 m along x and y (45 deg).
name: paper_convex
arena: [3.5, 3.5]
object:
  vertices: [[0.782, 1.18], [1.63, 0.332], [2.281, 0.982], [1.432, 1.831]]
  mass: 3.0
  friction: 0.4
robots:
  - [0.2, 1.7, 0.0]
  - [0.2, 0.2, 0.0]
  - [0.2, 1.0, 0.0]
obstacles: []
goal: [2.281, 1.831]
goal_tolerance: 0.1
