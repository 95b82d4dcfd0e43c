"""ops of the MIDI Motion add-on (see the package docstring for registration)."""
