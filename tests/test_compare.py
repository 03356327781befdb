"""The baselines (MLP, LRN with trainbr) and `selfrep compare-lrn-mlp` on a tiny budget."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import torch
from mcap.reader import make_reader
from torch.func import functional_call, jacfwd

from selfrep_cli.brain import (
    FocusedTDNN,
    FtdnnTopology,
    Genome,
    LayeredRecurrent,
    LrnTopology,
    MinMaxScaling,
    TrainSettings,
    load_genome,
    train_network,
)
from selfrep_cli.brain.training import BayesianState
from selfrep_cli.record import topic_counts
from selfrep_cli.signals import WaveSpec, generate


def sequence_data(servos: int = 2):
    wave = generate(WaveSpec(servos=servos), 97)
    scaling = MinMaxScaling.fit(wave)
    scaled = torch.as_tensor(scaling.scale(wave))
    return wave, scaling, scaled[:-1], scaled[1:]


def objective(model, x, y, alpha, beta) -> float:
    with torch.no_grad():
        err = (model(x) - y).reshape(-1)
        w = torch.cat([p.reshape(-1) for p in model.parameters()])
        return float(beta * err @ err + alpha * w @ w)


def test_the_trainbr_step_lowers_the_regularised_objective_and_keeps_alpha_beta_positive():
    torch.manual_seed(0)
    _, _, x, y = sequence_data()
    model = LayeredRecurrent(LrnTopology(servos=2)).double()
    state = BayesianState(alpha=0.01, beta=1.0)
    before = objective(model, x, y, 0.01, 1.0)
    train_network(model, (x, y), None, TrainSettings(method="br", epochs=1), bayes=state)
    assert objective(model, x, y, 0.01, 1.0) < before
    train_network(model, (x, y), None, TrainSettings(method="br", epochs=10), bayes=state)
    assert state.alpha > 0 and state.beta > 0 and 0 < state.gamma <= 106


def test_the_lrn_jacobian_is_what_autodiff_says():
    torch.manual_seed(1)
    _, _, x, _ = sequence_data()
    model = LayeredRecurrent(LrnTopology(servos=2, hidden=4)).double()
    names = [n for n, _ in model.named_parameters()]
    shapes = [p.shape for p in model.parameters()]
    sizes = [p.numel() for p in model.parameters()]
    theta = torch.cat([p.detach().reshape(-1) for p in model.parameters()])

    def outputs(t: torch.Tensor) -> torch.Tensor:
        params = {
            n: q.view(s) for n, q, s in zip(names, torch.split(t, sizes), shapes, strict=True)
        }
        return functional_call(model, params, (x,)).reshape(-1)

    torch.testing.assert_close(model.jacobian(theta, x), jacfwd(outputs)(theta))


@pytest.mark.parametrize("kind", ["ftdnn", "mlp", "lrn"])
def test_every_network_round_trips_through_the_genome_file(tmp_path, kind):
    torch.manual_seed(2)
    wave, scaling, x, _ = sequence_data()
    if kind == "lrn":
        model = LayeredRecurrent(LrnTopology(servos=2)).double()
    else:
        model = FocusedTDNN(FtdnnTopology(servos=2, delays=2 if kind == "ftdnn" else 0)).double()
    genome = Genome.from_model(model, scaling, 0.5, {"name": "t"}, {})
    assert genome.kind == kind
    genome.save(tmp_path / "g.json")
    loaded = load_genome(tmp_path / "g.json")
    assert loaded.kind == kind and loaded.topology == genome.topology
    if kind == "lrn":  # the stateful numpy form agrees with the torch sequence form
        brain = loaded.numpy_brain()
        stepped = np.array([brain(wave[t][:, None]) for t in range(len(x))])
        with torch.no_grad():
            whole = scaling.unscale(loaded.torch_model()(x).numpy())
        np.testing.assert_allclose(stepped, whole, atol=1e-9)


def test_a_tiny_comparison_has_every_row(selfrep, tmp_path: Path):
    out = tmp_path / "cmp"
    code, stdout, err = selfrep(
        "compare-lrn-mlp",
        "--out",
        str(out),
        "debug=tiny",
        "compare.seeds=2",
        "compare.lrn_epochs=2",
        "compare.physics_iterations=5",
        "compare.workers=1",
        "compare.datasets=[single,travelling3]",
    )
    assert code == 0, err
    table = pd.read_csv(out / "table.csv")
    assert sorted(zip(table["dataset"], table["network"], strict=True)) == sorted(
        (d, n) for d in ("single", "travelling3") for n in ("ftdnn", "mlp", "lrn")
    )
    assert (table["seeds"] == 2).all()
    runs = pd.read_csv(out / "runs.csv")
    assert len(runs) == 12
    assert runs[runs["dataset"] == "travelling3"]["distance_m"].notna().all()
    assert runs[runs["dataset"] == "single"]["distance_m"].isna().all()
    for name in ("traces_single.png", "traces_travelling3.png", "sustained_rate.png"):
        assert (out / "figures" / name).is_file()
    counts = topic_counts(out / "log.mcap")
    assert counts["/compare/result"] == 12 and counts["/compare/trace"] > 0
    with (out / "log.mcap").open("rb") as f:
        names = {a.name for a in make_reader(f).iter_attachments()}
    assert {"table.md", "runs.csv", "figures/sustained_rate.png"} <= names
    summary = json.loads((out / "summary.json").read_text())
    assert len(summary["rows"]) == 6 and "trained wave" in stdout


@pytest.mark.parametrize(
    "args, words",
    [
        (["compare.seeds=0"], "compare.seeds"),
        (["compare.datasets=[nosuch]"], "expected one of [single, travelling2"),
        (["compare.networks=[rnn]"], "expected one of [ftdnn, mlp, lrn]"),
        (["compare.networks=[]"], "at least one"),
    ],
)
def test_bad_comparison_values_are_one_line_and_exit_2(selfrep, tmp_path, monkeypatch, args, words):
    monkeypatch.chdir(tmp_path)
    code, _, err = selfrep("compare-lrn-mlp", *args)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and words in lines[0], err
