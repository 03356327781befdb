"""The replication stage machine's knobs (`replication.*`): what the policy decides with.

Kept apart from the policy (`behaviour/policy.py`) so its rules read on their own; the
config schema is made from this dataclass (config/schema.py).
"""

from __future__ import annotations

from dataclasses import dataclass

from selfrep_cli.errors import UserError

FINAL_MODULES = 6  # stage 4: binary fission
MAX_GENERATIONS = 7  # 128 organisms
SPLIT_SERVO = 2  # the middle servo of five: two 3-module halves


@dataclass(frozen=True)
class ReplicationSettings:
    """The stage machine's knobs (`replication.*`); `stages` and `generations` come from
    the command's options."""

    stages: int = 4
    generations: int = 1
    # A full scan of the slowest-turning body (4 modules: 67° per 120 s, so 360° in about
    # 640 s) and a walk home across the camera's range; 400 s failed generation 2.
    stage_budget_s: float = 900.0
    look_s: float = 1.0
    scan_turn_s: float = 2.0
    # A scan that has seen nothing for this long, and for a full turn of its body (at the
    # turn's measured rate, where known: a trained turn takes minutes), has nothing in the
    # eye's reach: turning on the spot never brings a module into view, so the organism
    # walks on for `wander_s` and scans from there (docs/colonies-previous.md,
    # "Wandering"). 0: it scans in place until its stage's time runs out.
    wander_after_s: float = 180.0
    wander_s: float = 30.0
    steer_deg: float = 8.0
    # A homing turn (steering, avoiding) that lasts until the next look, `look_s`, swings a
    # fast-turning body past its target (the shipped library's 4-module body turns about
    # 29° a second): colonies of 8 took longer, up to several times (docs/colonies.md, "The
    # per-body library"). So it looks again once its body has turned about this many degrees (half
    # the steering band, `steer_deg`) at its turn's measured rate (`turn_rates_deg_s`,
    # from the job's stage rollouts), never later than `look_s`. 0: until the next look.
    turn_step_deg: float = 4.0
    # (modules, degrees a second) of each stage body's turn: set by the job, not the config.
    turn_rates_deg_s: tuple[tuple[int, float], ...] = ()
    lost_looks: int = 4
    blind_s: float = 3.0
    # The head swings with the gait, so a module near and to one side drops out of view
    # at every other look; the far module then in view is not the target. Sizes are the
    # eye's: area share for the camera (0.5: about 1.4 times as far), 1 / distance for the
    # oracle (0.5: twice as far). 0: off (docs/physics.md, "Homing").
    farther_share: float = 0.5
    # A target cannot jump: a module seen more than this many degrees (from the body's
    # heading) off where the target was a moment ago (within `blind_s`) is another thing,
    # and homing keeps to the target. More than any body turns between two looks; with a
    # sibling and a module either side it stops the organism swinging between them for
    # the rest of its stage budget (docs/physics.md, "Homing"). 0: off.
    jump_deg: float = 30.0
    # Homing that has not docked after this long (longer than any homing that docked in
    # the colony runs: docs/physics.md, "Homing") is on something it cannot dock, a
    # sibling taken for a module mostly: it gives up, turns the other way and takes
    # nothing for a module for `give_up_s` while it turns. 0: it never gives up.
    home_give_up_s: float = 240.0
    give_up_s: float = 30.0
    # 4- and 5-module chains turn on arcs of metres: a module near and well to one side
    # is inside the arc, and only backing off brings it ahead. It ends when the module is
    # ahead or lost, with no time limit (docs/physics.md, "Homing").
    back_off: bool = True
    # After a latch that did not hold (faults.dock_failure), back off this long and come in
    # again: the latch tries again only on a new touch.
    retry_s: float = 1.5
    depart_s: float = 4.0
    split_tolerance: float = 0.03
    blend_s: float = 0.5

    def validate(self) -> None:
        if not 1 <= self.stages <= 4:
            raise UserError(
                f"--stages must be 1 to 4 (stage 4 ends with fission), got {self.stages}"
            )
        if not 1 <= self.generations <= MAX_GENERATIONS:
            raise UserError(f"--generations must be 1 to {MAX_GENERATIONS}, got {self.generations}")
        if self.generations > 1 and self.stages < 4:
            raise UserError(
                "--generations > 1 needs --stages 4: only fission makes a new generation"
            )
        for key in ("stage_budget_s", "look_s", "scan_turn_s", "depart_s", "retry_s"):
            if not getattr(self, key) > 0:
                raise UserError(f"replication.{key} must be positive seconds")
        if self.wander_after_s < 0 or (self.wander_after_s and not self.wander_s > 0):
            raise UserError(
                "replication.wander_after_s must be ≥ 0 seconds (0: off) and wander_s positive"
            )
        if not 0 < self.split_tolerance <= 0.5:
            raise UserError(
                f"replication.split_tolerance must be in (0, 0.5] rad, got {self.split_tolerance}"
            )
        if self.turn_step_deg < 0:
            raise UserError(f"replication.turn_step_deg must be ≥ 0, got {self.turn_step_deg}")
        if not self.steer_deg > 0 or self.lost_looks < 1 or self.blend_s < 0:
            raise UserError(
                "replication.steer_deg must be positive, lost_looks ≥ 1 and blend_s ≥ 0"
            )
        if self.blind_s < 0:
            raise UserError(f"replication.blind_s must be ≥ 0, got {self.blind_s}")
        if self.home_give_up_s < 0 or self.give_up_s < 0:
            raise UserError("replication.home_give_up_s and give_up_s must be ≥ 0 seconds")
        if not 0 <= self.jump_deg <= 180:
            raise UserError(f"replication.jump_deg must be in [0, 180], got {self.jump_deg}")
        if not 0 <= self.farther_share <= 1:
            raise UserError(
                f"replication.farther_share must be in [0, 1], got {self.farther_share}"
            )
