"""``python -m pyroneld``: the ``pyroneld`` command line (see :mod:`pyroneld.cli`)."""

import sys

from pyroneld.cli import main

sys.exit(main())
