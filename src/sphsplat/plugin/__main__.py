"""``python -m sphsplat.plugin [--force] [--native]``: build the plugin, print its path."""

import sys

from . import build

print(build(force="--force" in sys.argv, quiet=False, native=True if "--native" in sys.argv else None))
