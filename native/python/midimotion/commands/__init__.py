"""Sub-commands of the ``midimotion`` command line, one module each (see cli.py)."""
