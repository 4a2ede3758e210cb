"""``python -m quatplan.app.cli``, the same as ``python -m quatplan``."""

import sys

from . import main

sys.exit(main())
