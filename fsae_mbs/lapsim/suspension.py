"""What the lap model knows of the suspension, and its one link to :mod:`fsae_mbs.kinematics`.

Frame: ISO 8855 vehicle axes (x forward, y left, z up); roll positive with the right side
down; camber in the car's convention (positive top outboard), as the kinematics report it
(``camber_deg``, with the set-up's static camber applied by the alignment shims).

For each axle: roll-centre height and roll stiffness (coil springs plus anti-roll bar) at
design, the spring's wheel rate, and camber curves over wheel travel (chassis fixed) and
over body roll (wheels on the road), sampled by the kinematic solver and interpolated by
the lap model.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fsae_mbs.kinematics import axle_corners, roll_stiffness, sweep_roll
from fsae_mbs.kinematics.axle import ROLL_STEP_RAD

BUMP_RANGE_M = 0.045  #: camber-over-travel curve from -this to +this, m
ROLL_RANGE_RAD = np.radians(4.0)  #: camber-over-roll curve from -this to +this, rad
N_SAMPLES = 15


@dataclass(frozen=True, eq=False)
class AxleSummary:
    """What the lap model needs of one axle's suspension, at the set-up in force.

    Attributes
    ----------
    track_m : float
        Track width, m.
    roll_centre_height_m : float
        Kinematic roll-centre height above the ground, m.
    wheel_rate_n_per_m : float
        Vertical rate of one wheel from its spring (anti-roll bar excluded), N/m.
    roll_stiffness_nm_per_rad : float
        Roll stiffness of the axle, springs plus anti-roll bar, N m/rad.
    static_camber_rad : float
        Set-up static camber, rad (car convention: + top outboard).
    bump_travel_m, bump_camber_change_rad : ndarray
        Camber change of a wheel (car convention, either side) against its wheel travel
        (+ bump), chassis fixed.
    roll_angle_rad, roll_camber_change_left_rad : ndarray
        Camber change of the LEFT wheel (car convention) against body roll (+ right side
        down), wheels on the ground; the right wheel follows by symmetry.
    """

    track_m: float
    roll_centre_height_m: float
    wheel_rate_n_per_m: float
    roll_stiffness_nm_per_rad: float
    static_camber_rad: float
    bump_travel_m: np.ndarray
    bump_camber_change_rad: np.ndarray
    roll_angle_rad: np.ndarray
    roll_camber_change_left_rad: np.ndarray

    @classmethod
    def linear(
        cls,
        track_m: float,
        roll_centre_height_m: float,
        wheel_rate_n_per_m: float,
        roll_stiffness_nm_per_rad: float,
        static_camber_rad: float = 0.0,
        camber_per_bump_rad_per_m: float = 0.0,
        left_camber_per_roll: float = 0.0,
    ) -> AxleSummary:
        """An axle with constant camber gains (for tests and hand studies).

        ``left_camber_per_roll`` is d(camber of the left wheel)/d(roll), rad/rad.
        """
        travel = np.array([-0.1, 0.1])
        roll = np.array([-0.2, 0.2])
        return cls(
            track_m,
            roll_centre_height_m,
            wheel_rate_n_per_m,
            roll_stiffness_nm_per_rad,
            static_camber_rad,
            travel,
            camber_per_bump_rad_per_m * travel,
            roll,
            left_camber_per_roll * roll,
        )

    def cambers_rad(self, travel_m, roll_rad) -> tuple[np.ndarray, np.ndarray]:
        """Cambers of the left and the right wheel (car convention), rad.

        Parameters
        ----------
        travel_m : array_like
            Wheel travel from heave and pitch (+ bump, the same both sides), m.
        roll_rad : array_like
            Body roll, rad (+ right side down).
        """
        roll = np.asarray(roll_rad)
        base = self.static_camber_rad + np.interp(
            travel_m, self.bump_travel_m, self.bump_camber_change_rad
        )
        curve = self.roll_angle_rad, self.roll_camber_change_left_rad
        return base + np.interp(roll, *curve), base + np.interp(-roll, *curve)


@dataclass(frozen=True)
class SuspensionSummary:
    """Both axles' :class:`AxleSummary`."""

    front: AxleSummary
    rear: AxleSummary

    def axle(self, axle: str) -> AxleSummary:
        """The summary of ``"front"`` or ``"rear"``."""
        return {"front": self.front, "rear": self.rear}[axle]

    @classmethod
    def from_vehicle(cls, vehicle) -> SuspensionSummary:
        """Roll centres, rates, roll stiffness and camber curves from the kinematics.

        The one place the lap model reads :mod:`fsae_mbs.kinematics`; the set-up's static
        camber, springs and anti-roll lever come in through ``vehicle.setup``.
        """
        return cls(front=axle_summary(vehicle, "front"), rear=axle_summary(vehicle, "rear"))


# -- drive -------------------------------------------------------------------------------


def axle_summary(vehicle, axle: str) -> AxleSummary:
    """Kinematic summary of ``axle`` of ``vehicle`` at its set-up.

    Parameters
    ----------
    vehicle : Vehicle
    axle : {"front", "rear"}
    """
    corners = axle_corners(vehicle, axle)
    travel = np.linspace(-BUMP_RANGE_M, BUMP_RANGE_M, N_SAMPLES)
    bump = corners["left"].sweep_bump(np.append(travel, 0.0))  # the last point: design
    camber0 = float(np.radians(bump["camber_deg"][-1]))
    roll = np.linspace(-ROLL_RANGE_RAD, ROLL_RANGE_RAD, N_SAMPLES)
    # One sweep: the curve, design, and the two points of the roll stiffness's difference.
    rolled = sweep_roll(
        vehicle, axle, np.concatenate([roll, [0.0, -ROLL_STEP_RAD, ROLL_STEP_RAD]]), corners
    )
    roll_centre = float(rolled["roll_centre_height_mm"][-3]) * 1e-3
    roll_camber = np.radians(rolled["left"]["camber_deg"][:-3]) - camber0
    stiffness = roll_stiffness(vehicle, axle, corners, sweep=rolled)["total"]
    return AxleSummary(
        track_m=vehicle.axle(axle).track_m,
        roll_centre_height_m=roll_centre,
        wheel_rate_n_per_m=float(bump["wheel_rate_n_per_m"][-1]),
        roll_stiffness_nm_per_rad=float(stiffness),
        static_camber_rad=camber0,
        bump_travel_m=travel,
        bump_camber_change_rad=np.radians(bump["camber_deg"][:-1]) - camber0,
        roll_angle_rad=roll,
        roll_camber_change_left_rad=roll_camber,
    )
