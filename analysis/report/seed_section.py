"""The report's text about the ``seed`` protocol: what its runs show stage by stage (snap-in,
seated, lift-off, hanging), from the classification of :mod:`analysis.findings.seed`.

Every sentence is built from counts and force ranges of the classified runs, and names the table
that lists them.
"""
import math

from analysis.findings import seed as seed_findings
from analysis.physics.catalogue import LAW_DISPLAY_NAME
from analysis.report.format import markdown_table, number, percent

#: The laws in the order the text takes them.
LAW_ORDER = ("jkr", "linear", "dmt", "hertz")
#: What the analytic first-contact tension is, per law (analysis.findings.seed.first_contact_force).
FIRST_CONTACT_WORDS = {"jkr": "(8/9) F_c, the stable-branch force at zero overlap",
                       "dmt": "F_c, the constant DMT adhesion", "linear": "0 at zero overlap",
                       "hertz": "0 at zero overlap"}
TABLE_GROUPS = "Table S1"   # the seed runs by law and course
TABLE_RUNS = "Table S2"     # the seed runs that left their socket


def _span(pair, digits=4):
    """'a' or 'a–b' of a (min, max) pair; '–' if NaN."""
    lo, hi = pair
    if not (math.isfinite(lo) and math.isfinite(hi)):
        return "–"
    a, b = number(lo, digits), number(hi, digits)
    return a if a == b else "%s–%s" % (a, b)


def _deviation(pair):
    """The largest |ratio - 1| of a (min, max) pair of ratios, relative ('1.4e-07')."""
    lo, hi = pair
    return number(max(abs(lo - 1.0), abs(hi - 1.0)), 2) if math.isfinite(lo) and math.isfinite(hi) else "–"


def _counts(d):
    return ", ".join("%s %d" % (k, v) for k, v in sorted(d.items())) or "none"


def _laws(runs):
    present = {x["law"] for x in runs}
    return [l for l in LAW_ORDER if l in present] + sorted(present - set(LAW_ORDER))


def _of(runs, course=None, law=None):
    return [x for x in runs if (course is None or x.get("course") == course) and (law is None or x["law"] == law)]


def _lifted(runs):
    return [x for x in runs if x.get("lift_off_step") is not None]


def _sockets(runs):
    """'socket adhesion off 6' etc.: the runs' simulation.socket_adhesion, counted."""
    c = {}
    for x in runs:
        key = "socket adhesion %s" % (x.get("socket_adhesion") or "unknown")
        c[key] = c.get(key, 0) + 1
    return _counts(c)


def seed_summary(seed):
    """The summary's bullet about the seed runs."""
    runs, W = seed["runs"], seed["weight_N"]
    if not runs:
        return ["- No `seed` run (the paper's set-up) is in this data set."]
    seated, lifted = _of(runs, seed_findings.SEATED), _lifted(runs)
    hanging = _of(runs, seed_findings.HANGING)
    text = "- The `seed` protocol (the paper's set-up), stage by stage from the logs of its %d runs: " % len(runs)
    parts = []
    if seated:
        s = seed_findings.stage_summary(seated, W)
        parts.append("%d stayed seated (%s) and measure the pull-off, F_c within %s"
                     % (len(seated), _sockets(seated), _deviation(s["seated_peak_over_reference"])))
    if lifted:
        s = seed_findings.stage_summary(lifted, W)
        first = [x["first_contact_N"] / x["reference_N"] for x in lifted if x["reference_N"] > 0]
        parts.append("%d lifted off their socket (%s); in %d of them the largest tension is the snap-in at the "
                     "first contact step, %s × F_c (the analytic first-contact force: %s × F_c), not the weight "
                     "W = %s N" % (len(lifted), _sockets(lifted), s["peak_at"].get(seed_findings.PEAK_SNAP_IN, 0),
                                   _span(_snap_in_ratio(lifted)), _span((min(first), max(first))) if first else "–",
                                   number(W, 3)))
    parts.append("%s reached a hanging state" % ("none" if not hanging else "%d" % len(hanging)))
    return [text + "; ".join(parts) + "."]


def _snap_in_ratio(runs):
    """(min, max) of the snap-in tension over F_c of the runs whose peak is the snap-in."""
    r = [x["snap_in_N"] / x["reference_N"] for x in runs
         if x.get("peak_at") == seed_findings.PEAK_SNAP_IN and x["reference_N"] > 0]
    return (min(r), max(r)) if r else (math.nan, math.nan)


