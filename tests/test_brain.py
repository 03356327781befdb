import numpy as np
import pytest
import torch

from selfrep_cli.brain import (
    FocusedTDNN,
    FtdnnTopology,
    Genome,
    MinMaxScaling,
    TrainSettings,
    free_run,
    load_genome,
    train_network,
)
from selfrep_cli.errors import UserError
from selfrep_cli.signals import WaveSpec, generate, tapped_delay_samples, wave_to_dict


def default_data(servos: int = 2):
    wave = generate(WaveSpec(servos=servos), 243)
    scaling = MinMaxScaling.fit(wave)
    taps, targets = tapped_delay_samples(wave, 2)
    x = torch.as_tensor(scaling.scale(taps, servo_axis=1))
    y = torch.as_tensor(scaling.scale(targets))
    return wave, scaling, x, y


def trained(method: str, epochs: int, seed: int = 0):
    torch.manual_seed(seed)
    wave, scaling, x, y = default_data()
    model = FocusedTDNN(FtdnnTopology(servos=2)).double()
    history = train_network(model, (x, y), None, TrainSettings(method=method, epochs=epochs))
    return model, scaling, history, wave


def test_lm_lowers_the_training_mse_a_hundredfold_on_the_default_wave():
    _, _, history, _ = trained("lm", 200)
    assert history[0].train_mse / history[-1].train_mse >= 100


@pytest.mark.parametrize("method", ["adam", "lbfgs"])
def test_gradient_methods_also_learn(method):
    _, _, history, _ = trained(method, 60)
    assert history[-1].train_mse < history[0].train_mse / 5


def test_genome_round_trips_and_numpy_matches_torch(tmp_path):
    model, scaling, _, wave = trained("lm", 20)
    genome = Genome.from_model(model, scaling, 0.5, {"name": "travelling"}, {"method": "lm"})
    path = tmp_path / "genome.json"
    genome.save(path)
    loaded = load_genome(path)
    for key, value in genome.weights.items():
        np.testing.assert_array_equal(loaded.weights[key], value)
    np.testing.assert_array_equal(loaded.scaling.lo, scaling.lo)

    taps, _ = tapped_delay_samples(wave, 2)
    numpy_out = np.array([loaded.numpy_brain()(t) for t in taps[:50]])
    with torch.no_grad():
        scaled = loaded.torch_model()(torch.as_tensor(scaling.scale(taps[:50], servo_axis=1)))
    torch_out = scaling.unscale(scaled.numpy())
    np.testing.assert_allclose(numpy_out, torch_out, atol=1e-6)


def test_free_run_feeds_outputs_back_from_the_seed_window():
    model, scaling, _, wave = trained("lm", 200)
    brain = Genome.from_model(model, scaling, 0.5, {}, {}).numpy_brain()
    run = free_run(brain, wave[:3], 100)
    np.testing.assert_array_equal(run[:3], wave[:3])
    np.testing.assert_allclose(run[3], brain(wave[:3][::-1].T))
    np.testing.assert_allclose(run[4], brain(run[1:4][::-1].T))


def test_constant_servo_keeps_unit_gain():
    scaling = MinMaxScaling.fit(np.array([[0.3, -0.4], [0.3, 0.4]]))
    np.testing.assert_allclose(scaling.scale(np.array([0.3, 0.0])), [0.0, 0.0])
    np.testing.assert_allclose(scaling.unscale(scaling.scale(np.array([0.25, 0.1]))), [0.25, 0.1])


@pytest.mark.parametrize(
    "content, word",
    [("{not json", "not readable JSON"), ('{"format": "other"}', "malformed")],
)
def test_bad_genome_files_are_user_errors(tmp_path, content, word):
    path = tmp_path / "g.json"
    path.write_text(content)
    with pytest.raises(UserError, match=word):
        load_genome(path)
    with pytest.raises(UserError, match="does not exist"):
        load_genome(tmp_path / "missing.json")


