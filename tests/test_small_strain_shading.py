"""The paper-grid figures (fig2a, fig3) shade the surface energies outside small strain: where the
JKR contact radius at zero overlap a_0 = (4 pi gamma R*^2 / E*)^(1/3) exceeds SMALL_STRAIN_RATIO
(0.1) of the particle radius (docs/physics.md; issue 16's wording item)."""
import os
import sys

import matplotlib.figure
import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from numerics import bisect  # noqa: E402
from test_reduce import write_run  # noqa: E402

from analysis import figures  # noqa: E402
from analysis.figures import paper, style  # noqa: E402
from analysis.records import reduce  # noqa: E402

E_EFF, R_EFF, R_PART = 4e8 / 3, 25e-6, 50e-6     # the default glass beads
LABEL_START = "outside small strain"


def expected_limit():
    """gamma where a_0/R = 0.1, by bisection of the typed a_0 (not the module's inversion)."""
    return bisect(lambda g: (4.0 * np.pi * g * R_EFF ** 2 / E_EFF) ** (1.0 / 3.0) / R_PART - 0.1, 1e-3, 1e3)


def test_limit_gamma_is_where_a0_over_R_crosses_the_ratio():
    """Default material: gamma = (0.1 R)^3 E* / (4 pi R*^2) = 2.1221 J/m2."""
    got = paper.small_strain_limit_gamma(E_EFF, R_EFF, R_PART)
    assert got == pytest.approx(expected_limit(), rel=1e-12), "expected %.6g J/m2, got %.6g" % (expected_limit(), got)
    assert got == pytest.approx(2.1221, rel=1e-4), "expected 2.1221 J/m2, got %.6g" % got


@pytest.fixture(scope="module")
def spans(tmp_path_factory):
    """The shaded spans of fig2a and fig3 drawn from runs at gamma = 0.5, 10, 100 J/m2: {figure:
    [(label, x start, x end) per span]}, read from the matplotlib figures as they are saved."""
    root = tmp_path_factory.mktemp("strain")
    runs = root / "runs"
    for g in (0.5, 10.0, 100.0):
        write_run(str(runs), "run_%g" % g, parameter=g, dt_fraction=0.02)
    df = reduce.reduce_runs(str(runs))
    out = {}
    real = matplotlib.figure.Figure.savefig
    for name in ("fig2a", "fig3"):
        seen = out[name] = []

        def savefig(fig, *args, **kwargs):
            for ax in fig.axes:
                for patch in ax.patches:
                    xy = np.asarray(patch.get_xy() if hasattr(patch, "get_xy") and not hasattr(patch, "get_width")
                                    else [(patch.get_x(), 0), (patch.get_x() + patch.get_width(), 0)], float)
                    seen.append((str(patch.get_label() or ""), float(xy[:, 0].min()), float(xy[:, 0].max())))
            return real(fig, *args, **kwargs)
        with pytest.MonkeyPatch.context() as mp:
            mp.setattr(matplotlib.figure.Figure, "savefig", savefig)
            with style.only_formats(["png"]):
                figures.make_all_figures(df, str(root / name), only=[name])
    return out


@pytest.mark.parametrize("name", ["fig2a", "fig3"])
def test_shaded_range_starts_where_a0_over_R_crosses_the_ratio(spans, name):
    """One labelled span per figure, from the crossing (2.1221 J/m2) to the largest gamma swept (100)."""
    labelled = [s for s in spans[name] if s[0].startswith(LABEL_START)]
    assert len(labelled) == 1, "%s: expected one span labelled %r, got %s" % (name, LABEL_START, spans[name])
    _, start, end = labelled[0]
    assert start == pytest.approx(expected_limit(), rel=1e-9), "%s: expected the span to start at %.6g J/m2, got %.6g" % (
        name, expected_limit(), start)
    assert end == pytest.approx(100.0, rel=1e-12), "%s: expected the span to end at 100 J/m2, got %.6g" % (name, end)
    assert "a_0/R$ > 0.1" in labelled[0][0], "%s: expected the legend to name a0/R > 0.1, got %r" % (name, labelled[0][0])
