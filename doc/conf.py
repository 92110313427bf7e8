"""Sphinx configuration: the package's documentation, as rosdoc2 builds a package's doc/."""

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))          # the package, from this source tree
sys.path.insert(0, os.path.join(HERE, '_ext'))

project = 'adaptive_ros'
author = 'adaptive_ros developers'
copyright = '2026, adaptive_ros developers'        # noqa: A001 (Sphinx's name)
release = '0.1.0'

extensions = ['myst_parser', 'sphinx.ext.autodoc', 'sphinx.ext.mathjax',
              'parameter_tables', 'plain_docstrings']
myst_enable_extensions = ['dollarmath', 'colon_fence', 'deflist']
myst_heading_anchors = 3
source_suffix = {'.md': 'markdown', '.rst': 'restructuredtext'}
exclude_patterns = ['_build']
root_doc = 'index'

# The API pages are the docstrings; members in source order, as they are read.
autodoc_member_order = 'bysource'
autodoc_default_options = {'members': True, 'undoc-members': False}
autodoc_typehints = 'none'           # the docstrings give shapes and kinds in words

html_theme = 'furo'
html_title = 'adaptive_ros'
html_static_path = ['_static']
