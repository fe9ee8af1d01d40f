"""``python -m cli``: the same as the ``pipechain`` command."""

import sys

from cli.main import main

sys.exit(main())
