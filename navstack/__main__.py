"""``python -m navstack``: the same as the ``navstack`` command."""

import sys

from navstack.cli import main

sys.exit(main())
