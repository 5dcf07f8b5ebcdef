"""``python -m ddmr``: the command line of ddmr.cli (``python -m ddmr run --help``)."""
import sys

from .cli import main

__all__ = []

if __name__ == "__main__":
    sys.exit(main())
