"""Skidpad: limit entry speed, first-circle time, steady figures.

The procedure is docs/procedures.md, "Skidpad"; the code is fsae_mbs.events. Usage:
    python events/skidpad.py [VEHICLE_DIR] [--setup FILE] [--out DIR] [--quick] [--json]
"""

import sys
from pathlib import Path

from fsae_mbs.cli.event_script import main

REFERENCE_CAR = Path(__file__).resolve().parents[1] / "vehicles" / "fsae_reference"

if __name__ == "__main__":
    sys.exit(main("skidpad", REFERENCE_CAR))
