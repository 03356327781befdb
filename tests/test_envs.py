"""The Gymnasium and PettingZoo faces of the Scene pass their libraries' own checks."""

from __future__ import annotations

import math

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium", reason="make test installs the [rl] extra")
pytest.importorskip("pettingzoo", reason="make test installs the [rl] extra")


def _episode(env, seed: int):
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(seed)
    rewards = []
    while True:
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        rewards.append(reward)
        if terminated or truncated:
            return np.array(rewards), info, obs


def test_the_manoeuvre_env_passes_gymnasiums_checker_and_repeats_itself():
    from gymnasium.utils.env_checker import check_env

    import selfrep_cli.envs  # noqa: F401 (registers selfrep/Manoeuvre-v0)

    env = gym.make("selfrep/Manoeuvre-v0", modules=4, behaviour="anticlockwise", iterations=15)
    check_env(env.unwrapped)
    first, info, last_obs = _episode(env, seed=7)
    again, info_again, last_again = _episode(env, seed=7)
    assert len(first) == 15  # truncated at `iterations`
    assert np.array_equal(first, again) and np.array_equal(last_obs, last_again)
    assert info["fitness"] == info_again["fitness"]
    env.close()


def test_walking_forward_is_rewarded_and_standing_still_is_not():
    from selfrep_cli.envs.manoeuvre import ManoeuvreEnv

    env = ManoeuvreEnv(modules=4, behaviour="forward", iterations=60)
    env.reset(seed=0)
    omega = 2 * math.pi / 24
    walked = 0.0
    for t in range(60):  # a travelling wave, head first (servo 0 leads)
        action = [0.4 * math.sin(omega * t - 2 * math.pi * k / 3) for k in range(3)]
        walked += env.step(np.array(action, dtype=np.float32))[1]
    env.reset(seed=0)
    still = sum(env.step(np.zeros(3, dtype=np.float32))[1] for _ in range(60))
    env.close()
    assert abs(still) < 0.005
    assert abs(walked) > 0.05


def test_the_colony_passes_the_parallel_api_test_and_fission_makes_two_agents():
    from pettingzoo.test import parallel_api_test

    from selfrep_cli.envs import colony_v0
    from selfrep_cli.world.factory import DispenserSpec

    ahead = (DispenserSpec(0.3, 0.0, yaw=math.pi / 2),)  # one dock from fission
    env = colony_v0.parallel_env(
        generations=2, max_steps=30, start_modules=5, dispensers=ahead, eye="camera"
    )
    parallel_api_test(env, num_cycles=30)
    env.reset(seed=0)
    # An agent that has not looked yet (a half of a fission, born between snapshots)
    # still observes how many modules its body has.
    [organism] = env.scene.organisms
    organism.mind.policy.joint_angles = None
    assert env._observe(organism)[4] == 5
    ended, appeared = set(), set()
    while env.agents:
        _, _, terminations, _, _ = env.step({a: 1 for a in env.agents})  # forward
        ended |= {a for a, t in terminations.items() if t}
        appeared |= set(env.agents)
    assert "o1" in ended and {"o1.1", "o1.2"} <= appeared
    assert set(env.possible_agents) >= {"o1", "o1.1", "o1.2", "o1.1.1", "o1.2.2"}
    history = env.history()  # the episode as selfrep replicate reports a colony
    assert history.lineage()["o1.2"]["parent"] == "o1" and len(history.splits) >= 1
    assert history.population()[1][-1] == 1 + len(history.splits)
    env.close()


def test_colony_agents_that_ended_stay_ended():
    """Truncated at `max_steps`, the organisms still in the scene are no agents any more: a
    step after that returns nothing for them (PettingZoo: no agent is given an observation
    after it ended)."""
    from selfrep_cli.envs import colony_v0

    env = colony_v0.parallel_env(generations=1, max_steps=2, eye="oracle")
    env.reset(seed=0)
    for _ in range(2):
        _, _, _, truncations, _ = env.step({a: 1 for a in env.agents})
    assert truncations == {"o1": True} and env.agents == []
    assert env.step({}) == ({}, {}, {}, {}, {})
    env.close()


def test_an_outside_policy_drives_the_colony_by_what_its_camera_sees():
    """The scripted agent (envs/scripted.py: turn until its camera sees a module, then walk
    at it) docks the one ahead and to its left, and its observations are its camera's: the
    module seen, its bearing and apparent size, from the organism's own snapshots."""
    from selfrep_cli.envs import colony_v0
    from selfrep_cli.envs.scripted import camera_homing
    from selfrep_cli.world.factory import DispenserSpec

    spare = (DispenserSpec(0.6, 0.25, yaw=math.pi / 2),)
    env = colony_v0.parallel_env(generations=1, max_steps=120, dispensers=spare, eye="camera")
    observations, _ = env.reset(seed=0)
    seen_any, rewards = False, 0.0
    while env.agents and "o1" in env.agents:
        seen_any |= bool(observations["o1"][0])
        observations, reward, _, _, infos = env.step({"o1": camera_homing(observations["o1"])})
        rewards += reward.get("o1", 0.0)
        if infos["o1"]["modules"] == 4:
            break
    env.close()
    assert seen_any and rewards >= 1.0, "the agent saw the module and docked it"


def test_the_organisms_own_rules_grow_the_colony_from_outside_by_its_camera():
    """`ReplicationAgent` runs replication's scan-and-home rules on nothing but the env's
    observations: in the world laid out for two generations, with the camera eye and the
    shipped library, the one organism becomes four, every agent's reward counted."""
    from selfrep_cli.brain.library import shipped_library
    from selfrep_cli.envs import colony_v0
    from selfrep_cli.envs.scripted import ReplicationAgent

    env = colony_v0.parallel_env(
        generations=2, max_steps=900, eye="camera", library=shipped_library()
    )
    observations, _ = env.reset(seed=0)
    agent = ReplicationAgent()
    steps, agent_steps, rewards = 0, 0, 0.0
    while env.agents:
        live = {a: observations[a] for a in env.agents}
        agent_steps += len(live)
        observations, reward, _, truncations, _ = env.step(agent.actions(live, steps * env.look_s))
        assert not any(truncations.values()), "the colony grew within its steps"
        rewards += sum(reward.values())
        steps += 1
    organisms = env.history().population()[1][-1]
    env.close()
    assert organisms == 4
    assert rewards == 3 * 3 + 3, "three replications: three docks and a fission each"
    # The last generation's halves rest the moment they are born: never agents.
    assert set(agent.memories) == {"o1", "o1.1", "o1.2"}
    assert 0 < agent.looks < agent_steps, "it looks on its own schedule, not every step"


def test_the_colony_lays_out_a_world_for_six_generations():
    """Without a list of dispensers the env lays out the world replicate does for the
    generations asked: stock for 63 replications, and a name for every one of the 127."""
    from selfrep_cli.envs import colony_v0
    from selfrep_cli.world.layouts import modules_needed

    env = colony_v0.parallel_env(generations=6, max_steps=3, eye="oracle")
    env.reset(seed=3)
    factory = env.scene.rules.factory
    assert len(env.possible_agents) == 127
    assert factory.remaining >= modules_needed(6) == 3 * 63
    while env.agents:
        env.step({a: 1 for a in env.agents})
    env.close()
