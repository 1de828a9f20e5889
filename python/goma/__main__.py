"""``python -m goma sweep GRID --out DIR [--ray ADDRESS]``: the package's command line (what
``goma sweep`` runs)."""

from __future__ import annotations

import sys
from typing import Optional, Sequence

from .sweeps import main as sweep_main

COMMANDS = {"sweep": sweep_main}


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Run the command named first in ``argv`` (default: the command line)."""
    args = list(sys.argv[1:] if argv is None else argv)
    if not args or args[0] not in COMMANDS:
        print(f"usage: python -m goma {{{','.join(COMMANDS)}}} ...  (python -m goma sweep --help)", file=sys.stderr)
        return 2
    return COMMANDS[args[0]](args[1:])


if __name__ == "__main__":
    sys.exit(main())
