"""Code generation: the TLA+ tables of ``spec/`` become the Python of ``generated/``.

``tla`` parses the modules with tree-sitter-tlaplus and evaluates their constant
definitions, ``extract`` builds the IR of ``ir``, ``validate`` checks it, ``render``
fills the Jinja2 templates, and ``pipeline`` ties these together for
``demircf generate``.
"""
