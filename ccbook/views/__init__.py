"""Views layer: matplotlib drawings (``plotting``, per-example views) and the ipywidgets Explore panel.

Only this layer imports matplotlib at module level and only ``views.panel`` imports ipywidgets.
"""
