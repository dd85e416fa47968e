"""``python -m bendoframe.cli``: the command line."""

import sys

from bendoframe.cli.main import main

sys.exit(main())
