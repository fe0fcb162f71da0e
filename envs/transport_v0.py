"""transport_v0 was retired: its physics let static friction creep and traction slip, and had no
motor curve. Use ``envs.transport_v1`` (same API; see the Version History of
``envs.transport.env.TransportEnv``). Results from v0 and v1 are not comparable."""

raise ImportError(
    "envs.transport_v0 was retired when the physics changed (round 3: static friction, traction, motor "
    "curve, limit-surface friction, contact coefficient, velocity servo); use `from envs import transport_v1`, "
    "which has the same API. Results from v0 and v1 are not comparable."
)
