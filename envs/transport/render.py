"""pygame-ce view of the world (a view only: observations never come from it).

Imported lazily by ``TransportEnv.render``; headless-safe with ``SDL_VIDEODRIVER=dummy``.
"""

from __future__ import annotations

import math

import numpy as np

from .scenario import CircleObstacle

try:
    import pygame
except ImportError as exc:  # pragma: no cover - exercised only without the extra installed
    raise ImportError(
        "rendering needs pygame-ce: pip install 'multirobot-transport[render]' (or pip install pygame-ce)"
    ) from exc

ROBOT_COLOURS = [(214, 39, 40), (31, 119, 180), (44, 160, 44)]
OBJECT_COLOUR = (148, 103, 189)
OBSTACLE_COLOUR = (90, 90, 90)
GOAL_COLOUR = (255, 127, 14)
BACKGROUND = (250, 250, 250)
MAX_SIDE_PX = 640


class Renderer:
    """Draws walls, obstacles, the object outline, robots with headings, the goal and trails."""

    def __init__(self, mode: str, fps: int):
        self.mode = mode
        self.fps = fps
        self.window = None
        self.clock = None
        pygame.init()

    def reset(self, env) -> None:
        w, h = env.scenario.arena
        self.scale = MAX_SIDE_PX / max(w, h)
        self.size = (int(round(w * self.scale)) + 2, int(round(h * self.scale)) + 2)
        self.height_m = h
        self.surface = pygame.Surface(self.size)
        if self.mode == "human" and (self.window is None or self.window.get_size() != self.size):
            self.window = pygame.display.set_mode(self.size)
            pygame.display.set_caption("transport_v0")
            self.clock = pygame.time.Clock()

    def to_px(self, xy) -> tuple[int, int]:
        """World [m] (origin lower-left, y up) -> pixel (origin upper-left, y down)."""
        return int(round(1 + xy[0] * self.scale)), int(round(1 + (self.height_m - xy[1]) * self.scale))

    def draw(self, env):
        surf = self.surface
        surf.fill(BACKGROUND)
        sc = env.scenario
        pygame.draw.rect(surf, (0, 0, 0), pygame.Rect(0, 0, *self.size), width=2)
        for obstacle in sc.obstacles:
            if isinstance(obstacle, CircleObstacle):
                pygame.draw.circle(surf, OBSTACLE_COLOUR, self.to_px(obstacle.center),
                                   max(1, int(round(obstacle.radius * self.scale))))
            else:
                pygame.draw.polygon(surf, OBSTACLE_COLOUR, [self.to_px(p) for p in obstacle.vertices])
        goal = self.to_px(sc.goal)
        pygame.draw.circle(surf, GOAL_COLOUR, goal, max(2, int(round(sc.goal_tolerance * self.scale))), width=2)
        pygame.draw.line(surf, GOAL_COLOUR, (goal[0] - 6, goal[1]), (goal[0] + 6, goal[1]), 2)
        pygame.draw.line(surf, GOAL_COLOUR, (goal[0], goal[1] - 6), (goal[0], goal[1] + 6), 2)
        if len(env._trail) > 1:
            trail = np.array(env._trail)
            for k, colour in enumerate(ROBOT_COLOURS + [OBJECT_COLOUR]):
                pygame.draw.lines(surf, colour, False, [self.to_px(p) for p in trail[:, k]], 1)
        pygame.draw.polygon(surf, OBJECT_COLOUR, [self.to_px(p) for p in env.world.object_world_vertices()], width=3)
        radius = env.robot.radius
        for (x, y, th), colour in zip(env._poses, ROBOT_COLOURS):
            centre = self.to_px((x, y))
            pygame.draw.circle(surf, colour, centre, max(2, int(round(radius * self.scale))), width=2)
            tip = self.to_px((x + radius * math.cos(th), y + radius * math.sin(th)))
            pygame.draw.line(surf, colour, centre, tip, 3)
        if self.mode == "human":
            self.window.blit(surf, (0, 0))
            pygame.event.pump()
            pygame.display.flip()
            self.clock.tick(self.fps)
            return None
        return np.ascontiguousarray(np.transpose(pygame.surfarray.pixels3d(surf), (1, 0, 2)))

    def close(self) -> None:
        if self.window is not None:
            pygame.display.quit()
            self.window = None
        pygame.quit()
