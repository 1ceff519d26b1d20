"""matplotlib for the figures: imported when the first one is drawn, so bad input
fails fast, and on the Agg back end (files only, no display)."""


def pyplot():
    """matplotlib.pyplot on the Agg back end (files only, no display)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt
