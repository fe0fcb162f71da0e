"""pygame-ce view of the world (a view only: observations never come from it).

Imported lazily by ``TransportEnv.render``; headless-safe with ``SDL_VIDEODRIVER=dummy``.
"""

from __future__ import annotations

import math

import numpy as np

from .palette import BACKGROUND_RGB, GOAL_RGB, OBJECT_RGB, OBSTACLE_RGB, ROBOT_RGB, TEXT_RGB, WALL_RGB
from .scenario import CircleObstacle

try:
    import pygame
except ImportError as exc:  # pragma: no cover - exercised only without the extra installed
    raise ImportError(
        "rendering needs pygame-ce: pip install 'multirobot-transport[render]' (or pip install pygame-ce)"
    ) from exc

MAX_SIDE_PX = 720
"""The frame's longer side is this many pixels plus a 1 px margin each side (722 x 722 for the
paper's 6 m x 6 m arena: 120 px per metre)."""
FONT_PX = 22
"""Overlay text height [px]."""
LINE_PX = 3
"""Width of outlines, headings and the goal's cross [px]; trails are one px thinner."""


class Renderer:
    """Draws walls, obstacles, the object (filled faintly, outlined), robots (filled faintly,
    with headings), the goal and trails, in ``envs.transport.palette``'s colours, with an
    overlay: the time [s] and the env's ``render_text`` lines (e.g. the policy's phase) at the
    top left, and a legend of the colours at the top right."""

    def __init__(self, mode: str, fps: int):
        self.mode = mode
        self.fps = fps
        self.window = None
        self.clock = None
        pygame.init()
        self.font = pygame.font.Font(None, FONT_PX)

    def reset(self, env) -> None:
        w, h = env.scenario.arena
        self.scale = MAX_SIDE_PX / max(w, h)
        self.size = (int(round(w * self.scale)) + 2, int(round(h * self.scale)) + 2)
        self.height_m = h
        self.surface = pygame.Surface(self.size)
        if self.mode == "human" and (self.window is None or self.window.get_size() != self.size):
            self.window = pygame.display.set_mode(self.size)
            pygame.display.set_caption("transport_v1")
            self.clock = pygame.time.Clock()

    def to_px(self, xy) -> tuple[int, int]:
        """World [m] (origin lower-left, y up) -> pixel (origin upper-left, y down)."""
        return int(round(1 + xy[0] * self.scale)), int(round(1 + (self.height_m - xy[1]) * self.scale))

    def _fill(self, colour, draw, alpha: int = 60) -> None:
        """``draw(layer, colour)`` on a transparent layer blended over the frame at ``alpha``/255."""
        layer = pygame.Surface(self.size, pygame.SRCALPHA)
        draw(layer, (*colour, alpha))
        self.surface.blit(layer, (0, 0))

    def _panel(self, lines: list[tuple[tuple[int, int, int] | None, str]], right: bool) -> None:
        """Text lines (each with a colour swatch, or None for none) on a translucent white panel
        in the top left (or right) corner."""
        rendered = [(colour, self.font.render(text, True, TEXT_RGB)) for colour, text in lines]
        swatch = FONT_PX // 2 + 6 if any(c is not None for c, _ in lines) else 0
        width = 12 + swatch + max(t.get_width() for _, t in rendered)
        height = 8 + sum(t.get_height() + 2 for _, t in rendered)
        x0 = self.size[0] - width - 8 if right else 8
        panel = pygame.Surface((width, height), pygame.SRCALPHA)
        panel.fill((255, 255, 255, 200))
        self.surface.blit(panel, (x0, 8))
        y = 12
        for colour, text in rendered:
            if colour is not None:
                pygame.draw.rect(self.surface, colour, pygame.Rect(x0 + 6, y + 2, FONT_PX // 2, FONT_PX // 2))
            self.surface.blit(text, (x0 + 6 + swatch, y))
            y += text.get_height() + 2

    def draw(self, env):
        surf = self.surface
        surf.fill(BACKGROUND_RGB)
        sc = env.scenario
        pygame.draw.rect(surf, WALL_RGB, pygame.Rect(0, 0, *self.size), width=LINE_PX)
        for obstacle in sc.obstacles:
            if isinstance(obstacle, CircleObstacle):
                pygame.draw.circle(surf, OBSTACLE_RGB, self.to_px(obstacle.center),
                                   max(1, int(round(obstacle.radius * self.scale))))
            else:
                pygame.draw.polygon(surf, OBSTACLE_RGB, [self.to_px(p) for p in obstacle.vertices])
        goal = self.to_px(sc.goal)
        cross = 2 * FONT_PX // 3
        pygame.draw.circle(surf, GOAL_RGB, goal, max(2, int(round(sc.goal_tolerance * self.scale))), width=LINE_PX)
        pygame.draw.line(surf, GOAL_RGB, (goal[0] - cross, goal[1]), (goal[0] + cross, goal[1]), LINE_PX)
        pygame.draw.line(surf, GOAL_RGB, (goal[0], goal[1] - cross), (goal[0], goal[1] + cross), LINE_PX)
        if len(env._trail) > 1:
            trail = np.array(env._trail)
            for k, colour in enumerate((*ROBOT_RGB, OBJECT_RGB)):
                pygame.draw.lines(surf, colour, False, [self.to_px(p) for p in trail[:, k]], LINE_PX - 1)
        outline = [self.to_px(p) for p in env.world.object_world_vertices()]
        self._fill(OBJECT_RGB, lambda layer, c: pygame.draw.polygon(layer, c, outline))
        pygame.draw.polygon(surf, OBJECT_RGB, outline, width=LINE_PX + 1)
        radius = env.robot.radius
        r_px = max(2, int(round(radius * self.scale)))
        for (x, y, th), colour in zip(env._poses, ROBOT_RGB):
            centre = self.to_px((x, y))
            self._fill(colour, lambda layer, c: pygame.draw.circle(layer, c, centre, r_px), alpha=90)
            pygame.draw.circle(surf, colour, centre, r_px, width=LINE_PX)
            tip = self.to_px((x + radius * math.cos(th), y + radius * math.sin(th)))
            pygame.draw.line(surf, colour, centre, tip, LINE_PX + 1)
        status = [(None, f"t = {env._steps * env.physics.control_dt:.1f} s")]
        status += [(None, f"{key}: {value}") for key, value in getattr(env, "render_text", {}).items()]
        self._panel(status, right=False)
        legend = [(colour, f"robot_{i}" + (" (leader)" if i == 0 else "")) for i, colour in enumerate(ROBOT_RGB)]
        self._panel(legend + [(OBJECT_RGB, "object"), (GOAL_RGB, "goal"), (OBSTACLE_RGB, "obstacle")], right=True)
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
