"""Quasi-static suspension kinematics: corner solver, sweeps, metrics, elastic axle model.

Frame: ISO 8855 vehicle axes fixed to the chassis at design (x forward, y left, z up, m,
the ground at z = 0); metrics are taken in the road frame of each point (see
:mod:`fsae_mbs.kinematics.metrics` for every sign convention). SI inside; the keys of the
returned dicts carry their units (``camber_deg``, ``wheel_rate_n_per_m``).

Topology of a corner, as read from the hardpoint tables:

- Upright (one rigid body with the wheel): carries ``lca_outer``, ``uca_outer`` (ball
  joints), ``tierod_outer``, ``prod_outboard`` (the push rod acts on the upright) and
  ``wheel_center``; at design its spin axis is along y (zero camber and toe).
- Five constant-length links hold it: lower wishbone arms ``lca_front``/``lca_rear`` ->
  ``lca_outer``, upper arms ``uca_front``/``uca_rear`` -> ``uca_outer``, and the tie rod
  ``tierod_inner`` -> ``tierod_outer`` (on the steering rack at the front, which moves
  both inner points along +y for a left turn; a toe link to a fixed chassis point at the
  rear). One degree of freedom remains: wheel travel.
- Rocker (bell crank): turns about the chassis axis ``BC_axis`` -> ``BC_center``; carries
  ``prod_inboard``, ``damper_outboard`` and ``arb_droplink``. The push rod
  ``prod_outboard`` -> ``prod_inboard`` (constant length) sets its angle; the coil-over runs
  ``damper_outboard`` -> ``damper_inboard`` (chassis).
- Anti-roll bar: a torsion bar along ``arb_bend`` -> ``arb_center``, fixed to the chassis
  at ``arb_center``, with a lever at ``arb_bend`` whose length is the set-up's anti-roll
  rocker height ``h``; droplinks run from the rockers' ``arb_droplink`` pick-ups (at their
  tabulated radius ``r`` from the rocker axis) towards the lever. The lever points the way
  the pick-up arm does, so it turns ``r / h`` times the rocker angle and the bar's rate at
  each rocker falls as ``(r / h)^2``: a longer lever is softer. The two droplinks meet the
  lever tip through a balance beam pivoted there (docs/model.md): in roll both push the
  beam the same way and the lever turns by the mean of the two sides; in heave they push
  it oppositely, the beam turns about its pivot and the bar does not twist. Each side is
  solved with its own droplink to a copy of the lever; the bar twist is the mean of the
  two lever angles.
- Static alignment: camber by a shim at the upper ball joint, toe by the tie-rod length
  (:func:`design_geometry`); the push rod is reset so the rocker keeps its design angle.

Public API
----------
- :func:`design_geometry` -> :class:`CornerGeometry`
- :class:`CornerKinematics` (``solve``, ``sweep_bump``, ``sweep_steer``, ``solve_on_ground``)
- :func:`sweep_roll`, :func:`sweep_steer_axle`, :func:`axle_metrics`, :func:`roll_stiffness`,
  :func:`steering_ratio`
- :func:`axle_ride_height_and_roll`, :class:`AxleElasticModel`
"""

from fsae_mbs._lazy import lazy_names
from fsae_mbs.kinematics.axle import (
    ackermann_percent,
    axle_corners,
    axle_metrics,
    roll_rates,
    roll_stiffness,
    static_corner_load_n,
    steering_ratio,
    sweep_roll,
    sweep_steer_axle,
)
from fsae_mbs.kinematics.corner import CORNER_METRIC_KEYS, CornerKinematics
from fsae_mbs.kinematics.geometry import CornerGeometry, camber_and_toe, design_geometry

__all__ = [
    "CORNER_METRIC_KEYS", "AxleElasticModel", "CornerGeometry", "CornerKinematics",
    "ackermann_percent", "axle_corners", "axle_metrics", "axle_ride_height_and_roll",
    "camber_and_toe", "design_geometry", "elastic_model", "roll_rates", "roll_stiffness",
    "static_corner_load_n", "steering_ratio", "sweep_roll", "sweep_steer_axle",
]  # fmt: skip

#: The elastic axle model loads on first use (it pulls in SciPy's interpolation).
_ELASTIC = "fsae_mbs.kinematics.elastic"
__getattr__, __dir__ = lazy_names(
    __name__,
    {name: _ELASTIC for name in ("AxleElasticModel", "axle_ride_height_and_roll", "elastic_model")},
)
