"""The model result channels the events read: their names (unit-bearing, ISO 8855 axes)
and their resampling on the driver's time.

Kept in one place so that the event code follows the model's naming. Motion (position,
speed, accelerations, yaw rate, engine speed) comes from the driver's trace instead, which
the Driver contract fixes.
"""

import numpy as np

from fsae_mbs.vehicle import CORNER_CODES

CODES = tuple(CORNER_CODES.values())  #: fl, fr, rl, rr
TIME = "time_s"
ROAD_TILT_DEG = "road_tilt_deg"
ROLL_DEG = "chassis_roll_deg"
PITCH_DEG = "chassis_pitch_deg"
NORMAL_FORCE = {code: f"fz_{code}_n" for code in CODES}
WHEEL_SPIN = {code: f"spin_{code}_rad_per_s" for code in CODES}
CAMBER_DEG = {code: f"camber_{code}_deg" for code in CODES}
STEER_DEG = {code: f"steer_{code}_deg" for code in CODES}
ARB_TORQUE = {axle: f"arb_torque_{axle}_nm" for axle in ("front", "rear")}


def channels_at(model, names: dict[str, str], time_s: np.ndarray):
    """Model channels ``{key: name}`` resampled on ``time_s``; None when one is missing.

    ``model`` is the model's channels by name (a run's ``channels`` or an outcome's
    ``"result"`` set), or None.
    """
    if model is None or TIME not in model or not all(n in model for n in names.values()):
        return None
    model_time = model[TIME]
    return {key: np.interp(time_s, model_time, model[name]) for key, name in names.items()}


def channel_at(model, name: str, time_s: np.ndarray):
    """One model channel resampled on ``time_s``; None when the model has none of that name."""
    values = channels_at(model, {name: name}, time_s)
    return None if values is None else values[name]


def front_steer_deg(model, time_s: np.ndarray):
    """Mean front road-wheel angle (model channels) on ``time_s``, deg; None without them."""
    steer = channels_at(model, {code: STEER_DEG[code] for code in ("fl", "fr")}, time_s)
    return None if steer is None else 0.5 * (steer["fl"] + steer["fr"])