def test_a_composed_brain_is_its_sub_networks_side_by_side():
    from selfrep_cli.brain import ComposedBrain, plan_parts

    assert [plan_parts(n) for n in (2, 3, 4, 5, 6)] == [(2,), (3,), (2, 2), (3, 2), (3, 3)]
    torch.manual_seed(0)
    genomes = []
    for servos in (3, 2):
        signal = wave_to_dict(WaveSpec(servos=servos, lag=0))
        scaling = MinMaxScaling(lo=-0.4 * np.ones(servos), hi=0.4 * np.ones(servos))
        model = FocusedTDNN(FtdnnTopology(servos=servos)).double()
        genomes.append(Genome.from_model(model, scaling, 0.5, signal, {}))
    composed = ComposedBrain.compose(
        "forward", [("forward-3", genomes[0]), ("forward-2", genomes[1])]
    )
    assert composed.servos == 5
    taps = np.random.default_rng(0).uniform(-0.4, 0.4, (5, 3))
    together = composed.numpy_brain()(taps)
    apart = np.concatenate([genomes[0].numpy_brain()(taps[:3]), genomes[1].numpy_brain()(taps[3:])])
    np.testing.assert_array_equal(together, apart)
    np.testing.assert_array_equal(
        composed.seed_window(), np.hstack([g.seed_window() for g in genomes])
    )


def test_composition_shares_a_sub_network_between_bodies_and_retraining_does_not():
    from selfrep_cli.brain.compose import Growth
    from selfrep_cli.brain.library import bodies_using, check_evolved_for

    assert bodies_using(Growth.compose, "anticlockwise-3", 4) == (4, 6)
    assert bodies_using(Growth.compose, "forward-2", 4) == (3, 5, 6)
    assert bodies_using(Growth.retrain, "anticlockwise-3", 4) == (4,)
    assert bodies_using(Growth.retrain, "forward-5", 4) == (6,)
    assert bodies_using(Growth.compose, "anticlockwise-3", 1) == (4,)  # no 6-module stage
    # A turn evolved on the 4-module body alone may turn it, but not composition's 6 too.
    signal = wave_to_dict(WaveSpec(servos=3, lag=0))
    scaling = MinMaxScaling(lo=-0.4 * np.ones(3), hi=0.4 * np.ones(3))
    model = FocusedTDNN(FtdnnTopology(servos=3)).double()
    turn = Genome.from_model(model, scaling, 0.5, signal, {"evolved_on_bodies": [4]})
    check_evolved_for({"anticlockwise-3": turn}, Growth.retrain, 4)
    check_evolved_for({"anticlockwise-3": turn}, Growth.compose, 1)
    with pytest.raises(UserError, match=r"evolved on 4 modules.*drives 4 and 6 modules"):
        check_evolved_for({"anticlockwise-3": turn}, Growth.compose, 4)


def test_eq_4_2_composes_each_stage_body_from_the_2_and_3_servo_sub_networks():
    """Stage 2 one 3-servo net, stage 3 two 2-servo nets, stage 4 one of each."""
    from selfrep_cli.brain.compose import GenomeLibrary, Growth

    def net(servos: int) -> Genome:
        scaling = MinMaxScaling(lo=-0.4 * np.ones(servos), hi=0.4 * np.ones(servos))
        model = FocusedTDNN(FtdnnTopology(servos=servos)).double()
        return Genome.from_model(model, scaling, 0.5, wave_to_dict(WaveSpec(servos, lag=0)), {})

    genomes = {f"{b}-{n}": net(n) for b in ("forward", "anticlockwise") for n in (2, 3)}
    library = GenomeLibrary(Growth.compose, genomes)
    parts = {n: [p.name for p in library.brains(n)["forward"].parts] for n in (2, 3, 4, 5)}
    assert parts == {
        2: ["forward-2"],
        3: ["forward-3"],
        4: ["forward-2", "forward-2"],
        5: ["forward-3", "forward-2"],
    }


def test_the_mirrored_genome_is_the_exact_mirror_image():
    torch.manual_seed(1)
    wave = WaveSpec(servos=3, lag=0, pulse_servos=(0,), pulse_level=-0.3)
    model = FocusedTDNN(FtdnnTopology(servos=3)).double()
    scaling = MinMaxScaling(lo=np.array([-0.3, -0.4, -0.4]), hi=np.array([-0.3, 0.4, 0.4]))
    genome = Genome.from_model(model, scaling, 0.5, wave_to_dict(wave), {})
    mirror = genome.mirrored()
    taps = np.random.default_rng(2).uniform(-0.4, 0.4, (3, 3))
    np.testing.assert_allclose(mirror.numpy_brain()(taps), -genome.numpy_brain()(-taps), atol=1e-12)
    np.testing.assert_allclose(mirror.seed_window(), -genome.seed_window())
    assert mirror.mirrored().signal["mirror"] is False
