"""``python -m hpmodel``: the command line (:func:`hpmodel.cli.main`)."""

import sys

from hpmodel.cli import main

sys.exit(main())
