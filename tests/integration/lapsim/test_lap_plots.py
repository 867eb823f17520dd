"""The lap's plots as a reader sees them: each speed colour bar as tall as its axes."""

from __future__ import annotations

import pytest
from support import REFERENCE_CAR, REPO

from fsae_mbs import load_track, load_vehicle
from fsae_mbs.figures import pyplot
from fsae_mbs.lapsim import run_lap
from fsae_mbs.lapsim.plots import _gg, _map


@pytest.mark.parametrize("draw", [_gg, _map])
def test_the_speed_colour_bar_is_as_tall_as_its_axes(draw):
    """Guards the g-g diagram's colour bar: beside an equal-aspect axes it took the
    figure's height, twice the axes' on the autocross lap."""
    track = load_track(REPO / "tracks" / "fsae_autocross.csv", step_m=1.0)
    outcome = run_lap(load_vehicle(REFERENCE_CAR), track)
    plt = pyplot()
    figure = draw(plt, outcome.channels["lap"], outcome.channels["gg_envelope"])
    figure.canvas.draw()  # apply the aspect and the layout
    axes, bar = figure.axes
    plot_box, bar_box = axes.get_position(), bar.get_position()
    plt.close(figure)
    assert bar_box.height == pytest.approx(plot_box.height, rel=0.01)
    assert bar_box.y0 == pytest.approx(plot_box.y0, abs=0.01)
