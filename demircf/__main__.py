"""`python -m demircf` runs the command-line interface."""

from demircf.cli.main import main

raise SystemExit(main())
