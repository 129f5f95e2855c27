"""What `oqtools plot` drew, read back from matplotlib's figures rather than from the PNG files:
each panel's title and each line's label and data, so that a test holds the plotted values
against frames.csv or sweep.csv (a plot of the wrong column, rows or order fails; a PNG's size
would not)."""
import matplotlib

matplotlib.use("Agg")
from matplotlib.figure import Figure  # noqa: E402

from oqtools import plot  # noqa: E402


def drawn(monkeypatch, argv: list[str]) -> list[dict]:
    """Runs `oqtools plot ARGV` in this process; per saved figure, per axes: {"title", "lines":
    {label: (xs, ys)}} (lines without a label, like the reference's, under their matplotlib name)."""
    figures = []
    save = Figure.savefig

    def keep(self, *args, **kw):
        figures.append(self)
        return save(self, *args, **kw)
    monkeypatch.setattr(Figure, "savefig", keep)
    assert plot.main([str(a) for a in argv]) == 0
    return [[{"title": ax.get_title(),
              "lines": {ln.get_label(): ([float(x) for x in ln.get_xdata()], [float(y) for y in ln.get_ydata()])
                        for ln in ax.get_lines()}}
             for ax in fig.axes] for fig in figures]
