"""Open-loop training of a network on tapped-delay samples.

Levenberg–Marquardt is the default, as in the thesis: the networks have tens of weights,
so the full Jacobian of the residuals (torch.func) and a dense solve are cheap, and LM
converges in far fewer epochs than gradient methods. The μ schedule is MATLAB `trainlm`'s.
Adam and L-BFGS are there for comparison.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import torch
from torch import nn
from torch.func import functional_call, jacfwd

from selfrep_cli.brain.recipe import EpochCallback, EpochReport, TrainSettings


def _mse(model: nn.Module, x: torch.Tensor, y: torch.Tensor) -> float:
    with torch.no_grad():
        return float(torch.mean((model(x) - y) ** 2))


def train_network(
    model: nn.Module,
    train: tuple[torch.Tensor, torch.Tensor],
    val: tuple[torch.Tensor, torch.Tensor] | None,
    settings: TrainSettings,
    on_epoch: EpochCallback | None = None,
    bayes: BayesianState | None = None,
) -> list[EpochReport]:
    """Train `model` in place on scaled (inputs, targets); returns one report per epoch.

    Methods: `lm` (Levenberg–Marquardt), `br` (LM with Bayesian regularisation, MATLAB's
    `trainbr`; pass `bayes` to read α, β, γ afterwards), `adam`, `lbfgs`. LM stops early,
    as `trainlm` does, when μ passes `mu_max` (no step lowers the error). A recurrent
    model takes the whole sequence as `inputs`.
    """
    settings.validate()
    history: list[EpochReport] = []

    def report(epoch: int) -> None:
        rep = EpochReport(epoch, _mse(model, *train), None if val is None else _mse(model, *val))
        history.append(rep)
        if on_epoch is not None:
            on_epoch(rep)

    report(0)
    if settings.method == "br":
        _lm_epochs(model, *train, settings, report, bayes if bayes is not None else BayesianState())
    else:
        step = {"lm": _lm_epochs, "adam": _adam_epochs, "lbfgs": _lbfgs_epochs}[settings.method]
        step(model, *train, settings, report)
    return history


@dataclass
class BayesianState:
    """MATLAB `trainbr`'s hyperparameters: the objective is β·E_D + α·E_W (MacKay)."""

    alpha: float = 0.0
    beta: float = 1.0
    gamma: float = 0.0  # effective number of parameters


def _lm_epochs(
    model: nn.Module,
    x: torch.Tensor,
    y: torch.Tensor,
    settings: TrainSettings,
    report: Callable[[int], None],
    bayes: BayesianState | None = None,
) -> None:
    """Levenberg–Marquardt (`trainlm`) or, with `bayes`, its Bayesian-regularised form.

    With `bayes` every step minimises F = β·Σe² + α·Σw², and after each accepted step α and
    β are re-estimated from the effective number of parameters γ = P − α·tr(H⁻¹),
    H = β·JᵀJ + α·I: α = γ / (2·Σw²), β = (N − γ) / (2·Σe²), as `trainbr` does.
    """
    names = [n for n, _ in model.named_parameters()]
    shapes = [p.shape for _, p in model.named_parameters()]
    sizes = [p.numel() for _, p in model.named_parameters()]

    def unflatten(theta: torch.Tensor) -> dict[str, torch.Tensor]:
        parts = torch.split(theta, sizes)
        return {n: part.view(s) for n, part, s in zip(names, parts, shapes, strict=True)}

    def residuals(theta: torch.Tensor) -> torch.Tensor:
        return (functional_call(model, unflatten(theta), (x,)) - y).reshape(-1)

    alpha, beta = (bayes.alpha, bayes.beta) if bayes is not None else (0.0, 1.0)

    def objective(err: torch.Tensor, theta: torch.Tensor) -> float:
        return beta * float(err @ err) + alpha * float(theta @ theta)

    theta = torch.cat([p.detach().reshape(-1) for p in model.parameters()])
    n_params, eye = theta.numel(), torch.eye(theta.numel(), dtype=theta.dtype)
    mu = settings.mu
    with torch.no_grad():
        err = residuals(theta)
    # A model may know its own Jacobian faster than forward-mode autodiff finds it.
    own_jacobian = getattr(model, "jacobian", None)
    for epoch in range(1, settings.epochs + 1):
        with torch.no_grad():
            jac = own_jacobian(theta, x) if own_jacobian else None
        if jac is None:
            jac = jacfwd(residuals)(theta).detach()
        jtj, jte = jac.T @ jac, jac.T @ err
        current = objective(err, theta)
        while mu <= settings.mu_max:
            delta = torch.linalg.solve(
                beta * jtj + (mu + alpha) * eye, -(beta * jte + alpha * theta)
            )
            with torch.no_grad():
                new_err = residuals(theta + delta)
            if objective(new_err, theta + delta) < current:
                theta, err = theta + delta, new_err
                mu = max(mu * settings.mu_dec, 1e-20)
                break
            mu *= settings.mu_inc
        if bayes is not None:
            sse, ssw = float(err @ err), float(theta @ theta)
            hessian = beta * jtj + alpha * eye
            gamma = n_params - alpha * float(torch.trace(torch.linalg.inv(hessian)))
            alpha = gamma / (2 * ssw) if ssw > 0 else 1.0
            beta = max(err.numel() - gamma, 1e-12) / (2 * sse) if sse > 0 else beta
            bayes.alpha, bayes.beta, bayes.gamma = alpha, beta, gamma
        with torch.no_grad():
            for p, new in zip(model.parameters(), unflatten(theta).values(), strict=True):
                p.copy_(new)
        report(epoch)
        if mu > settings.mu_max:
            return


def _adam_epochs(
    model: nn.Module,
    x: torch.Tensor,
    y: torch.Tensor,
    settings: TrainSettings,
    report: Callable[[int], None],
) -> None:
    opt = torch.optim.Adam(model.parameters(), lr=settings.lr)
    for epoch in range(1, settings.epochs + 1):
        opt.zero_grad()
        loss = torch.mean((model(x) - y) ** 2)
        loss.backward()
        opt.step()
        report(epoch)


def _lbfgs_epochs(
    model: nn.Module,
    x: torch.Tensor,
    y: torch.Tensor,
    settings: TrainSettings,
    report: Callable[[int], None],
) -> None:
    opt = torch.optim.LBFGS(model.parameters(), lr=1.0, max_iter=20, line_search_fn="strong_wolfe")

    def closure() -> torch.Tensor:
        opt.zero_grad()
        loss = torch.mean((model(x) - y) ** 2)
        loss.backward()
        return loss

    for epoch in range(1, settings.epochs + 1):
        opt.step(closure)
        report(epoch)
