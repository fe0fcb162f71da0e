"""PettingZoo's own conformance checks on every built-in scenario and both action modes."""

from __future__ import annotations

import functools
import types
import warnings

import numpy as np
import pytest

with warnings.catch_warnings():  # pettingzoo.test imports deprecated classic envs
    warnings.simplefilter("ignore", DeprecationWarning)
    from pettingzoo.test import api_test, max_cycles_test, parallel_api_test, parallel_seed_test, render_test

from envs import transport_v1
from tests.conftest import ACTION_MODES, BUILTIN_SCENARIOS

CASES = [(s, m) for s in BUILTIN_SCENARIOS for m in ACTION_MODES]


@pytest.mark.parametrize("scenario,mode", CASES)
def test_parallel_api(scenario, mode):
    parallel_api_test(transport_v1.parallel_env(scenario=scenario, action_mode=mode), num_cycles=300)


@pytest.mark.parametrize("scenario,mode", CASES)
def test_parallel_seed(scenario, mode):
    parallel_seed_test(functools.partial(transport_v1.parallel_env, scenario=scenario, action_mode=mode))


@pytest.mark.parametrize("scenario,mode", CASES)
def test_aec_api(scenario, mode):
    api_test(transport_v1.env(scenario=scenario, action_mode=mode), num_cycles=100)


@pytest.mark.parametrize("scenario,mode", CASES)
def test_max_cycles(scenario, mode):
    module = types.SimpleNamespace(
        parallel_env=functools.partial(transport_v1.parallel_env, scenario=scenario, action_mode=mode),
        env=functools.partial(transport_v1.env, scenario=scenario, action_mode=mode),
    )
    max_cycles_test(module)


@pytest.mark.slow
@pytest.mark.parametrize("scenario", BUILTIN_SCENARIOS)
def test_render(scenario):
    def not_blank(image):
        # Something beyond the background was drawn: at least robots, object and goal colours.
        return len(np.unique(image.reshape(-1, 3), axis=0)) >= 5

    render_test(functools.partial(transport_v1.env, scenario=scenario), custom_tests={"rgb_array": not_blank})


def test_the_retired_v0_names_its_successor():
    with pytest.raises(ImportError, match="transport_v1"):
        import envs.transport_v0  # noqa: F401


def test_metadata_and_factories():
    par = transport_v1.parallel_env()
    assert par.metadata["name"] == "transport_v1"
    assert par.metadata["render_modes"] == ["human", "rgb_array"]
    assert par.metadata["is_parallelizable"] is True
    assert par.metadata["render_fps"] == 10
    assert isinstance(transport_v1.raw_env(), transport_v1.TransportEnv)
    aec = transport_v1.env()
    assert isinstance(aec.unwrapped, transport_v1.TransportEnv)
    assert par.possible_agents == ["robot_0", "robot_1", "robot_2"]
    # Identical spaces for every agent (one shared policy; SuperSuit needs this).
    for a in par.possible_agents:
        assert par.observation_space(a) == par.observation_space("robot_0")
        assert par.action_space(a) == par.action_space("robot_0")
    assert par.observation_space("robot_0").shape == (par.observation_layout.size,)


def test_unknown_keyword_rejected():
    with pytest.raises(TypeError, match="colour"):
        transport_v1.parallel_env(colour="red")
    with pytest.raises(ValueError, match="action_mode"):
        transport_v1.parallel_env(action_mode="thrust")
    with pytest.raises(ValueError, match="render_mode"):
        transport_v1.parallel_env(render_mode="ansi")
    with pytest.raises(ValueError, match="max_cycles"):
        transport_v1.parallel_env(max_cycles=0)
    with pytest.raises(ValueError, match="max_cycles"):
        transport_v1.parallel_env(max_cycles=True)
