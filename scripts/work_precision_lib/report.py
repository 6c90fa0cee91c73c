"""The work-precision page: errors against the references, observed orders, plots, headline."""
import datetime
import math
import os
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ERRORS = {  # quantity: what it is (the page's words)
    "coupled": {"centre_p": "centre pressure at 0.2 ms", "wall_p": "hole-wall probe pressure at 0.2 ms",
                "hole_p": "hole-average pressure at 0.25 ms", "gas_work": "gas work at 0.25 ms",
                "solid_work": "solid external work at 0.25 ms",
                "kinetic": "solid kinetic energy at 0.25 ms"},
    "gas": {"centre_p": "centre pressure at 0.2 ms", "hole_p": "hole-average pressure at 0.2 ms",
            "peak": "largest G-node pressure up to 0.2 ms (against the finest explicit run)"},
    "flow": {"centre_p": "centre pressure at 0.2 ms",
             "hole_p": "charge-region average pressure at 0.2 ms"},
    "g3": {"decay": "mode's decay a(T)/a(T/2)"},
    "g4": {"l1": "density's L1 error over the mass (the error itself)"},
    "solid": {"u_l2": "RMS of |u - u_Lamé| / u_Lamé(a) (the error itself)"},
    "s1": {"u_rms": "RMS of |u - u_exact| / u_exact(0) (the error itself)"},
}
MISMATCH_TARGET = 1e-2  # issue 13: the interface-work mismatch aimed at


def rel(v, ref):
    if v is None or ref is None or not all(map(math.isfinite, (v, ref))):
        return float("nan")
    return abs(v - ref) / abs(ref) if ref != 0 else abs(v)


def reference_value(scene, point, records, q):
    if q == "peak":  # no closed form: the finest explicit run
        explicit = [p for p in scene.points if p.line == "explicit"]
        if not explicit:
            return None
        ref = records[min(explicit, key=lambda p: p.value).id]
        return ref["q"].get(q) if ref["status"] == "completed" else None
    if point.reference == "exact":
        return scene.exact.get(q, 0.0)
    if point.reference.startswith("richardson:"):  # first order, the step halved: 2 v_fine - v_coarse
        coarse, fine = (records.get(i) for i in point.reference.split(":", 1)[1].split(","))
        if not (coarse and fine and coarse["status"] == fine["status"] == "completed"):
            return None
        return 2.0 * fine["q"].get(q, float("nan")) - coarse["q"].get(q, float("nan"))
    ref = records.get(point.reference if point.reference != "self" else point.id)
    return ref["q"].get(q) if ref and ref["status"] == "completed" else None


def errors(scene, records):
    out = {}
    for p in scene.points:
        rec = records[p.id]
        out[p.id] = {q: (rel(rec["q"].get(q), reference_value(scene, p, records, q))
                         if rec["status"] == "completed" and p.reference != "self" else float("nan"))
                     for q in ERRORS[scene.kind]}
    return out


def lines_of(scene):
    lines = {}
    for p in scene.points:
        if p.reference != "self":
            lines.setdefault(p.line, []).append(p)
    return lines


def orders(scene, records, errs, q):
    """Observed order between consecutive points of each line, in the line's own setting."""
    out = {}
    for line, pts in lines_of(scene).items():
        if all(p.id in p.reference.split(":", 1)[-1].split(",") for p in pts):
            continue  # the runs of a Richardson reference: their order is 1 by construction
        pts = sorted((p for p in pts if records[p.id]["status"] == "completed"),
                     key=lambda p: -p.value)
        vals = []
        for a, b in zip(pts, pts[1:]):
            ea, eb = errs[a.id][q], errs[b.id][q]
            if a.value > 0 and b.value > 0 and a.value != b.value and ea > 0 and eb > 0:
                vals.append(math.log(ea / eb) / math.log(a.value / b.value))
        out[line] = vals
    return out


def plot(scene, records, errs, q, folder, name, ylabel):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    top = max([e[q] for e in errs.values() if math.isfinite(e[q]) and e[q] > 0] or [1.0]) * 3
    for line, pts in lines_of(scene).items():
        ok = [p for p in pts if records[p.id]["status"] == "completed" and errs[p.id][q] > 0]
        bad = [p for p in pts if records[p.id]["status"] != "completed"]
        for ax, t in zip(axes, ("wall", "cpu")):
            if ok:
                (h,) = ax.loglog([records[p.id][t] for p in ok], [errs[p.id][q] for p in ok], "o-",
                                 label=line)
                colour = h.get_color()
            else:
                colour = "k"
            if bad:
                ax.loglog([records[p.id][t] for p in bad], [top] * len(bad), "x", color=colour, ms=9,
                          label=f"{line}: did not complete" if not ok else None)
    for ax, t in zip(axes, ("wall time (s)", "CPU time (s)")):
        ax.set_xlabel(t)
        ax.grid(True, which="both", alpha=0.3)
        if scene.target and q == scene.headline:
            ax.axhline(scene.target, color="grey", ls="--", lw=1)
    axes[0].set_ylabel(ylabel)
    axes[1].legend(fontsize=7, loc="best")
    fig.suptitle(f"{scene.title}: {ylabel} (x at the top: run did not complete)", fontsize=9)
    path = os.path.join(folder, name)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def local(message):
    """A run's message without the machine's paths (the page must not point outside the tree)
    and on one table row."""
    return re.sub(r"(/[^\s/]+)+/", "", message).replace("|", "/").replace("\n", " ")


