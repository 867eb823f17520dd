"""The adjustable set-up: the only parameters a set-up study varies.

Signs follow ISO 8855: static camber negative when the wheel top leans inboard, static toe
positive for toe-in. Values are SI inside; set-up files use the units in their key names.
"""

from __future__ import annotations

import dataclasses
import math
import re
from dataclasses import dataclass
from pathlib import Path

from fsae_mbs.errors import InputError
from fsae_mbs.io.schema import Table
from fsae_mbs.units import KPA, MM

CLICK_RANGE = (0, 5)  #: clicker positions of each damper adjuster
_CLICKS = re.compile(r"^\s*C([0-5])([0-5])\s+R([0-5])([0-5])\s*$")


@dataclass(frozen=True)
class DamperClicks:
    """Clicker positions of a four-slope damper, each 0-5.

    Written in set-up files as ``"C13 R13"``: compression low-speed 1, high-speed 3;
    rebound low-speed 1, high-speed 3.
    """

    bump_low: int
    bump_high: int
    rebound_low: int
    rebound_high: int

    @classmethod
    def parse(cls, text: str) -> DamperClicks:
        """Read ``"C<low><high> R<low><high>"``; raises ValueError on anything else."""
        match = _CLICKS.match(str(text))
        if match is None:
            raise ValueError(f"'{text}' is not of the form 'C13 R13' (clicks 0-5)")
        return cls(*(int(group) for group in match.groups()))

    def __str__(self) -> str:
        return f"C{self.bump_low}{self.bump_high} R{self.rebound_low}{self.rebound_high}"


@dataclass(frozen=True)
class AxleSetup:
    """Set-up of one axle (left and right alike).

    Attributes
    ----------
    tyre_pressure_pa : float
        Cold inflation pressure, Pa.
    static_camber_rad : float
        Static camber at design position, rad (negative: top inboard).
    static_toe_rad : float
        Static toe of each wheel, rad (positive: toe-in).
    arb_rocker_lever_m : float
        Anti-roll rocker height: length of the anti-roll bar's lever arm, m (longer is
        softer: the bar's rate at the rockers falls as its inverse square).
    spring_rate_n_per_m : float
        Coil spring rate, N/m.
    damper_clicks : DamperClicks
        Damper clicker positions.
    spring_perch_offset_m : float
        How far the spring perch is wound down from where it holds the design position,
        m: the spring is that much more compressed at the coil-over's design length (its
        preload grows by spring rate x offset), so a positive offset raises the axle, by
        about offset / spring motion ratio at the wheel. 0 (the default) is the perch
        that holds the design position at the car's own mass, whatever that mass is.
        The multibody model's static solver applies it; the kinematic and lap layers
        keep the design position.
    """

    tyre_pressure_pa: float
    static_camber_rad: float
    static_toe_rad: float
    arb_rocker_lever_m: float
    spring_rate_n_per_m: float
    damper_clicks: DamperClicks
    spring_perch_offset_m: float = 0.0


#: File key -> (field, factor to SI, lower, upper bound in file units).
AXLE_KEYS: dict[str, tuple[str, float, float, float]] = {
    "tyre_pressure_kpa": ("tyre_pressure_pa", KPA, 40.0, 200.0),
    "static_camber_deg": ("static_camber_rad", math.pi / 180.0, -6.0, 3.0),
    "static_toe_deg": ("static_toe_rad", math.pi / 180.0, -3.0, 3.0),
    "arb_rocker_lever_m": ("arb_rocker_lever_m", 1.0, 0.010, 0.100),
    "spring_rate_n_per_m": ("spring_rate_n_per_m", 1.0, 5.0e3, 5.0e5),
    "spring_perch_offset_mm": ("spring_perch_offset_m", MM, -20.0, 20.0),
}
#: File keys a set-up may leave out, with the value they then take (file units).
AXLE_DEFAULTS = {"spring_perch_offset_mm": 0.0}
BRAKE_BALANCE_RANGE = (0.30, 0.85)


@dataclass(frozen=True)
class Setup:
    """The adjustable set-up of the car.

    Attributes
    ----------
    front, rear : AxleSetup
        Per-axle settings.
    brake_balance_front : float
        Share of the total brake torque on the front axle, 0-1.
    name : str
        A label for reports.
    """

    front: AxleSetup
    rear: AxleSetup
    brake_balance_front: float
    name: str = "setup"

    def axle(self, axle: str) -> AxleSetup:
        """The settings of ``"front"`` or ``"rear"``."""
        return {"front": self.front, "rear": self.rear}[axle]

    @classmethod
    def from_dict(cls, data: dict, source: str | Path = "<set-up>") -> Setup:
        """Build and validate a set-up from its file form (units in the key names).

        Raises
        ------
        InputError
            Naming the source, the key and the problem, for a missing or unknown key,
            a non-numeric value or one outside its range.
        """
        table = Table(data, source)
        table.known("schema_version", "name", "brake_balance_front", "front", "rear")
        axles = {axle: _axle_from_table(table.table(axle)) for axle in ("front", "rear")}
        balance = table.number("brake_balance_front", *BRAKE_BALANCE_RANGE)
        return cls(axles["front"], axles["rear"], balance, table.string("name", default="setup"))

    def to_dict(self) -> dict:
        """The file form of the set-up (inverse of :meth:`from_dict`)."""
        data: dict = {"schema_version": 1, "name": self.name}
        data["brake_balance_front"] = self.brake_balance_front
        for axle in ("front", "rear"):
            settings = self.axle(axle)
            table = {
                key: getattr(settings, field) / factor
                for key, (field, factor, _, _) in AXLE_KEYS.items()
            }
            table["damper_clicks"] = str(settings.damper_clicks)
            data[axle] = table
        return data

    def with_values(self, values: dict[str, object]) -> Setup:
        """A copy with parameters changed, by dotted file keys.

        Parameters
        ----------
        values : dict
            e.g. ``{"front.spring_rate_n_per_m": 7.0e4, "brake_balance_front": 0.6}``.
        """
        data = self.to_dict()
        for dotted, value in values.items():
            *tables, key = dotted.split(".")
            target = data
            for table in tables:
                if table not in ("front", "rear") or len(tables) > 1:
                    raise InputError("unknown set-up parameter", key=dotted)
                target = data[table]
            if key not in target:
                raise InputError("unknown set-up parameter", key=dotted)
            target[key] = value
        return Setup.from_dict(data, source="<set-up values>")

    def parameter_names(self) -> list[str]:
        """Every dotted parameter name a study may vary."""
        names = ["brake_balance_front"]
        for axle in ("front", "rear"):
            names += [f"{axle}.{key}" for key in (*AXLE_KEYS, "damper_clicks")]
        return names

    def replace(self, **changes) -> Setup:
        """A copy with dataclass fields replaced (SI values, no unit conversion)."""
        return dataclasses.replace(self, **changes)


def _axle_from_table(table: Table) -> AxleSetup:
    table.known(*AXLE_KEYS, "damper_clicks")
    values = {
        field: factor * table.number(key, low, high, **_default_of(key))
        for key, (field, factor, low, high) in AXLE_KEYS.items()
    }
    return AxleSetup(damper_clicks=table.parsed("damper_clicks", DamperClicks.parse), **values)


def _default_of(key: str) -> dict:
    """``{"default": value}`` for a key a set-up may leave out, else nothing."""
    return {"default": AXLE_DEFAULTS[key]} if key in AXLE_DEFAULTS else {}
