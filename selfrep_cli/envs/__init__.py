"""Gymnasium and PettingZoo faces of the Scene (the `[rl]` extra: pip install -e '.[rl]').

`import selfrep_cli.envs` registers `selfrep/Manoeuvre-v0` (one organism; keyword
arguments `modules`, `behaviour`, `iterations`, `camera`); `selfrep_cli.envs.colony_v0.
parallel_env(...)` is the replication Scene as a PettingZoo ParallelEnv.
"""

try:
    import gymnasium
except ImportError:  # pragma: no cover - the message is the point
    from selfrep_cli.errors import missing_extra

    raise ImportError(missing_extra("rl")) from None

ENV_ID = "selfrep/Manoeuvre-v0"

if ENV_ID not in gymnasium.registry:
    gymnasium.register(ENV_ID, entry_point="selfrep_cli.envs.manoeuvre:ManoeuvreEnv")

__all__ = ["ENV_ID"]
