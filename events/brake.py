"""Brake test: launch, first gear to 65.7 km/h, full stop; wheel lock times.

The procedure is docs/procedures.md, "Brake test"; the code is fsae_mbs.events. Usage:
    python events/brake.py [VEHICLE_DIR] [--setup FILE] [--out DIR] [--quick] [--json]
"""

import sys
from pathlib import Path

from fsae_mbs.cli.event_script import main

REFERENCE_CAR = Path(__file__).resolve().parents[1] / "vehicles" / "fsae_reference"

if __name__ == "__main__":
    sys.exit(main("brake", REFERENCE_CAR))