def fmt(x, spec=".3g"):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "—"
    return format(x, spec)


def measured_against_own_line(scene, p):
    """True for a point whose reference is the finest point of its own line (a resolution
    sweep): its error says how far the line has converged, not how far it is from the answer,
    so it cannot win the headline."""
    ref = next((q for q in scene.points if q.id == p.reference), None)
    return ref is not None and ref.line == p.line


def headline(scene, records, errs):
    ok = []
    for p in scene.points:
        rec = records[p.id]
        if p.reference == "self" or rec["status"] != "completed" or measured_against_own_line(scene, p):
            continue
        e = errs[p.id][scene.headline]
        if not (math.isfinite(e) and e < scene.target):
            continue
        if scene.kind == "coupled" and not rec["q"].get("mismatch", 1.0) < MISMATCH_TARGET:
            continue
        ok.append(p)
    what = ERRORS[scene.kind][scene.headline]
    cond = f"the {what} within {scene.target:.2g}" + (
        f" and an interface-work mismatch below {MISMATCH_TARGET:.0%}" if scene.kind == "coupled" else "")
    if not ok:
        return f"**{scene.title}**: no run reached {cond}."
    best = min(ok, key=lambda p: records[p.id]["wall"])
    rec = records[best.id]
    extra = (f", mismatch {rec['q']['mismatch']:.2%}" if scene.kind == "coupled" else "")
    return (f"**{scene.title}**: the fastest run with {cond} is **{best.line}** at {best.param} = "
            f"{best.value:.4g}: {rec['wall']:.1f} s wall, {rec['cpu']:.1f} s CPU (error "
            f"{errs[best.id][scene.headline]:.2e}{extra}).")


def fastest_within(scene, records, errs, first_word):
    ok = [p for p in scene.points if p.line.split()[0] == first_word and
          records[p.id]["status"] == "completed" and errs[p.id][scene.headline] < scene.target]
    return min(ok, key=lambda p: records[p.id]["wall"]) if ok else None


def comparison(scene, records, errs):
    """The cost of each of scene.compare's integrators to the target, and their ratio, all
    measured in this run of the report (issue 13, item 4)."""
    if not scene.compare:
        return []
    slow, fast = (fastest_within(scene, records, errs, w) for w in scene.compare)
    cond = f"the {ERRORS[scene.kind][scene.headline]} within {scene.target:.2g}"

    def cost(p):
        r = records[p.id]
        return (f"{p.line} at {p.param} = {p.value:.4g}, {r['wall']:.2f} s wall and {r['cpu']:.2f} s "
                f"CPU (error {errs[p.id][scene.headline]:.2e})")
    if slow is None or fast is None:
        missing = [w for w, p in zip(scene.compare, (slow, fast)) if p is None]
        stopped = [p for p in scene.points if p.line.split()[0] in missing and
                   records[p.id]["status"] != "completed"]
        return [f"**{' and '.join(missing).capitalize()}: no run reached {cond}** in this run of "
                f"the report ({len(stopped)} did not complete: see the table)" +
                (f"; {cost(slow if fast is None else fast)}." if (slow or fast) else "."), ""]
    rs, rf = records[slow.id], records[fast.id]
    return [f"**To {cond}: {scene.compare[1]} {rs['wall'] / rf['wall']:.2f}x faster than "
            f"{scene.compare[0]} in wall time, {rs['cpu'] / rf['cpu']:.2f}x in CPU time** (the whole "
            f"process, in this run of the report): {cost(slow)}; {cost(fast)}.", ""]


def table(scene, records, errs):
    qs = list(ERRORS[scene.kind])
    head = ["line", "setting", "value", "status", "wall (s)", "CPU (s)"] + [f"err {q}" for q in qs]
    if scene.kind == "coupled":
        head += ["mismatch", "budget", "solid balance", "windows", "iterations", "fragments"]
    else:
        head += ["balances (largest)"]
    rows = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for p in sorted(scene.points, key=lambda p: (p.line, -p.value)):
        r = records[p.id]
        cells = [p.line, p.param, f"{p.value:.4g}", r["status"] if r["status"] == "completed"
                 else f"**{r['status']}**: {local(r.get('message', ''))[:160]}", fmt(r["wall"], ".1f"),
                 fmt(r["cpu"], ".1f")] + [fmt(errs[p.id][q], ".2e") for q in qs]
        q = r.get("q", {})
        if scene.kind == "coupled":
            cells += [fmt(q.get("mismatch"), ".2%"), fmt(q.get("budget"), ".2e"),
                      fmt(q.get("solid.energy_balance_error"), ".1e"), fmt(q.get("windows"), "d"),
                      fmt(q.get("iterations"), ".0f"), fmt(q.get("fragments"), ".0f")]
        else:
            bal = [v for k, v in q.items() if "balance_error" in k and isinstance(v, float)]
            cells += [fmt(max(bal) if bal else None, ".1e")]
        rows.append("| " + " | ".join(cells) + " |")
    return rows


