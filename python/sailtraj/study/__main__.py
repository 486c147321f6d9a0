"""``python3 -m sailtraj.study``: the command line of sailtraj.study.cli."""

import sys

from sailtraj.study.cli import main

if __name__ == "__main__":
    sys.exit(main())
