"""The one exception type that means "the user asked for something we cannot do".

Every room raises `UserError` for bad input (a value out of range, a missing or corrupt
file); the CLI turns it into one line on stderr and exit status 2. Anything else that
escapes is a bug and keeps its traceback.
"""


class UserError(Exception):
    """Bad input from the user: an option, override, value or file. Message is one line."""


class RunFailed(Exception):
    """A run that did its work and wrote its outputs, but did not reach its end (a
    replication stage out of time). The CLI prints the one-line reason, exit status 1."""


# The optional features and the extra that installs each (pyproject's optional-dependencies).
EXTRAS = {
    "ray": "evolve.backend=ray (Ray)",
    "cluster": "hydra/launcher=submitit_local or submitit_slurm (hydra-submitit-launcher)",
    "rl": "selfrep_cli.envs (Gymnasium and PettingZoo)",
}


def missing_extra(extra: str) -> str:
    """The one line that names what an optional feature needs: the same for every one."""
    return f"{EXTRAS[extra]} needs the [{extra}] extra: pip install -e '.[{extra}]'"
