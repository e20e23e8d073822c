"""`python -m demircf` runs the command-line interface."""

from demircf.cli import main

raise SystemExit(main())
