"""Runs the command line: python3 -m midimotion ..."""

import sys

from .cli import main

sys.exit(main())
