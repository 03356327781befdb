"""Shared fixtures: run the real `selfrep` entry point in-process on tiny configs."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from selfrep_cli.cli.app import main


@pytest.fixture
def selfrep(capsys: pytest.CaptureFixture[str]) -> Callable[..., tuple[int, str, str]]:
    """Call `selfrep ARGS...` in-process; returns (exit status, stdout, stderr)."""

    def run(*args: str) -> tuple[int, str, str]:
        code = main(list(args))
        out, err = capsys.readouterr()
        return code, out, err

    return run


@pytest.fixture(scope="session")
def tiny_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One tiny train-cpg run shared by the tests that only read its outputs."""
    out = tmp_path_factory.mktemp("tiny") / "run"
    assert main(["train-cpg", "--out", str(out), "--seed", "3", "debug=tiny"]) == 0
    return out


# Tests over a few seconds on this 2-core machine (measured with `pytest --durations=0`):
# `make test` runs them, `make test-fast` (-m "not slow") does not. Whole modules that run
# physics end to end, and single tests elsewhere.
SLOW_MODULES = {"test_replicate", "test_robustness", "test_evolve", "test_envs"}
SLOW_TESTS = {
    "test_free_run_feeds_outputs_back_from_the_seed_window",
    "test_gradient_methods_also_learn",
    "test_lm_lowers_the_training_mse_a_hundredfold_on_the_default_wave",
    "test_a_tiny_comparison_has_every_row",
    "test_bad_comparison_values_are_one_line_and_exit_2",
    "test_the_lrn_jacobian_is_what_autodiff_says",
    "test_bad_paths_are_one_line_and_exit_2_and_others_still_count",
    "test_metres_and_degrees_are_recomputed_from_the_pose_channel",
    "test_the_report_reads_the_real_runs_of_other_commands",
    "test_the_same_experiment_twice_counts_once",
    "test_verdicts_follow_the_numbers",
    "test_a_genome_trained_for_another_body_is_refused",
    "test_a_sweep_gathers_its_runs_into_one_table_and_figure",
    "test_forward_moves_the_four_module_body_head_first",
    "test_genomes_that_contradict_the_manoeuvre_are_refused",
    "test_the_same_seed_gives_the_same_path",
    "test_a_sweep_writes_one_directory_per_seed",
    "test_overrides_shape_the_run",
    "test_same_seed_gives_the_same_numbers",
    "test_sigint_during_training_leaves_a_readable_log",
}


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    for item in items:
        module = item.module.__name__.rsplit(".", 1)[-1]
        if module in SLOW_MODULES or item.originalname in SLOW_TESTS:
            item.add_marker(pytest.mark.slow)


@pytest.fixture(autouse=True, scope="session")
def _own_artefact_cache(tmp_path_factory: pytest.TempPathFactory):
    """The tests keep trained artefacts in a cache of their own, not the repo's runs/."""
    import os

    os.environ["SELFREP_CACHE"] = str(tmp_path_factory.mktemp("cache"))
    yield
