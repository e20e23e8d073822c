"""Layer 5, verification: TLC and SANY, the manifest runner of `make check`, spec and trace
coverage, trace validation, counterexample replay.

Imports the layers below it (`harness`, `runtime`, `planning`, `mission`) and `generated`;
not `sim`, which stands beside it.
"""
