"""The stability section of the report: the findings of the stability map
(analysis.findings.stability) as a Markdown fragment beside the map figure."""
import os

from analysis.figures.stability import map_figure
from analysis.findings.stability import (LINEAR_UNSTABLE, STABLE, THEORY_OVERLAP_RATIO, UNSTABLE, is_finite,
                                         is_true, measured_limits)
from analysis.records.io import atomic_write_text
from analysis.records.stability_map import read_map
from analysis.report.format import number

TITLE = "### Numerical stability of the pull-off run"
TABLE_HEADER = ("map", "axis value", "stable up to", "unstable from", "measured", "linearised (preload)",
                "linearised (pull-off)", "undamped (preload)", "Rayleigh", "status")


def _num(x):
    return number(x, 3, missing="-")


def _median(values):
    """The upper median (the element at len // 2 of the sorted values)."""
    return sorted(values)[len(values) // 2]


def _counts_paragraph(rows):
    count = {k: sum(1 for r in rows if r["status"] == k) for k in (STABLE, LINEAR_UNSTABLE, UNSTABLE)}
    n_out = sum(1 for r in rows if is_true(r.get("outside_theory")))
    unstable_with_force = sum(1 for r in rows if r["outcome"] == "unstable" and is_finite(r.get("relative_error")))
    return (
        "%d runs (yade_scripts/stability_map.py, made with the linearised guard off so that the run-time guard "
        "is what is measured) over the time-step fraction (of the Rayleigh step of eq 11) and, one at a "
        "time, the surface energy, cohesion energy density, plate speed, Young's modulus and radius: %d "
        "stable, %d beyond the linearised limit but finished (the default guard flags these `unstable` "
        "before they run), %d flagged `unstable` by the run-time guard (blow-up); %d lie outside "
        "small-strain contact theory (preload overlap > %.0f %% of R). No unstable run reports a force "
        "(%d do)." % (len(rows), count[STABLE], count[LINEAR_UNSTABLE], count[UNSTABLE], n_out,
                      100 * THEORY_OVERLAP_RATIO, unstable_with_force))


def _error_paragraph(rows):
    """The largest peak errors of the stable and the beyond-the-limit runs (None: no pulled-off run)."""
    ok = [r for r in rows if r["outcome"] == "pulled-off" and is_finite(r["relative_error"])]
    lin_err = [float(r["relative_error"]) for r in ok if r["status"] == LINEAR_UNSTABLE]
    st_err = [float(r["relative_error"]) for r in ok if r["status"] == STABLE and not is_true(r.get("outside_theory"))]
    if not (st_err or lin_err):
        return None
    n_other = sum(1 for r in rows if r["outcome"] not in ("pulled-off", "unstable"))
    return ("Largest relative error of the peak among the pulled-off runs: %s in the stable runs (within "
            "theory); %s (median %s) in the runs beyond the linearised limit that finished, which is why "
            "the default guard rejects them: a run that is over in a handful of steps cannot blow up, "
            "so the run-time guard alone lets them through. %d runs ended otherwise (plate contact broken "
            "first: weak linear cohesion under gravity)."
            % (_num(max(st_err)) if st_err else "-", _num(max(lin_err)) if lin_err else "-",
               _num(_median(lin_err) if lin_err else None), n_other))


WHOSE_PARAGRAPH = (
    "Whose map: each line varies one value over a range that is the same for every material (the axis "
    "values of the table) and keeps every other value of the parameter file the map was run with (the "
    "study gives it its own, `--params`). Only the plate-speed line at the file's speed ratio is this "
    "material's own point (JKR, at the file's starting surface energy); the other rows are other "
    "materials, and the smallest limit of the table is not this material's. The Summary's recommended "
    "time step takes its stability limit from that point, and where a law has none here (linear "
    "cohesion) from the linearised limit of its own runs.")


RAYLEIGH_PARAGRAPH = (
    "The Rayleigh step is not the stability limit of this scene. What limits the explicit leapfrog is "
    "the stiffest state of the free sphere, at the preload: omega = sqrt((k_ss + k_plate) / m) from "
    "the contact curves' tangent stiffnesses, and with the plate dashpot (damping ratio zeta at that "
    "stiffness) the linearised limit dt_crit = 2 (sqrt(1 + zeta^2) - zeta) / omega. Since "
    "tau / dt_R scales as (E R / gamma)^(1/6), a soft, small or very adhesive particle is unstable "
    "below the Rayleigh step and a stiff one is stable far above it. The kinematic protocol "
    "integrates nothing and has no limit.")


def _ratio_paragraph(limits):
    """Measured limit over the estimates, for the bracketed cases within theory (None: none)."""
    br = [l for l in limits if l["status"] == "bracketed" and l["ratio_measured_to_linearised"]
          and not l["outside_theory"]]
    ratios = sorted(l["ratio_measured_to_linearised"] for l in br)
    if not ratios:
        return None

    def spread(key):
        v = sorted(l["measured_dtf"] / l[key] for l in br if l.get(key))
        return "%.2f (%.2f-%.2f)" % (_median(v), v[0], v[-1]) if v else "-"
    return ("Measured limit (the geometric mean of the last stable and the first unstable fraction, after "
            "bisection) over %d bracketed cases within theory: %.2f (%.2f-%.2f) times the linearised estimate "
            "at the preload with the dashpot, %s times the undamped one (2 / omega), %s times the estimate at "
            "the pull-off stiffness; the Rayleigh step is 1 by definition. The run-time guard fires later "
            "than the linearisation at the stiffest state predicts because a run spends only a few steps "
            "there: the growth must last to blow up."
            % (len(ratios), _median(ratios), ratios[0], ratios[-1], spread("lin_dtf_preload_undamped"),
               spread("lin_dtf_peak")))


def _limits_table(limits):
    # spaced separator cells ("| --- |"), as the report has always printed this table
    lines = ["| " + " | ".join(TABLE_HEADER) + " |", "| " + " | ".join("---" for _ in TABLE_HEADER) + " |"]
    for l in limits:
        cells = (l["map"], "%s = %s" % (l["axis"], _num(l["axis_value"])), _num(l["stable_max_dtf"]),
                 _num(l["unstable_min_dtf"]), _num(l["measured_dtf"]), _num(l["lin_dtf_preload"]),
                 _num(l["lin_dtf_peak"]), _num(l["lin_dtf_preload_undamped"]), "1",
                 l["status"] + (", outside theory" if l["outside_theory"] else ""))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def markdown(rows, limits, figure_name=None):
    """The stability findings as a markdown fragment (no top-level heading: the report's).

    ``rows``: the map's runs (dicts with analysis.findings.stability.MAP_COLUMNS); ``limits``:
    their measured_limits; ``figure_name``: the map figure's file name beside the fragment."""
    paragraphs = [TITLE, _counts_paragraph(rows), WHOSE_PARAGRAPH, _error_paragraph(rows), RAYLEIGH_PARAGRAPH,
                  _ratio_paragraph(limits), _limits_table(limits),
                  "Time steps as fractions of the Rayleigh step. *all-stable*: no instability up to the "
                  "largest fraction tried; *outside theory*: the preload overlap exceeds %.0f %% of the radius "
                  "(small-strain contact theory no longer applies; the runs are made all the same and the "
                  "guard judges them like the others)." % (100 * THEORY_OVERLAP_RATIO)]
    text = "\n\n".join(p for p in paragraphs if p is not None)
    if figure_name:
        text += "\n\n![stability map](%s)" % figure_name
    return text + "\n"


def write_fragment(map_csv, out_dir, name="stability"):
    """Write ``<out_dir>/<name>.md`` (the findings) and ``<out_dir>/<name>_map.png`` (the figure)
    from the map CSV of ``yade_scripts/stability_map.py``; returns {"markdown": path, "figure": path,
    "limits": [...]}.  For the report: include the markdown file, the figure sits beside it."""
    rows = read_map(map_csv)
    limits = measured_limits(rows)
    os.makedirs(out_dir, exist_ok=True)
    fig = os.path.join(out_dir, name + "_map.png")
    map_figure(rows, limits, fig)
    md = os.path.join(out_dir, name + ".md")
    atomic_write_text(md, markdown(rows, limits, os.path.basename(fig)))
    return {"markdown": md, "figure": fig, "limits": limits}
