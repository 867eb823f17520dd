"""Ackermann test: steering ratio tau_s on R = 50 m at 4 km/h.

The procedure is docs/procedures.md, "Ackermann test"; the code is fsae_mbs.events. Usage:
    python events/ackermann.py [VEHICLE_DIR] [--setup FILE] [--out DIR] [--quick] [--json]
"""

import sys
from pathlib import Path

from fsae_mbs.cli.event_script import main

REFERENCE_CAR = Path(__file__).resolve().parents[1] / "vehicles" / "fsae_reference"

if __name__ == "__main__":
    sys.exit(main("ackermann", REFERENCE_CAR))
