"""The PettingZoo colony driven to G generations by a scripted camera policy.

    .venv/bin/python -m bench.colony_env_run --generations 6 --seed 0 [--shipped]
        [--policy replication|homing]

Every live agent's manoeuvre comes from its own observation each step (the head camera
with the classifier replicate trains, and the lamp): `--policy replication` (the default)
runs the organisms' own scan-and-home rules from outside (`envs.scripted.ReplicationAgent`),
`--policy homing` the simplest rule (`envs.scripted.camera_homing`). The world is the one
replicate lays out for the generations asked. Prints one line: organisms at the end (of
2^G), env steps, simulated and wall seconds. With --shipped the agents' networks are
replicate's default, the shipped library (selfrep_cli/genomes/evolved, one per stage body);
without, the env's ideal-CPG sub-networks. Exit 0 when the colony reached 2^G, 1 when
not, 2 on bad input.
"""

from __future__ import annotations

import argparse
import sys
import time


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m bench.colony_env_run")
    parser.add_argument("--generations", type=int, default=3)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--shipped", action="store_true")
    parser.add_argument("--max-steps", type=int, default=6000)
    parser.add_argument("--policy", choices=("replication", "homing"), default="replication")
    args = parser.parse_args(argv)
    if not 1 <= args.generations <= 7:
        print("error: --generations must be 1 to 7", file=sys.stderr)
        return 2
    from selfrep_cli.brain.library import shipped_library
    from selfrep_cli.envs import colony_v0
    from selfrep_cli.envs.scripted import ReplicationAgent, camera_homing

    library = shipped_library() if args.shipped else None
    began = time.perf_counter()
    env = colony_v0.parallel_env(
        generations=args.generations, max_steps=args.max_steps, eye="camera", library=library
    )
    observations, _ = env.reset(seed=args.seed)
    agent = ReplicationAgent()
    steps = 0
    while env.agents:
        live = {a: observations[a] for a in env.agents}
        if args.policy == "replication":
            actions = agent.actions(live, steps * env.look_s)
        else:
            actions = {a: camera_homing(o) for a, o in live.items()}
        observations, *_ = env.step(actions)
        steps += 1
    history = env.history()
    simulated = env.scene.time_s
    env.close()
    organisms = history.population()[1][-1]
    goal = 2**args.generations
    print(
        f"generations {args.generations} seed {args.seed}: {organisms} of {goal} organisms, "
        f"{steps} steps, {simulated:.0f} s simulated, {time.perf_counter() - began:.0f} s wall"
    )
    return 0 if organisms == goal else 1


if __name__ == "__main__":
    sys.exit(main())
