"""The experiment sweep figure: one curve per run and metric, the threshold drawn."""

from __future__ import annotations

import pytest

from navstack.viz.sweep import sweep_figure


def test_curves_and_threshold_carry_their_gids() -> None:
    fig = sweep_figure(
        "target_speed",
        [0.0, 0.1, 0.2],
        {"time_to_goal": {"a": [3.0, 2.0, 1.0], "b": [2.0, 2.0, 2.0]}},
        {"time_to_goal": 0.1},
        unit="m/s",
    )
    (ax,) = fig.axes
    gids = {line.get_gid() for line in ax.get_lines()}
    assert {"series:time_to_goal:a", "series:time_to_goal:b", "threshold:time_to_goal"} <= gids
    assert ax.get_xlabel() == "target_speed (m/s)"
    with pytest.raises(ValueError, match="run 'a' has 2 values"):
        sweep_figure("s", [0.0, 1.0, 2.0], {"m": {"a": [1.0, 2.0]}}, {})
    with pytest.raises(ValueError, match="no metrics"):
        sweep_figure("s", [0.0], {}, {})
