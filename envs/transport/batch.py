"""One control step of many worlds as arrays: the hot path that ``TransportEnv`` (a batch of one)
and ``TransportVectorEnv`` (a batch of ``num_envs``) share.

``StepBatch`` holds ``n`` rows. Row k belongs to one ``TransportEnv`` (``attach``), which
builds row k's world on each reset (its ``World`` is row k of the batch's
``kernel.PhysicsBatch``) and then calls ``begin(k, env)``. ``step`` advances every row: actuation
noise, one kernel call for all worlds, then reward, episode end and observations computed
over the rows at once. Every operation on a row is element-wise (or a reduction written out
in a fixed order), so a row's numbers do not depend on how many rows the batch has: world k of
a vector env equals a single env, bit for bit.

Per-row arrays (leading axis n): robot poses ``poses`` (n, 3, 3) [x, y, theta], their
``cos``/``sin`` (n, 3), forward speed ``v``, lateral speed ``lateral`` [m/s] and yaw rate
``w`` [rad/s] (n, 3); the object's pose ``obj_pose`` (n, 3) and velocity ``obj_vel`` (n, 3);
the object's boundary points ``shape_world`` (n, K, 2); ``goal`` (n, 2), ``tolerance`` (n,),
``steps`` (n,) and the last ``distance`` (n,) [m]: the progress reward's potential, the
centroid's distance to the goal, or in a gathering episode (``families.GATHER_FAMILIES``:
``approach``, flagged in ``gather``) the mean gap between the robots' discs and the object.
"""

from __future__ import annotations

import numpy as np

from .families import APPROACH_TOLERANCE, GATHER_FAMILIES
from .kernel import PhysicsBatch
from .observation import perimeter_points
from .compiled import compiled

FAR = 1e9
"""Where padding obstacles of the batched range sensor lie [m]: far outside any arena, so no
ray hits them before a wall."""


