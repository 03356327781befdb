"""Property-based robustness: random overrides, option values and file contents, for every
subcommand. Each call either runs (on tiny settings) or exits 2 with one line on stderr;
never a traceback, never a hang. `replicate` may also exit 1 (a stage out of its time
budget) with its one-line report.

Examples per test: 12 (the `ci` profile, drawn from a fixed seed so that CI runs the
same ones every time and `make test` stays within minutes); `make fuzz` runs 100 a test
(`HYPOTHESIS_PROFILE=fuzz`), `HYPOTHESIS_PROFILE=thorough` 300. The suite found two
bugs on its way in: a comparison whose runs all ended off the cycle crashed the table,
and `--modules 6511` tried to allocate 150 GB; its first 100-a-test run found four more
(`brain.hidden`, `signal.servos`, `evolve.population` at 1e9; `camera.mount_height` far
below the floor, which rendered for ever; `brain.hidden=1149` under Levenberg–Marquardt,
whose weights × weights matrix took 23 GB before the kernel killed the worker). Later runs
found `signal.train_periods` near its bound under Levenberg–Marquardt (its residuals ×
weights Jacobian; another worker killed, found again under the memory ceiling below) and
`signal.dt=1.3e8` (a log time past 64 bits).

An accepted draw that asks for real work (`evolve.generations=66678`) is valid: past
`CPU_ALLOWANCE_S` of its own CPU time it is stopped and counted as accepted (Hypothesis's
statistics list it as the event "accepted, still running"), so one long draw cannot hold
up the run.
"""

from __future__ import annotations

import functools
import os
import resource
import signal

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from selfrep_cli.cli.app import main
from selfrep_cli.cli.hydra_bridge import config_dir
from selfrep_cli.config import schema

