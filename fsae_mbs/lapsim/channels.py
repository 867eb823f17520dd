"""A quasi-static lap as channel sets (:class:`~fsae_mbs.result.Result`): what a lap
:class:`~fsae_mbs.result.Outcome` carries and saves, and what its plots draw from.

Units in the channel names; accelerations in ISO 8855 vehicle axes (ay > 0 left).
"""

from __future__ import annotations

from fsae_mbs.result import Result

#: Speeds of the g-g boundaries an outcome carries, as fractions of the lap's top speed.
GG_SPEED_FRACTIONS = (0.25, 0.5, 0.75, 1.0)


def lap_channels(result) -> Result:
    """Every point of a lap as one :class:`~fsae_mbs.result.Result`: ``s_m``, ``time_s``,
    ``speed_m_per_s``, ``ax_m_per_s2``, ``ay_m_per_s2`` and the per-point channels of the
    :class:`~fsae_mbs.lapsim.lap.LapResult`;
    metadata: track, vehicle, lap time and the sector edges (m)."""
    channels = {
        "s_m": result.s_m,
        "time_s": result.time_s,
        "speed_m_per_s": result.speed_m_per_s,
        "ax_m_per_s2": result.ax_m_per_s2,
        "ay_m_per_s2": result.ay_m_per_s2,
        **result.channels,
    }
    metadata = {
        "track": result.track.name,
        "vehicle": result.envelope.car.name,
        "lap_time_s": result.lap_time_s,
        "sector_edges_m": [float(s) for s in result.track.sector_edges_m],
    }
    return Result(channels, metadata)


def gg_boundaries(result) -> Result:
    """The envelope's g-g boundary at :data:`GG_SPEED_FRACTIONS` of the lap's top speed:
    channels ``ay_<i>_m_per_s2`` and ``ax_<i>_m_per_s2`` (ISO 8855, m/s^2), their speeds
    in the metadata (``speeds_m_per_s``)."""
    speeds = [f * float(result.speed_m_per_s.max()) for f in GG_SPEED_FRACTIONS]
    channels = {}
    for i, speed in enumerate(speeds):
        channels[f"ay_{i}_m_per_s2"], channels[f"ax_{i}_m_per_s2"] = result.envelope.boundary(speed)
    return Result(channels, {"speeds_m_per_s": speeds})
