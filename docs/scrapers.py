"""The gallery's figure scraper (``sphinx_gallery_conf["image_scrapers"]`` in conf.py)."""

from __future__ import annotations


def held_figures(block, block_vars, gallery_conf):
    """sphinx-gallery scraper: the matplotlib figures a code block leaves in the example's variables.

    ``Solution.plot()`` and ``Simulation.plot()`` return figures that pyplot does not hold (the
    caller does), so the stock scraper, which asks pyplot, would miss them; a notebook shows them
    as the cell's value.  Each figure is drawn once, in the block that first holds it; the figures
    pyplot holds are left to the stock scraper, which comes after this one.
    """
    import matplotlib.pyplot as plt
    from matplotlib.figure import Figure
    from sphinx_gallery.scrapers import figure_rst

    seen = _SHOWN.setdefault(block_vars["src_file"], set())
    figures = []
    for value in list(block_vars["example_globals"].values()):
        if isinstance(value, dict):
            held = value.values()
        else:
            held = value if isinstance(value, (list, tuple)) else (value,)
        figures += [f for f in held if isinstance(f, Figure) and id(f) not in seen and not _pyplot_holds(f, plt)]
    paths = []
    for fig in figures:
        seen.add(id(fig))
        path = next(block_vars["image_path_iterator"])
        fig.savefig(path, dpi=100)
        paths.append(path)
    return figure_rst(paths, gallery_conf["src_dir"])


#: per example file, the ids of the figures already drawn
_SHOWN: dict[str, set] = {}


def _pyplot_holds(fig, plt) -> bool:
    number = getattr(fig, "number", None)
    return number is not None and plt.fignum_exists(number) and plt.figure(number) is fig
