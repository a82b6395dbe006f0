"""The virtual target's constant forward speed (the Fig 3.1 sweep's setting)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from navstack.errors import ConfigError
from navstack.robots.unicycle.laws import make_law
from navstack.robots.unicycle.scenario import RunSpec, build_shared_controller, run_unicycle
from navstack.robots.unicycle.target_speed import TargetSpeedLaw
from navstack.sim.loop import SimConfig
from navstack.world.mapfile import load_map

MAP = Path(__file__).resolve().parents[3] / "maps" / "fig3_1.yaml"


def test_the_wrapped_law_sees_nu_d_raised_by_the_speed() -> None:
    law = make_law("saturation")
    wrapped = TargetSpeedLaw(law, 0.3)
    eps = (1.0, 0.2, 0.1)
    assert wrapped.command(eps, 0.1, 0.05) == law.command(eps, 0.4, 0.05)
    assert wrapped.name == "saturation" and wrapped.ky == law.ky
    with pytest.raises(ConfigError, match="target speed must be a finite"):
        TargetSpeedLaw(law, float("nan"))
    with pytest.raises(ConfigError, match="target_speed must be a finite"):
        RunSpec(target_speed=float("inf"))


def test_zero_target_speed_builds_the_law_unwrapped_and_a_positive_one_speeds_up() -> None:
    spec = load_map(MAP)
    assert not isinstance(build_shared_controller(spec, RunSpec()).law, TargetSpeedLaw)
    sim = SimConfig(duration=60.0)
    static = run_unicycle(spec, RunSpec(sim=sim))
    moving = run_unicycle(spec, RunSpec(sim=sim, target_speed=0.6))
    assert static.reached_goal and moving.reached_goal
    # (2.25)'s forward speed is capped near k_x + α = 0.6 m/s at nu_d = 0, not with nu_d > 0
    assert float(np.max(static.command[:, 0])) <= 0.6 + 1e-9
    assert float(np.max(moving.command[:, 0])) > 0.7
    assert moving.metrics().time_to_goal < static.metrics().time_to_goal
