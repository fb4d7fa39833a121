"""``python -m pilesim.bench``."""

from .command import main

raise SystemExit(main())
