"""Acceleration event: 75 m from rest with automatic up-shifts.

The procedure is docs/procedures.md, "Acceleration event"; the code is fsae_mbs.events. Usage:
    python events/acceleration.py [VEHICLE_DIR] [--setup FILE] [--out DIR] [--quick] [--json]
"""

import sys
from pathlib import Path

from fsae_mbs.cli.event_script import main

REFERENCE_CAR = Path(__file__).resolve().parents[1] / "vehicles" / "fsae_reference"

if __name__ == "__main__":
    sys.exit(main("acceleration", REFERENCE_CAR))
