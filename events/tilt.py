"""Tilt-table test: normal forces against platform angle to 60 deg.

The procedure is docs/procedures.md, "Tilt test"; the code is fsae_mbs.events. Usage:
    python events/tilt.py [VEHICLE_DIR] [--setup FILE] [--out DIR] [--quick] [--json]
"""

import sys
from pathlib import Path

from fsae_mbs.cli.event_script import main

REFERENCE_CAR = Path(__file__).resolve().parents[1] / "vehicles" / "fsae_reference"

if __name__ == "__main__":
    sys.exit(main("tilt", REFERENCE_CAR))
