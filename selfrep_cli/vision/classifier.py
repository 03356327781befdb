"""A multivariate Gaussian per class, full covariance, class priors: Bayes' rule (eqs. 3.3–3.4).

Features are standardised first; a small ridge on each covariance keeps it invertible.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from selfrep_cli.errors import UserError
from selfrep_cli.vision.features import FEATURE_NAMES

FORMAT = "selfrep-vision-classifier"


@dataclass
class GaussianBayes:
    classes: list[str]
    mean: np.ndarray  # (C, D) in standardised units
    cov: np.ndarray  # (C, D, D)
    prior: np.ndarray  # (C,)
    centre: np.ndarray  # (D,) standardisation
    scale: np.ndarray  # (D,)
    # The settings it was trained under (camera, threshold, features, module): a job that
    # loads it refuses to run it under others (`check_made_with`).
    made_with: dict[str, Any] = field(default_factory=dict)

    @classmethod
    def fit(cls, x: np.ndarray, labels: list[str], ridge: float = 1e-3) -> GaussianBayes:
        classes = sorted(set(labels))
        y = np.asarray(labels)
        centre = x.mean(axis=0)
        scale = x.std(axis=0)
        scale[scale == 0] = 1.0
        z = (x - centre) / scale
        d = x.shape[1]
        means, covs, priors = [], [], []
        for c in classes:
            zc = z[y == c]
            means.append(zc.mean(axis=0))
            cov = np.cov(zc, rowvar=False) if len(zc) > 1 else np.zeros((d, d))
            covs.append(cov + ridge * np.eye(d))
            priors.append(len(zc) / len(z))
        return cls(classes, np.array(means), np.array(covs), np.array(priors), centre, scale)

    def log_joint(self, x: np.ndarray) -> np.ndarray:
        """log p(x | c) + log p(c) for each row and class, (N, C)."""
        z = (np.atleast_2d(x) - self.centre) / self.scale
        out = np.empty((len(z), len(self.classes)))
        for k in range(len(self.classes)):
            diff = z - self.mean[k]
            _, logdet = np.linalg.slogdet(self.cov[k])
            maha = np.einsum("ij,jk,ik->i", diff, np.linalg.inv(self.cov[k]), diff)
            out[:, k] = -0.5 * (maha + logdet + z.shape[1] * np.log(2 * np.pi))
            out[:, k] += np.log(self.prior[k])
        return out

    def posterior(self, x: np.ndarray) -> np.ndarray:
        """p(c | x) by Bayes' rule, normalised in log space; rows sum to 1."""
        lj = self.log_joint(x)
        lj -= lj.max(axis=1, keepdims=True)
        p = np.exp(lj)
        return p / p.sum(axis=1, keepdims=True)

    def predict(self, x: np.ndarray) -> list[str]:
        return [self.classes[i] for i in np.argmax(self.posterior(x), axis=1)]

    def save(self, path: Path) -> None:
        doc = {
            "format": FORMAT,
            "version": 1,
            "classes": self.classes,
            "mean": self.mean.tolist(),
            "cov": self.cov.tolist(),
            "prior": self.prior.tolist(),
            "centre": self.centre.tolist(),
            "scale": self.scale.tolist(),
            "made_with": self.made_with,
        }
        path.write_text(json.dumps(doc) + "\n")


def load_classifier(path: str | Path) -> GaussianBayes:
    path = Path(path)
    try:
        doc = json.loads(path.read_text())
        if doc.get("format") != FORMAT:
            raise ValueError(f"not a {FORMAT} file")
        return GaussianBayes(
            list(doc["classes"]),
            np.asarray(doc["mean"], float),
            np.asarray(doc["cov"], float),
            np.asarray(doc["prior"], float),
            np.asarray(doc["centre"], float),
            np.asarray(doc["scale"], float),
            dict(doc.get("made_with") or {}),
        )
    except FileNotFoundError:
        raise UserError(f"classifier file {path} does not exist") from None
    except (
        OSError,
        UnicodeDecodeError,
        json.JSONDecodeError,
        KeyError,
        TypeError,
        ValueError,
        AttributeError,
    ) as exc:
        raise UserError(f"classifier file {path} is unreadable: {exc}") from None


def load_module_classifier(path: str | Path, expected: dict[str, Any]) -> GaussianBayes:
    """A classifier an organism can see spare modules with, trained under the settings
    `expected` (`check_made_with`)."""
    model = load_classifier(path)
    if "module" not in model.classes:
        raise UserError(f"classifier {path} has no 'module' class (it has {model.classes})")
    if model.mean.shape[1] != len(FEATURE_NAMES):
        raise UserError(
            f"classifier {path} takes {model.mean.shape[1]} features; this pipeline makes "
            f"{len(FEATURE_NAMES)} (train one with selfrep train-vision)"
        )
    check_made_with(model, expected, path)
    return model


def check_made_with(model: GaussianBayes, expected: dict[str, Any], path: str | Path) -> None:
    """Refuse a classifier trained under other settings than the run's, naming the first
    that differs: it would judge every snapshot by features it was not fitted on."""
    if not model.made_with:
        raise UserError(
            f"classifier {path} records no settings it was trained under; train one with "
            f"selfrep train-vision"
        )
    for key, value in expected.items():
        if model.made_with.get(key) != value:
            raise UserError(
                f"classifier {path} was trained with {key}={model.made_with.get(key)}; this run "
                f"has {key}={value} (train one with these settings, or set them to match)"
            )