def _intro(seed, particle="one 100 µm glass bead"):
    return ["### What the `seed` protocol measures", "",
            "The paper's procedure seats each sphere in a hole of a plate and pulls the upper plate away; the "
            "force it reports is the largest contact force once the lower particle \"is attracted from the other "
            "one\". Each `seed` run's log (status ok, positive force) shows which stages the run went through "
            "(`analysis/findings/seed.py`): **snap-in**, the first logged step with the sphere-sphere contact "
            "on, whose tension is compared with the law's force at a new contact (JKR: (8/9) F_c; linear "
            "cohesion: 0) and with the analytic curve at the logged overlap; **seated**, both spheres on their "
            "sockets, where the largest tension is a pull-off, to compare with F_c; **lift-off**, the first step "
            "in contact with the lower sphere off its socket; **hanging**, a stretch of at least %d logged rows "
            "off the socket, lasting to the end of that stretch, with the tension within %s of the weight "
            "W = m g at every row (Newton's law for the lower sphere, m (g + Δv/Δt) over the stretch, beside it). "
            "%s weighs W = %s N (m = %s kg)."
            % (seed_findings.MIN_HANGING_ROWS, percent(seed_findings.HANGING_TOLERANCE), particle[:1].upper() + particle[1:],
               number(seed["weight_N"], 3),
               number(seed["mass_kg"], 3)), ""]


def _seated_lines(runs, W):
    seated = _of(runs, seed_findings.SEATED)
    if not seated:
        return ["- **Seated**: no run stayed on its socket throughout (%s)." % TABLE_GROUPS, ""]
    out = ["- **Seated** (%d runs; %s; outcomes %s): the lower sphere was on its socket at every logged step in "
           "contact (%s)." % (len(seated), _sockets(seated), _counts(seed_findings.stage_summary(seated, W)["by_outcome"]),
                              TABLE_GROUPS)]
    for law in _laws(seated):
        grp = _of(seated, law=law)
        s = seed_findings.stage_summary(grp, W)
        vs_first = ("; %s × it, the logged first contact lying at a small positive overlap" % _span(
            s["snap_in_over_first_contact"], 3)) if all(x["first_contact_N"] > 0 for x in grp) else ""
        out.append("  %s (%d): snap-in tension %s × F_c (analytic %s%s; %s × the analytic curve at the logged "
                   "overlap); largest tension while seated F_c within %s, at a seated step in %d of %d runs."
                   % (_law(law), s["runs"], _span(s["snap_in_over_reference"], 3), FIRST_CONTACT_WORDS.get(law, "–"),
                      vs_first, _span(s["snap_in_over_curve"], 6), _deviation(s["seated_peak_over_reference"]),
                      s["peak_at"].get(seed_findings.PEAK_SEATED, 0), s["runs"]))
    return out + [""]


def _law(law):
    name = LAW_DISPLAY_NAME.get(law, law)
    return name[:1].upper() + name[1:]


def _lifted_lines(runs, W):
    lifted = _lifted(runs)
    if not lifted:
        return ["- **Lift-off**: no run left its socket.", ""]
    s = seed_findings.stage_summary(lifted, W)
    n_snap = s["peak_at"].get(seed_findings.PEAK_SNAP_IN, 0)
    final = [x["final_N"] for x in lifted if x.get("final_N") is not None]
    compressed = [F for F in final if F > 0]
    tension = [F for F in final if F <= 0]
    return ["- **Lift-off** (%d runs; %s; outcomes %s; %s): the lower sphere left its socket %s steps after the "
            "first contact, pulled up by the snap-in tension (%s × W). In %d of the %d runs the largest tension is "
            "at the first contact step: the snap-in, %s × F_c (%s × the law's first-contact force, %s), "
            "not the weight and inertia of a hanging sphere. At the last logged step %d of them had the sphere-sphere "
            "contact in compression (force %s N), not in tension as a hanging sphere's contact would be%s."
            % (len(lifted), _sockets(lifted), _counts(s["by_outcome"]), TABLE_RUNS, _span(s["lift_off_after_steps"]),
               _span((min(x["snap_in_N"] for x in lifted) / W, max(x["snap_in_N"] for x in lifted) / W), 3),
               n_snap, len(lifted), _span(_snap_in_ratio(lifted)), _span(s["snap_in_over_first_contact"], 5),
               "; ".join(FIRST_CONTACT_WORDS.get(l, "–") for l in _laws(lifted)), len(compressed),
               _span((min(compressed), max(compressed)), 3) if compressed else "–",
               "; %d in tension (%s N)" % (len(tension), _span((min(tension), max(tension)), 3)) if tension else ""),
            ""]


