"""``python -m egress_flow.validation CASE [--resolution N] [--single] --out DIR`` (as ``egress validate``)."""

from __future__ import annotations

import sys

from .command import main

if __name__ == "__main__":
    sys.exit(main())
