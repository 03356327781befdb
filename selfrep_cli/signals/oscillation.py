"""Does a trajectory keep oscillating, or fall to a fixed point?

One measure for every closed-loop run (the FTDNN here, the MLP and recurrent network
later), so that they are judged alike. Amplitudes are half the peak-to-peak range in an
early and a late window; the period and the phase lags come from the spectrum of the
second half, where transients have died out.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

SUSTAINED = "sustained"
FIXED_POINT = "fixed_point"
DECAYING = "decaying"
DIVERGED = "diverged"
# A run that swings past this many times the servo range has left any physical meaning.
DIVERGED_FACTOR = 1000.0


@dataclass(frozen=True)
class OscillationReport:
    """Verdict and measurements; angles in the trajectory's units, times in steps."""

    verdict: str
    fixed_point: list[float] | None
    amplitude_early: list[float]
    amplitude_late: list[float]
    amplitude_ratio: list[float | None]
    period: float | None
    phase_lag: list[float | None]
    max_abs: float | None
    within_limit: bool
    servo_limit: float
    window: int

    def to_dict(self) -> dict[str, object]:
        return asdict(self)


def _half_range(x: np.ndarray) -> np.ndarray:
    return (x.max(axis=0) - x.min(axis=0)) / 2.0


def _spectrum(x: np.ndarray, pad: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """rfft of each de-meaned column, zero-padded for a finer frequency grid."""
    n = x.shape[0]
    spec = np.fft.rfft(x - x.mean(axis=0), n=n * pad, axis=0)
    freqs = np.fft.rfftfreq(n * pad)
    return spec, freqs


def measure_oscillation(
    trajectory: np.ndarray,
    servo_limit: float = 0.5,
    window: int | None = None,
    amplitude_tolerance: float = 5e-3,
    sustain_ratio: float = 0.5,
) -> OscillationReport:
    """Judge a (steps, servos) trajectory.

    - `diverged`: it holds non-finite values or exceeds DIVERGED_FACTOR × servo_limit;
    - `fixed_point`: every servo's late amplitude is under `amplitude_tolerance`
      (the point is the late mean);
    - `sustained`: some servo still swings by at least the tolerance late on and keeps at
      least `sustain_ratio` of its early amplitude;
    - `decaying`: it still moves late on, but by less than that share.

    `window` (steps, default a tenth of the run) sets the early and late windows.
    `phase_lag[i]` is how many steps servo i+1 trails servo i at the dominant frequency.
    """
    traj = np.asarray(trajectory, dtype=float)
    if traj.ndim == 1:
        traj = traj[:, None]
    steps, servos = traj.shape
    window = window or max(steps // 10, 2)
    if steps < 2 * window:
        raise ValueError(f"{steps} steps is too short for two windows of {window}")

    if not np.all(np.isfinite(traj)) or np.abs(traj).max() > DIVERGED_FACTOR * servo_limit:
        finite = traj[np.isfinite(traj)]
        max_abs = float(np.abs(finite).max()) if finite.size else None
        return OscillationReport(
            DIVERGED, None, [], [], [], None, [], max_abs, False, servo_limit, window
        )

    early = _half_range(traj[:window])
    late = _half_range(traj[-window:])
    ratio = [float(lt / er) if er > 0 else None for er, lt in zip(early, late, strict=True)]
    moving = late >= amplitude_tolerance
    max_abs = float(np.abs(traj).max())
    within = bool(max_abs <= servo_limit + 1e-9)

    if not moving.any():
        return OscillationReport(
            FIXED_POINT,
            traj[-window:].mean(axis=0).tolist(),
            early.tolist(),
            late.tolist(),
            ratio,
            None,
            [None] * (servos - 1),
            max_abs,
            within,
            servo_limit,
            window,
        )

    spec, freqs = _spectrum(traj[steps // 2 :])
    lead = int(np.argmax(late))
    peak = int(np.argmax(np.abs(spec[1:, lead]))) + 1
    period = float(1.0 / freqs[peak])
    lags: list[float | None] = []
    for i in range(servos - 1):
        if moving[i] and moving[i + 1]:
            angle = float(np.angle(spec[peak, i] * np.conj(spec[peak, i + 1])))
            lags.append(angle / (2 * np.pi) * period)
        else:
            lags.append(None)

    sustained = any(
        m and r is not None and r >= sustain_ratio for m, r in zip(moving, ratio, strict=True)
    )
    return OscillationReport(
        SUSTAINED if sustained else DECAYING,
        None,
        early.tolist(),
        late.tolist(),
        ratio,
        period,
        lags,
        max_abs,
        within,
        servo_limit,
        window,
    )


def tracking_error(generated: np.ndarray, target: np.ndarray, window: int) -> tuple[float, float]:
    """RMS error against the target over the first and the last `window` steps.

    Early error says how well the free run follows the wave it was taught; late error
    also counts any drift in phase, which the amplitude and period alone do not show.
    """
    diff = np.asarray(generated, dtype=float) - np.asarray(target, dtype=float)
    early = float(np.sqrt(np.mean(diff[:window] ** 2)))
    late = float(np.sqrt(np.mean(diff[-window:] ** 2)))
    return early, late


def compare_to_target(
    run: OscillationReport,
    target: OscillationReport,
    period_tolerance: float = 0.05,
    lag_tolerance: float = 0.1,
    amplitude_tolerance: float = 0.25,
) -> dict[str, object]:
    """Is a sustained oscillation the one that was trained, or some other cycle?

    Matches when the dominant period is within `period_tolerance` (relative) of the
    target's, every consecutive-servo lag within `lag_tolerance` of a target period, every
    servo's late amplitude within `amplitude_tolerance` of the target's largest amplitude
    (a wave that kept its period but shrank to a third is not the trained one, nor is a
    held pulse that started to swing), and the run stays inside the servo range.
    """
    if run.verdict != SUSTAINED or run.period is None or target.period is None:
        return {
            "matches_target": False,
            "period_error": None,
            "lag_error": None,
            "amplitude_error": None,
        }
    period_error = (run.period - target.period) / target.period
    lag_errors = []
    for got, want in zip(run.phase_lag, target.phase_lag, strict=True):
        if got is None or want is None:
            continue
        diff = (got - want + target.period / 2) % target.period - target.period / 2
        lag_errors.append(abs(diff))
    lag_error = max(lag_errors) if lag_errors else None
    scale = max(target.amplitude_late)
    amplitude_error = max(
        abs(got - want) / scale
        for got, want in zip(run.amplitude_late, target.amplitude_late, strict=True)
    )
    matches = (
        abs(period_error) <= period_tolerance
        and (lag_error is None or lag_error <= lag_tolerance * target.period)
        and amplitude_error <= amplitude_tolerance
        and run.within_limit
    )
    return {
        "matches_target": bool(matches),
        "period_error": period_error,
        "lag_error": lag_error,
        "amplitude_error": float(amplitude_error),
    }