class StepBatch:
    """The step arrays of ``n`` worlds (see the module docstring)."""

    def __init__(self, n: int, kernel: str = "auto"):
        self.n = int(n)
        self.physics = PhysicsBatch(self.n, kernel)
        self.noise_rngs: list = [None] * self.n
        """Row k's episode noise generator (``TransportEnv._noise_rng``), None without randomization."""
        self._config = None

    # ------------------------------------------------------------------ set-up
    def attach(self, k: int, env) -> None:
        """Take ``env``'s (a ``TransportEnv``'s) step settings for row k; every row's env must
        share them (observation, reward, action mode, max_cycles, robot, physics)."""
        config = (env.obs_params, env.reward_weights, env.action_mode, env.max_cycles, env.robot, env.physics,
                  env.reward_split)
        if self._config is None:
            self._configure(env)
            self._config = config
        elif config != self._config:
            raise ValueError("every world of a batch needs the same observation, reward, action mode, "
                             "max_cycles, robot, physics and reward_split settings")

    def _configure(self, env) -> None:
        n, p = self.n, env.obs_params
        K, D = p.n_shape_points, env.observation_layout.size
        self.obs_params, self.reward = p, env.reward_weights
        self.max_cycles = env.max_cycles
        self.per_robot = env.reward_split == "robot"
        self.robot_rewards = np.zeros((n, 3))
        """Each agent's own reward of the last step (``reward_split="robot"`` only)."""
        self.velocity_mode = env.action_mode == "velocity"
        self.action_scale = env._action_scale
        self.layout = env.observation_layout
        self.state_layout = env.state_layout
        self.obs_low, self.obs_high = env._obs_space.low, env._obs_space.high
        self.radius = env.robot.radius
        self.poses = np.zeros((n, 3, 3))
        self.cos = np.zeros((n, 3))
        self.sin = np.zeros((n, 3))
        self.v = np.zeros((n, 3))
        self.lateral = np.zeros((n, 3))
        self.w = np.zeros((n, 3))
        self.obj_pose = np.zeros((n, 3))
        self.obj_vel = np.zeros((n, 3))
        self.shape_local = np.zeros((n, K, 2))
        self.shape_world = np.zeros((n, K, 2))
        self.goal = np.zeros((n, 2))
        self.tolerance = np.zeros(n)
        self.steps = np.zeros(n, dtype=np.int64)
        self.distance = np.zeros(n)
        self.gather = np.zeros(n, dtype=bool)
        self.gather_ring = np.zeros((n, 0, 2))
        """Row k's object corners about its centre [m] (a closed ring, padded with its first
        corner), for gathering rows only."""
        self.actuation_noise = np.zeros(n)
        self.observation_noise = np.zeros(n)
        self.arena = np.ones((n, 2))
        self.circle_c = np.full((n, 0, 2), FAR)
        self.circle_r = np.zeros((n, 0))
        self.seg_a = np.full((n, 0, 2), FAR)
        self.seg_d = np.zeros((n, 0, 2))
        self.n_circles = np.zeros(n, dtype=np.int64)
        self.n_segments = np.zeros(n, dtype=np.int64)
        self.ray_offsets = 2.0 * np.pi * np.arange(p.n_rays) / p.n_rays
        L = self.layout
        shape = L["object_shape"]
        self._index = {"shape_x": np.arange(shape.start, shape.stop, 2), "shape_y": np.arange(shape.start + 1, shape.stop, 2),
                       "goal": L["goal_from_object"].start, "others": L["other_robots"].start, "ranges": L["ranges"],
                       "role": L["role"]}
        self._D, self._K = D, K
        self._is_point = np.ones((1, 1, K + 6, 1))
        self._is_point[0, 0, K + 4:] = 0.0
        exact = set(range(D)[L["role"]]) | set(range(D)[L["time_fraction"]])
        self.noisy_entries = np.array([i for i in range(D) if i not in exact])
        """Observation entries that get observation noise: all but the role one-hot and the time."""
        self._layout_starts = np.array([shape.start, L["goal_from_object"].start, L["other_robots"].start,
                                        L["role"].start, L["ranges"].start, L["time_fraction"].start], dtype=np.int64)
        if L["own_velocity"].start != 0 or L["object_shape"].start != 9:
            raise RuntimeError("compiled.observe writes entries 0-8 in the layout of observation.agent_layout")
        self._compiled = compiled() if self.physics.kernel == "numba" else None
        """numba's (derive, observe, ranges) where the numba kernel runs, else None (NumPy)."""
        self._others = (np.arange(3)[:, None] + np.array([1, 2])) % 3
        self._rows3 = np.arange(3)[:, None]
        self._all = np.arange(n, dtype=np.int64)

    def begin(self, k: int, env) -> None:
        """Row k's env has built a new episode (its ``world``, ``scenario``, ``_truth``,
        ``_noise_rng``, ``_sensor``): read its world and set the row's episode data."""
        sc = env.scenario
        self.goal[k] = sc.goal
        self.tolerance[k] = sc.goal_tolerance
        self.steps[k] = 0
        self.shape_local[k] = perimeter_points(env.world.object_local_vertices, self._K)
        self.actuation_noise[k] = env._truth.actuation_noise_std
        self.observation_noise[k] = env._truth.observation_noise_std
        self.noise_rngs[k] = env._noise_rng
        self._set_obstacles(k, env._sensor)
        self.gather[k] = env.episode_family in GATHER_FAMILIES
        if self.gather[k]:
            self._set_ring(k, np.asarray(env.world.object_local_vertices, dtype=float))
        rows = np.array([k], dtype=np.int64)
        self._derive(rows)
        self.distance[k] = self._potential(rows)[0][0]

    def _set_ring(self, k: int, corners: np.ndarray) -> None:
        ring = np.vstack([corners, corners[:1]])
        if len(ring) > self.gather_ring.shape[1]:  # widen every row, padding with its first corner
            old = self.gather_ring
            grown = np.repeat(old[:, :1] if old.shape[1] else np.zeros((self.n, 1, 2)), len(ring), axis=1)
            grown[:, :old.shape[1]] = old
            self.gather_ring = grown
        self.gather_ring[k] = ring[0]
        self.gather_ring[k, :len(ring)] = ring

    def _gaps(self, rows: np.ndarray) -> np.ndarray:
        """(len(rows), 3) gaps [m] between each robot's disc and the object's outline (rows
        with a ``gather_ring``): the least point-to-edge distance of the robot's centre, minus R."""
        ring = self.gather_ring[rows]
        pose = self.obj_pose[rows]
        c, s = np.cos(pose[:, 2])[:, None], np.sin(pose[:, 2])[:, None]
        a = np.stack([ring[..., 0] * c - ring[..., 1] * s + pose[:, 0:1],
                      ring[..., 0] * s + ring[..., 1] * c + pose[:, 1:2]], axis=-1)[:, None]  # (m, 1, E+1, 2)
        start, edge = a[:, :, :-1], a[:, :, 1:] - a[:, :, :-1]
        p = self.poses[rows, :, None, :2]  # (m, 3, 1, 2)
        length2 = np.sum(edge * edge, axis=-1)
        t = np.clip(np.sum((p - start) * edge, axis=-1) / np.where(length2 > 0, length2, 1.0), 0.0, 1.0)
        nearest = start + t[..., None] * edge
        return np.min(np.hypot(*(p - nearest).transpose(3, 0, 1, 2)), axis=-1) - self.radius

    def _set_obstacles(self, k: int, sensor) -> None:
        """Row k's range-sensor geometry (``observation.RangeSensor``'s), padded to the batch's
        widest row with obstacles at ``FAR`` (circles of radius 0, segments of length 0)."""
        self.arena[k] = sensor.width, sensor.height
        for name_c, name_r, centers, sizes in (("circle_c", "circle_r", sensor.centers, sensor.radii),
                                               ("seg_a", "seg_d", sensor.seg_a, sensor.seg_d)):
            a, b = getattr(self, name_c), getattr(self, name_r)
            m = len(centers)
            if m > a.shape[1]:  # widen every row
                grow = m - a.shape[1]
                a = np.concatenate([a, np.full((self.n, grow, 2), FAR)], axis=1)
                b = np.concatenate([b, np.zeros((self.n, grow, *b.shape[2:]))], axis=1)
                setattr(self, name_c, a)
                setattr(self, name_r, b)
            a[k] = FAR
            b[k] = 0.0
            a[k, :m] = centers
            b[k, :m] = sizes
        self.n_circles[k], self.n_segments[k] = len(sensor.radii), len(sensor.seg_a)

    # ------------------------------------------------------------------ stepping
    def step(self, command: np.ndarray):
        """Advance every row one control step with the (n, 3, 2) actions ``command`` (validated,
        clipped to [-1, 1]). Returns (observations (n, 3, D) float32, rewards (n,),
        terminated (n,), truncated (n,), infos {key: (n,) array}) as ``TransportEnv.step``
        defines them."""
        applied = command
        noisy = np.flatnonzero(self.actuation_noise > 0.0)
        if noisy.size:
            applied = command.copy()
            for k in noisy.tolist():
                noise = self.actuation_noise[k] * self.noise_rngs[k].standard_normal((3, 2))
                applied[k] = np.clip(command[k] + noise, -1.0, 1.0)
        self.physics.step(applied * self.action_scale, self.velocity_mode)
        self.steps += 1
        rows = self._all
        self._derive(rows)
        distance, success = self._potential(rows)
        w = self.reward
        q = command * command
        effort_sum = q[:, 0, 0] + q[:, 0, 1] + q[:, 1, 0] + q[:, 1, 1] + q[:, 2, 0] + q[:, 2, 1]
        contacts = self.body_contacts()
        progress = w.progress * (self.distance - distance)
        bonus = np.where(success, w.success, 0.0)
        contact = -w.contact * contacts
        effort = -w.effort * effort_sum / 3.0
        total = 0.0 + progress + bonus + contact + effort  # left to right, as the terms are listed
        if self.per_robot:  # each robot: the team's progress and bonus, its own body's and the object's contact, its effort
            h = self.physics.hazards
            own = (h[:, 2:5] > 0).astype(float) + (h[:, 5:6] > 0)
            self.robot_rewards = (0.0 + progress + bonus)[:, None] - w.contact * own - w.effort * (q[:, :, 0] + q[:, :, 1])
        self.distance = distance
        truncated = (self.steps >= self.max_cycles) & ~success
        infos = {"is_success": success, "reward_progress": progress, "reward_success": bonus,
                 "reward_contact": contact, "reward_effort": effort, "reward_total": total,
                 "contacts": contacts, "collisions": self.physics.hazards[:, 1].copy()}
        return self.observations(), total, success, truncated, infos

    # ------------------------------------------------------------------ reading
    def body_contacts(self, k: int | None = None):
        """Bodies (robots and object, 0-4) touching an obstacle or wall now: an (n,) int64
        array, or row ``k``'s count as an int."""
        h = self.physics.hazards if k is None else self.physics.hazards[k:k + 1]
        counts = np.count_nonzero(h[:, 2:] > 0, axis=1)
        return counts if k is None else int(counts[0])

    def _derive(self, rows: np.ndarray) -> None:
        """The rows' poses, speeds and boundary points from the kernel's state (``physics.out``)."""
        if self._compiled is not None:
            self._compiled[0](self.physics.out, rows, self.shape_local, self.poses, self.cos, self.sin, self.v,
                              self.lateral, self.w, self.obj_pose, self.obj_vel, self.shape_world)
            return
        out = self.physics.out[rows]
        poses = out[:, :3, :3]
        c, s = np.cos(poses[..., 2]), np.sin(poses[..., 2])
        vx, vy = out[:, :3, 3], out[:, :3, 4]
        self.poses[rows] = poses
        self.cos[rows] = c
        self.sin[rows] = s
        self.v[rows] = vx * c + vy * s
        self.lateral[rows] = vy * c - vx * s
        self.w[rows] = out[:, :3, 5]
        obj = out[:, 3, :3]
        self.obj_pose[rows] = obj
        self.obj_vel[rows] = out[:, 3, 3:]
        cp, sp = np.cos(obj[:, 2])[:, None], np.sin(obj[:, 2])[:, None]
        lx, ly = self.shape_local[rows, :, 0], self.shape_local[rows, :, 1]
        self.shape_world[rows, :, 0] = (lx * cp - ly * sp) + obj[:, 0:1]
        self.shape_world[rows, :, 1] = (lx * sp + ly * cp) + obj[:, 1:2]

    def _potential(self, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The rows' progress potential ``distance`` [m] and whether they succeed: the
        centroid's distance to the goal, within ``tolerance``; for gathering rows the mean gap
        of the robots' discs to the object, every gap within ``APPROACH_TOLERANCE``."""
        distance = self._distances(rows)
        success = distance <= self.tolerance[rows]
        gathering = np.flatnonzero(self.gather[rows])
        if gathering.size:
            gaps = self._gaps(rows[gathering])
            distance[gathering] = gaps.mean(axis=1)
            success[gathering] = np.all(gaps <= APPROACH_TOLERANCE, axis=1)
        return distance, success

    def _distances(self, rows: np.ndarray) -> np.ndarray:
        return np.hypot(self.goal[rows, 0] - self.obj_pose[rows, 0], self.goal[rows, 1] - self.obj_pose[rows, 1])

    def observations(self, rows: np.ndarray | None = None) -> np.ndarray:
        """(len(rows), 3, D) float32 observations of ``rows`` (default all), with each world's
        observation noise, clipped to the Box (see ``TransportEnv``'s table)."""
        rows = self._all if rows is None else np.asarray(rows, dtype=np.int64)
        if self._compiled is not None:
            _, observe, ray_casts = self._compiled
            m = len(rows)
            poses = self.poses[rows]
            ranges = np.empty((m, 3, len(self.ray_offsets)))
            ray_casts(poses, rows, self.arena, self.circle_c, self.circle_r, self.n_circles, self.seg_a, self.seg_d,
                      self.n_segments, self.ray_offsets, self.radius, self.obs_params.ray_range, ranges)
            out = np.empty((m, 3, self._D))
            observe(rows, self.poses, self.cos, self.sin, self.v, self.w, self.obj_pose, self.obj_vel, self.shape_world,
                    self.goal, self.steps, self.max_cycles, self._layout_starts, ranges, out)
        else:
            out = self._observations_numpy(rows)
        obs = out.astype(np.float32)
        noise = self.observation_noise[rows]
        if (noise > 0.0).any():
            noisy = self.noisy_entries
            for i, k in enumerate(rows.tolist()):
                if noise[i] > 0.0:
                    obs[i][:, noisy] += noise[i] * self.noise_rngs[k].standard_normal((3, noisy.size))
        np.minimum(np.maximum(obs, self.obs_low, out=obs), self.obs_high, out=obs)  # = np.clip
        return obs

    def _observations_numpy(self, rows: np.ndarray) -> np.ndarray:
        """(len(rows), 3, D) float64 observations before noise and clipping (the NumPy form;
        ``compiled.observe`` is the compiled one)."""
        m, K, o = len(rows), self._K, self._index
        poses, c, s = self.poses[rows], self.cos[rows], self.sin[rows]
        obj, objv = self.obj_pose[rows], self.obj_vel[rows]
        v, w = self.v[rows], self.w[rows]
        # World-frame points and vectors that every robot sees in its own frame: row 0 object
        # centroid, rows 1..K shape points, row K+1 robot 0, ..., K+3 robot 2 (points); then the
        # object velocity and goal - centroid (vectors, not shifted).
        pts = np.empty((m, K + 6, 2))
        pts[:, 0] = obj[:, :2]
        pts[:, 1:K + 1] = self.shape_world[rows]
        pts[:, K + 1:K + 4] = poses[:, :, :2]
        pts[:, K + 4] = objv[:, :2]
        pts[:, K + 5] = self.goal[rows] - obj[:, :2]
        rel = pts[:, None, :, :] - poses[:, :, None, :2] * self._is_point  # (m, 3, M, 2)
        cc, ss = c[..., None], s[..., None]
        rx = cc * rel[..., 0] + ss * rel[..., 1]  # (m, 3, M) robot frame x
        ry = cc * rel[..., 1] - ss * rel[..., 0]
        out = np.empty((m, 3, self._D))
        out[..., o["role"]] = np.eye(3)
        out[..., 0] = v
        out[..., 1] = w
        out[..., 2] = rx[..., 0]
        out[..., 3] = ry[..., 0]
        rel_heading = obj[:, None, 2] - poses[..., 2]
        out[..., 4] = np.cos(rel_heading)
        out[..., 5] = np.sin(rel_heading)
        out[..., 6] = rx[..., K + 4]
        out[..., 7] = ry[..., K + 4]
        out[..., 8] = objv[:, None, 2]
        out[..., o["shape_x"]] = rx[..., 1:K + 1]
        out[..., o["shape_y"]] = ry[..., 1:K + 1]
        out[..., o["goal"]] = rx[..., K + 5]
        out[..., o["goal"] + 1] = ry[..., K + 5]
        # Other robots j = i+1, i+2 (mod 3), each x, y, cos, sin, v, omega.
        j, r3 = self._others, self._rows3
        dth = poses[:, j, 2] - poses[:, r3, 2]
        base = o["others"]
        out[..., base:base + 12:6] = rx[:, r3, K + 1 + j]
        out[..., base + 1:base + 12:6] = ry[:, r3, K + 1 + j]
        out[..., base + 2:base + 12:6] = np.cos(dth)
        out[..., base + 3:base + 12:6] = np.sin(dth)
        out[..., base + 4:base + 12:6] = v[:, j]
        out[..., base + 5:base + 12:6] = w[:, j]
        out[..., o["ranges"]] = self._ranges_numpy(rows, poses)
        out[..., -1] = np.minimum(self.steps[rows] / self.max_cycles, 1.0)[:, None]
        return out

    def _ranges_numpy(self, rows: np.ndarray, poses: np.ndarray) -> np.ndarray:
        """Free range (m, 3, n_rays) [m] from each robot's body edge to the nearest wall or
        obstacle, clipped to [0, ray_range] (``observation.RangeSensor``'s geometry, over rows).
        The NumPy form; where the numba kernel runs, ``compiled.ranges`` (bitwise equal, tested)."""
        ang = poses[..., 2:3] + self.ray_offsets  # (m, 3, R)
        dx, dy = np.cos(ang), np.sin(ang)
        x, y = poses[..., 0:1], poses[..., 1:2]  # (m, 3, 1)
        width, height = self.arena[rows, 0][:, None, None], self.arena[rows, 1][:, None, None]
        with np.errstate(divide="ignore", invalid="ignore"):
            # Walls (robots are inside the arena, so both numerators are >= 0; 0/0 -> nan is
            # ignored by fmin, x/0 -> inf is "no hit").
            t = np.fmin(np.where(dx > 0, width - x, x) / np.abs(dx), np.where(dy > 0, height - y, y) / np.abs(dy))
            if self.circle_r.shape[1]:
                # |p + t d - c| = rho: t = -b - sqrt(b^2 - cc), b = d.(p - c), cc = |p - c|^2 - rho^2
                centers, radii = self.circle_c[rows], self.circle_r[rows]
                px = x - centers[:, None, :, 0]  # (m, 3, C)
                py = y - centers[:, None, :, 1]
                b = dx[..., None] * px[:, :, None, :] + dy[..., None] * py[:, :, None, :]  # (m, 3, R, C)
                cc = (px * px + py * py - radii[:, None, :] ** 2)[:, :, None, :]
                tc = -b - np.sqrt(b * b - cc)  # nan where the ray's line misses the disc
                tc = np.where(cc <= 0, 0.0, np.where(tc >= 0, tc, np.inf))
                t = np.fmin(t, tc.min(axis=-1))
            if self.seg_a.shape[1]:
                # p + t d = a + u e with 0 <= u <= 1 and t >= 0 (Cramer's rule).
                seg_a, seg_d = self.seg_a[rows], self.seg_d[rows]
                ax = (seg_a[:, None, :, 0] - x)[:, :, None, :]  # (m, 3, 1, S)
                ay = (seg_a[:, None, :, 1] - y)[:, :, None, :]
                ex, ey = seg_d[:, None, None, :, 0], seg_d[:, None, None, :, 1]
                ddx, ddy = dx[..., None], dy[..., None]
                den = ddx * ey - ddy * ex  # (m, 3, R, S)
                ts = (ax * ey - ay * ex) / den
                us = (ax * ddy - ay * ddx) / den
                ts = np.where((ts >= 0) & (us >= 0) & (us <= 1), ts, np.inf)
                t = np.fmin(t, ts.min(axis=-1))
        t -= self.radius
        return np.minimum(np.maximum(t, 0.0, out=t), self.obs_params.ray_range, out=t)  # = np.clip

    def states(self, rows: np.ndarray | None = None) -> np.ndarray:
        """(len(rows), state_dim) float32 global states (``TransportEnv.state``'s layout)."""
        rows = self._all if rows is None else np.asarray(rows)
        m = len(rows)
        c, s = self.cos[rows], self.sin[rows]
        poses, obj = self.poses[rows], self.obj_pose[rows]
        robots = np.stack([poses[..., 0], poses[..., 1], c, s, self.v[rows], self.w[rows]], axis=2).reshape(m, 18)
        objects = np.concatenate([obj[:, :2], np.cos(obj[:, 2:3]), np.sin(obj[:, 2:3]), self.obj_vel[rows]], axis=1)
        time = np.minimum(self.steps[rows] / self.max_cycles, 1.0)[:, None]
        state = np.concatenate([robots, objects, self.shape_world[rows].reshape(m, -1), self.goal[rows], time], axis=1)
        L = self.state_layout
        return np.clip(state.astype(np.float32), L.low, L.high)
