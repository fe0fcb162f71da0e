"""Planning for the three-robot transport (docs/method.md#proper-points, #paths-and-approach and #transport): pure geometry.

- :func:`plan_path` (Lazy) Theta* paths on a conservative grid with exact start/goal
  (``theta_star``), checked against :func:`visibility_shortest_path` (``visibility``);
- :func:`proper_points` the formation around the object (``formation``, Eqs. 4-25) and
  :func:`assign_robots`;
- :func:`plan_approach` collision-free timed approaches to the proper points (``approach``);
- :func:`plan_transport` the rigid formation's time-parameterised reference (``transport``).

``strategy`` (not re-exported here) combines them into the expert's calculate phase:
``strategy.make_plan(snapshot, StrategyParams, failures) -> Plan``. Obstacles are the scenario's
typed ``CircleObstacle`` / ``PolygonObstacle`` (or shapely geometries). Robot limits (radius,
v_max, omega_max) are required arguments everywhere, never module defaults; the arena is required
wherever the plan moves something (paths, approach, transport, assignment); ``proper_points`` and
``ranked_formations`` take ``arena=None`` to mean "no walls to keep clear of".

No simulator imports: shapely, numpy, networkx and heapq, plus the scenario's plain obstacle types.
"""

from .approach import ApproachPlan, plan_approach
from .formation import Formation, NoFormationError, assign_robots, proper_points, ranked_formations
from .geometry import FreeSpace
from .theta_star import NoPathError, SearchResult, plan_path, search
from .transport import TransportReference, plan_transport
from .visibility import visibility_shortest_path

__all__ = [
    "ApproachPlan",
    "Formation",
    "FreeSpace",
    "NoFormationError",
    "NoPathError",
    "SearchResult",
    "TransportReference",
    "assign_robots",
    "plan_approach",
    "plan_path",
    "plan_transport",
    "proper_points",
    "ranked_formations",
    "search",
    "visibility_shortest_path",
]
