"""Step-steer series at 50 km/h: understeer gradient K_us.

The procedure is docs/procedures.md, "Step-steer series"; the code is fsae_mbs.events. Usage:
    python events/step_steer.py [VEHICLE_DIR] [--setup FILE] [--out DIR] [--quick] [--json]
"""

import sys
from pathlib import Path

from fsae_mbs.cli.event_script import main

REFERENCE_CAR = Path(__file__).resolve().parents[1] / "vehicles" / "fsae_reference"

if __name__ == "__main__":
    sys.exit(main("step-steer", REFERENCE_CAR))
