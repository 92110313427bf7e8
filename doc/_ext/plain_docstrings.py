"""
The package's docstrings shown as written: each one a fixed-width block on the API pages.

They are plain text with the paper's formulas in it (``|x|``, ``F^T Y``, ``w_bar theta1``),
not reStructuredText, so each is given to Sphinx as a literal block: read line by line
against the code, the way the code reads them.
"""

from __future__ import annotations


def as_literal(app, what, name, obj, options, lines):
    if not any(line.strip() for line in lines):
        return
    text = [line.rstrip() for line in lines]
    while text and not text[-1]:
        text.pop()
    lines[:] = ['::', ''] + ['    ' + line if line else '' for line in text] + ['']


def setup(app):
    app.connect('autodoc-process-docstring', as_literal)
    return {'parallel_read_safe': True, 'parallel_write_safe': True}
