"""``python -m fsae_mbs.cli``: the ``fsae-mbs`` command without its console script."""

import sys

from fsae_mbs.cli import main

sys.exit(main())