def order_table(scene, records, errs):
    rows = ["| line | quantity | observed orders, coarse to fine |", "|---|---|---|"]
    for q in ERRORS[scene.kind]:
        for line, vals in orders(scene, records, errs, q).items():
            if vals:
                rows.append(f"| {line} | {q} | {', '.join(f'{v:.2f}' for v in vals)} |")
    return rows


def omp_environment():
    omp = [f"{k}={v}" for k, v in sorted(os.environ.items()) if k.startswith(("OMP_", "GOMP_"))]
    return ", ".join(omp) if omp else "none set (the coupler's defaults)"


def machine(env, records):
    loads = [r["load_before"] for r in records.values()] + [r["load_after"] for r in records.values()]
    wall = sum(r["wall"] for r in records.values())
    return [f"* Programs: the release build's `coupler` and participants, {env.version}; build "
            f"{env.flags}.",
            f"* Machine: {env.cpu}, {env.cores} cores; load average (1 min) during the runs "
            f"{min(loads):.1f}-{max(loads):.1f} (`os.getloadavg` before and after each run); "
            f"OpenMP environment: {omp_environment()}.",
            f"* {len(records)} runs, {wall / 60:.1f} min of wall time, made "
            f"{datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC, one run at a time."]


def write(scenes, records, env, doc, quick):
    folder = os.path.join(os.path.dirname(doc), "work-precision")
    os.makedirs(folder, exist_ok=True)
    out = ["# Work-precision report: error against run time", "",
           "Generated by `/usr/bin/python3 scripts/work_precision.py --build` (every figure below is "
           "that script's; do not edit this page by hand)." + (" **Quick mode: a trial, not the report.**"
                                                                if quick else ""), ""]
    out += ["## Headline", ""]
    all_errs = {s.key: errors(s, records) for s in scenes}
    out += ["* " + headline(s, records, all_errs[s.key]) for s in scenes] + [""]
    out += ["## Machine, load and build", ""] + machine(env, records) + [""]
    out += how_made()
    for s in scenes:
        errs = all_errs[s.key]
        out += [f"## {s.title}", ""] + [f"{n}" for n in s.notes] + [""]
        out += comparison(s, records, errs)
        png = plot(s, records, errs, s.headline, folder, f"{s.key}-{s.headline}.png",
                   f"relative error of the {ERRORS[s.kind][s.headline]}")
        out += [f"![{s.title}](work-precision/{os.path.basename(png)})", ""]
        if s.kind == "coupled":
            for q in ("gas_work", "kinetic"):
                png = plot(s, records, errs, q, folder, f"{s.key}-{q}.png",
                           f"relative error of the {ERRORS[s.kind][q]}")
                out += [f"![{s.title}, {q}](work-precision/{os.path.basename(png)})", ""]
        out += ["Observed orders (between consecutive points of a line, in its own setting):", ""]
        out += order_table(s, records, errs) + [""]
        out += table(s, records, errs) + [""]
        out += fragment_note(s, records)
    with open(doc + ".new", "w") as f:
        f.write("\n".join(out) + "\n")
    os.replace(doc + ".new", doc)


def fragment_note(scene, records):
    if scene.kind != "coupled":
        return []
    vals = [records[p.id]["q"].get("fragments") for p in scene.points
            if p.line == "serial-explicit" and records[p.id]["status"] == "completed"]
    vals = [v for v in vals if v is not None]
    if not vals:
        return []
    return [f"Fragment counts are tabled, not plotted as errors: along the serial-explicit windows "
            f"they range {min(vals):.0f}-{max(vals):.0f} with no convergence asserted (a crack "
            f"pattern in a homogeneous rock is not a converging quantity of the window).", ""]


def how_made():
    return ["## How the report is made", "",
            "* Each run is the coupler on a scene derived from a shipped one "
            "(scripts/work_precision_lib/families.py): one setting varied per line, the rest as "
            "shipped. Wall time is the coupler's process from start to exit; CPU time is user + "
            "system of the coupler and its participants (getrusage of the reaped children).",
            "* References: the sealed gas-only scene against the exact constant-volume pressure; the "
            "flooded one against the Richardson extrapolation of its two explicit runs; G3, G4, S1 "
            "and S3 (docs/PHYSICS.md §4) against their exact solutions, computed in "
            "scripts/work_precision_lib/verification.py and scripts/work_precision_lib/families.py; the coupled scenes against "
            "their serial-explicit run at the finest window of the sweep (`reference` in the tables), "
            "the G-mesh, element-size and safety-factor lines against their own finest point. An "
            "error below the reference's own (the difference of its two finest points) is not "
            "resolved.",
            "* A run that does not complete is kept in the tables with its message and drawn as an "
            "x at the top of the plots, never dropped.", ""]
