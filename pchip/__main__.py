"""python -m pchip: see pchip.cli."""
from .cli import main

raise SystemExit(main())