settings.register_profile(
    "ci",
    max_examples=12,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
settings.register_profile(
    "fuzz",
    max_examples=100,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
settings.register_profile(
    "thorough",
    max_examples=300,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


def leaf_keys(config_name: str) -> list[str]:
    from hydra import compose, initialize_config_dir
    from omegaconf import DictConfig, ListConfig

    schema.register()
    with initialize_config_dir(version_base="1.3", config_dir=str(config_dir())):
        cfg = compose(config_name)

    def walk(node, prefix: str) -> list[str]:
        keys = []
        for key, value in node.items_ex(resolve=False):
            name = f"{prefix}{key}"
            if isinstance(value, DictConfig):
                keys += walk(value, name + ".")
            elif (
                not isinstance(value, ListConfig)
                or not len(value)
                or not isinstance(value[0], DictConfig)
            ):
                keys.append(name)
        return keys

    return walk(cfg, "")


VALUES = st.one_of(
    st.integers(-(10**9), 10**9).map(str),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.sampled_from(["nan", "inf", "-inf", "true", "false", "null", "[]", "[1,2]", "{}", "''"]),
    st.text(alphabet=st.characters(min_codepoint=32, max_codepoint=126), max_size=12),
)


CPU_ALLOWANCE_S = 20.0
MEMORY_ALLOWANCE_BYTES = 6 * 2**30  # address space a draw may add: past it, MemoryError


def _address_space() -> int:
    with open("/proc/self/statm") as statm:
        return int(statm.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")


class _StillRunning(BaseException):
    """Raised in the job by the CPU timer: it had been accepted and was working."""


def _stop(signum, frame) -> None:
    raise _StillRunning


def check(capsys, args: list[str], allowed: tuple[int, ...] = (0, 2)) -> None:
    # CPU time (SIGVTALRM), so pytest-timeout's wall-clock SIGALRM stays its own.
    previous = signal.signal(signal.SIGVTALRM, _stop)
    signal.setitimer(signal.ITIMER_VIRTUAL, CPU_ALLOWANCE_S)
    # A draw that asks for tens of GB would have the kernel kill the whole worker, and
    # the draw with it; under a ceiling it fails here, as a falsifying example.
    limits = resource.getrlimit(resource.RLIMIT_AS)
    resource.setrlimit(resource.RLIMIT_AS, (_address_space() + MEMORY_ALLOWANCE_BYTES, limits[1]))
    try:
        code = main(args)
    except _StillRunning:
        capsys.readouterr()
        event("accepted, still running")
        return
    finally:
        resource.setrlimit(resource.RLIMIT_AS, limits)
        signal.setitimer(signal.ITIMER_VIRTUAL, 0)
        signal.signal(signal.SIGVTALRM, previous)
    _, err = capsys.readouterr()
    assert code in allowed, (args, code, err)
    assert "Traceback" not in err, (args, err)
    if code in (1, 2):
        assert len(err.strip().splitlines()) == 1, (args, err)
        assert err.startswith("selfrep: "), err


# Tiny settings per command: accepted draws run in about a second.
TINY = {
    "train-cpg": ("train_cpg", ["debug=tiny"]),
    "manoeuvre": (
        "manoeuvre",
        ["debug=tiny", "iterations=5", "camera_rate_hz=0", "genome_attempts=1"],
    ),
    "evolve": ("evolve", ["debug=evolve", "evolve.backend=serial", "iterations=5"]),
    "compare-lrn-mlp": (
        "compare_lrn_mlp",
        [
            "compare.seeds=1",
            "compare.datasets=[single]",
            "compare.networks=[mlp]",
            "compare.physics=false",
            "train.epochs=3",
            "freerun.periods=3",
        ],
    ),
    "train-vision": (
        "train_vision",
        ["vision.scenes_per_class=4", "camera.width=16", "camera.height=16"],
    ),
}


@functools.cache
def _keys(name: str) -> tuple[str, ...]:
    return (*leaf_keys(TINY[name][0]), "nokey", "brain.nokey", "+x")


# @given sits on the test itself (under parametrize), so that --hypothesis-show-statistics
# reports every command's draws and events.
@pytest.mark.parametrize("command", sorted(TINY))
@given(data=st.data())
def test_random_overrides_never_raise(command, capsys, tmp_path_factory, data):
    key = data.draw(st.sampled_from(_keys(command)), label="key")
    value = data.draw(VALUES, label="value")
    out = tmp_path_factory.mktemp("h") / "run"
    check(capsys, [command, "--out", str(out), *TINY[command][1], f"{key}={value}"])


OPTIONS = {
    "train-cpg": ["--seed"],
    "manoeuvre": ["--seed", "--iterations", "--modules", "--behaviour"],
    "evolve": ["--seed", "--generations", "--behaviour", "--modules"],
    "replicate": ["--stages", "--generations", "--seed"],
}


@pytest.mark.parametrize("command", sorted(OPTIONS))
@given(data=st.data())
def test_random_option_values_never_raise(command, capsys, tmp_path_factory, data):
    option = data.draw(st.sampled_from(OPTIONS[command]), label="option")
    value = data.draw(VALUES, label="value")
    out = tmp_path_factory.mktemp("h") / "run"
    tiny = TINY.get(command, ("", []))[1]
    if command == "replicate":  # an accepted draw must not start a whole replication
        tiny = ["sensing=oracle", "replication.stage_budget_s=0.5", "genomes=/nonexistent"]
    check(capsys, [command, "--out", str(out), option, value, *tiny], (0, 1, 2))


@given(content=st.one_of(st.binary(max_size=200), st.text(max_size=200)))
def test_random_genome_and_classifier_files_are_refused_in_one_line(
    capsys, tmp_path_factory, content
):
    folder = tmp_path_factory.mktemp("f")
    path = folder / "file.json"
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content)
    check(capsys, ["manoeuvre", "--genome", str(path), "--out", str(folder / "m"), "debug=tiny"])
    check(capsys, ["replicate", "--classifier", str(path), "--out", str(folder / "r")])
    check(capsys, ["evaluate", str(path), "--out", str(folder / "e")])
    subnets = folder / "subnets"
    subnets.mkdir()
    (subnets / "forward-2.json").write_bytes(path.read_bytes())
    check(capsys, ["replicate", "--genomes", str(subnets), "--out", str(folder / "g")])


def test_evaluate_with_random_paths(capsys, tmp_path):
    @given(name=st.text(alphabet="abc/._-", min_size=1, max_size=10))
    def run(name: str) -> None:
        check(capsys, ["evaluate", str(tmp_path / name), "--out", str(tmp_path / "out" / name)])

    run()
