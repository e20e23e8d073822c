"""The top layer, the `demircf` command: one module per sub-command, each with `register`.

The one layer of `demircf` that may import `sim`, `bench` and `codegen`.
"""