def _hanging_lines(runs, W):
    lifted, hanging = _lifted(runs), _of(runs, seed_findings.HANGING)
    if not hanging:
        return ["- **Hanging**: none of the %d runs that left their socket reached a hanging state (no stretch of "
                "%d or more rows off the socket with the tension within %s of W to its end). That holds by "
                "construction for the accuracy-driven schedule, which stops a run once the lower sphere is "
                "simulation.gap_margin_ratio off its socket; the constant plane speed goes on to the end state, "
                "jammed against the upper plate or hanging (params/paper_holes.yaml, its own report section)."
                % (len(lifted), seed_findings.MIN_HANGING_ROWS, percent(seed_findings.HANGING_TOLERANCE)), ""]
    t = [x["hanging"]["tension_N"] / W for x in hanging]
    n = [x["hanging"]["newton_N"] / W for x in hanging if math.isfinite(x["hanging"]["newton_N"])]
    return ["- **Hanging** (%d of the %d runs that left their socket; %s): the contact carried %s × W over "
            "%s logged rows (Newton's m (g + Δv/Δt) over the same rows: %s × W)%s."
            % (len(hanging), len(lifted), TABLE_RUNS, _span((min(t), max(t)), 3),
               _span((min(x["hanging"]["rows"] for x in hanging), max(x["hanging"]["rows"] for x in hanging))),
               _span((min(n), max(n)), 3) if n else "–",
               "; their largest tension is elsewhere: %s" % _counts(seed_findings.stage_summary(hanging, W)["peak_at"])),
            ""]


def _lifted_table(runs, W):
    rows = []
    for x in _lifted(runs):
        h = x.get("hanging")
        rows.append([x["run_id"], x["law"], number(x["parameter"]), percent(x["dt_fraction"]), x["outcome"],
                     x["snap_in_step"], number(x["snap_in_N"], 4), number(x["first_contact_N"], 4), x["lift_off_step"],
                     "%s–%s: %s" % (h["first_step"], h["last_step"], number(h["tension_N"] / W, 3)) if h else "–",
                     number(x["peak_N"], 4), x.get("peak_at") or "–", number(x["reference_N"], 4),
                     number(x.get("final_N"), 3)])
    return markdown_table(["run", "law", "parameter", "step", "outcome", "first contact step", "snap-in tension [N]",
                           "analytic first contact [N]", "lift-off step", "hanging steps: tension / W",
                           "largest tension [N]", "at", "F_c [N]", "final force [N]"], rows)


def _groups_table(runs, W):
    rows = []
    for law in _laws(runs):
        for course in seed_findings.COURSES:
            grp = _of(runs, course, law)
            if not grp:
                continue
            s = seed_findings.stage_summary(grp, W)
            rows.append([law, course, s["runs"], _counts(s["by_outcome"]), _span(s["snap_in_over_reference"], 4),
                         _span(s["snap_in_over_curve"], 6), _span(s["peak_over_reference"], 7),
                         _span(s["peak_over_weight"], 3), _counts(s["peak_at"])])
    return markdown_table(["law", "course", "runs", "outcomes", "snap-in / F_c", "snap-in / curve at its overlap",
                           "largest tension / F_c", "largest tension / W", "largest tension at"], rows)


def seed_protocol(seed, particle="one 100 µm glass bead"):
    """The section's part about the seed protocol: the stages, their forces and counts, two tables
    (``particle``: how the text names one particle)."""
    out = _intro(seed, particle)
    runs, W = seed["runs"], seed["weight_N"]
    if not runs:
        return out + ["No `seed` run with a measured force is in this data set: the comparison could not be made.", ""]
    no_log = _of(runs, seed_findings.NO_LOG)
    out += ["From the logs of the %d `seed` runs:" % len(runs), ""]
    out += _seated_lines(runs, W) + _lifted_lines(runs, W) + _hanging_lines(runs, W)
    if no_log:
        out += ["%d run(s) had no readable log and are not classified." % len(no_log), ""]
    out += ["**%s**: the seed runs by law and course (the ratios: min–max over the group):" % TABLE_GROUPS, "",
            _groups_table(runs, W), ""]
    if _lifted(runs):
        out += ["**%s**: the seed runs that left their socket, with the force at each stage (snap-in: the tension "
                "at the first logged contact step, beside the law's analytic first-contact force; lift-off: the "
                "first logged step off the socket, one less than the summary's `lift_off_step`, which counts the "
                "steps done; F_c the analytic pull-off; W = %s N; final force signed, positive compressive):"
                % (TABLE_RUNS, number(W, 3)), "", _lifted_table(runs, W), ""]
    return out


def time_step_note(seed):
    """The parenthesis after the convergence verdicts: what the seed groups' converged force is."""
    runs = seed["runs"]
    if not runs:
        return ""
    seated, lifted = _of(runs, seed_findings.SEATED), _lifted(runs)
    return (" (the `seed` groups are made of its usable runs: %d runs stayed seated and measure the pull-off; the "
            "%d that lifted off their socket are not usable, and their largest tension is the snap-in, not a "
            "hanging sphere's weight: see \"What the `seed` protocol measures\")" % (len(seated), len(lifted)))
