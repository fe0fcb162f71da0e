"""A short soak of random actions over random scenarios (the full 10^6-step one is
``python -m benchmarks.soak``): finite, shallow, inside the arena, and within the paper's
speed limits in velocity mode."""

from __future__ import annotations

import pytest

from benchmarks.soak import soak
from envs.transport.params import PAPER_ROBOT


@pytest.mark.slow
@pytest.mark.parametrize("action_mode", ["torque", "velocity"])
def test_random_steps_stay_finite_shallow_and_inside(action_mode):
    result = soak(action_mode, steps=6000, seed=7, max_cycles=300)
    assert result["episodes"] == 20  # 20 random scenarios
    assert result["non_finite_steps"] == 0 and result["exit_steps"] == 0
    assert result["max_penetration_m"] < 0.02
    if action_mode == "velocity":
        assert result["max_free_forward_speed_over_v_max"] <= 1.02 and result["max_free_yaw_rate_over_omega_max"] <= 1.02
    else:  # fast robots hit things here (velocity mode's rarely touch anything in 6000 steps)
        assert result["max_penetration_m"] > 0.0
        assert result["max_free_forward_speed_m_s"] <= PAPER_ROBOT.top_speed * 1.001
