import sys

from hpmodel.cli import main

sys.exit(main())
