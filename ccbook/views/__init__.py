"""Views layer: drawing primitives (``plotting``, tubes, tables, ...) and the ipywidgets Explore panel.

Each case's own drawing is its folder's ``view`` module (``ccbook.cases.<name>.view``), built on these.
Only ``views.panel`` (and its ``views.controls``) imports ipywidgets.
"""
