"""CPG training signals, their tapped-delay windows, and how a trajectory oscillates."""

from selfrep_cli.signals.waves import (
    WaveSpec,
    fundamental_period,
    generate,
    wave_from_dict,
    wave_to_dict,
)
from selfrep_cli.signals.windows import tapped_delay_samples

__all__ = [
    "WaveSpec",
    "fundamental_period",
    "generate",
    "tapped_delay_samples",
    "wave_from_dict",
    "wave_to_dict",
]
