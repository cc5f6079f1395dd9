#!/usr/bin/env python3
"""Builds docs/EVALUATION.md from what the figures are measured against and with, so that the
document states only what the committed files say:

  - the golden metrics of the regression bags, test/bags/*.yaml (the rostests hold the chain to
    them), with how each bag is made (scripts/make_regression_bags.sh, worlds/) and replayed
    (test/ros/regression_*.test);
  - the tables evaluate_scenes writes (evaluation.yaml, .csv, .png), committed per seed set in
    docs/results/training/ and docs/results/held_out/; the sets come from
    src/emulator/scene_generator.cpp;
  - Google Benchmark JSON of the bench/ programs (CMakeLists.txt), committed as
    docs/results/benchmarks/TARGET.json, and bench/hector_side_by_side.sh's JSON
    (RC_HECTOR_OUT), committed as docs/results/benchmarks/hector_side_by_side.json.
A result file that is absent makes its section say so: nothing is filled in.

From the same benchmark files it also writes README.md's table of speed and memory figures,
the lines between <!-- benchmarks:begin --> and <!-- benchmarks:end -->; the rest of README.md
is left as it is.

  scripts/make_evaluation.py            writes docs/EVALUATION.md and README.md's table
  scripts/make_evaluation.py --check    writes nothing; exits 1 with a diff when
                                        docs/EVALUATION.md or README.md's table differs from
                                        what the inputs give

Standard library and PyYAML only.
"""
import argparse
import csv
import datetime
import difflib
import json
import math
import os
import pathlib
import re
import sys

import yaml

REPO = pathlib.Path(__file__).resolve().parent.parent
OUTPUT = REPO / "docs" / "EVALUATION.md"
RESULTS = REPO / "docs" / "results"
BENCHMARKS = RESULTS / "benchmarks"
HECTOR = BENCHMARKS / "hector_side_by_side.json"
HECTOR_COMMAND = "bench/hector_side_by_side.sh"
# scripts/soak.sh's summary (soak_output/soak.yaml), committed with its plot as docs/soak.png.
SOAK = RESULTS / "soak.yaml"
SOAK_COMMAND = "scripts/soak.sh"
COMMAND = "scripts/make_evaluation.py"

# README.md's generated table: the lines between these markers.
README = REPO / "README.md"
README_BEGIN = "<!-- benchmarks:begin -->"
README_END = "<!-- benchmarks:end -->"
# A figure a result file lacks (an em dash), and the signs the README's table writes (this
# file keeps to ASCII).
MISSING = "\u2014"
AT_MOST = "\u2264"
TIMES = "\u00d7"
MICRO = "\u00b5"

# Google Benchmark's time units in seconds.
SECONDS_PER_UNIT = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}

# hector_side_by_side.json's hector configurations: key, label, the goal for ours/hector
# (medians).
HECTOR_CONFIGURATIONS = [
    ("2.5cm_3lv", "2.5 cm, 3 levels", 0.5),
    ("5cm_2lv", "5 cm, 2 levels", 1.0),
]

# The seed sets of evaluate_scenes --seeds, the physics range of --physics, their result folders
# and the C++ functions that list the seeds.
SEED_SETS = [
    ("training", "training", "Training seeds", "training", "trainingSeeds"),
    ("held-out", "training", "Held-out seeds", "held_out", "heldOutSeeds"),
    ("held-out", "held-out", "Held-out seeds under held-out physics", "held_out_physics",
     "heldOutSeeds"),
]

# What each golden metric of a regression bag is (test/ros/test_regression_bag.cpp).
GOLDEN_MEANING = {
    "prefilter_precision": "of the returns the pre-filter labels reflective (on or behind a "
                           "surface), the share that truly are",
    "prefilter_recall": "of the truly reflective returns, the share the pre-filter labels so",
    "phantoms_removed": "returns seen in a mirror (truth MIRROR_AFFECTED) the final labels do "
                        "not keep",
    "behind_glass_kept": "returns seen through glass (truth TRANSPARENT_AFFECTED) kept",
    "valid_kept": "returns of real objects (truth VALID) kept",
    "surfaces_kept": "returns on a reflective surface kept",
    "trajectory_rms": "m, RMS distance of the mapper's sensor positions from the truth",
    "trajectory_largest_error": "m, the largest of those distances",
    "mirror_surfaces": "surfaces the post-filter publishes as mirror at the end",
    "glass_surfaces": "surfaces published as glass",
    "metal_surfaces": "surfaces published as metal",
    "unknown_surfaces": "surfaces published with no material",
}

# What each column of evaluate_scenes' table is (src/tools/evaluate_scenes.cpp,
# src/evaluation/scene_evaluation.cpp, label_scores.*, surface_scores.*).
FIGURE_MEANING = {
    "scans": "emulated scans of the drive (40 Hz), every one through the chain",
    "phantoms_kept": "share of the returns seen in a mirror (truth MIRROR_AFFECTED) that the "
                     "final labels keep for mapping; truth-pose run",
    "behind_glass_kept": "share of the returns seen through glass (truth "
                         "TRANSPARENT_AFFECTED) kept; truth-pose run",
    "valid_removed": "share of the returns of real objects (truth VALID) not kept; "
                     "truth-pose run",
    "surfaces_real": "reflective segments that count: at least {min_returns} returns of the "
                     "drive lie on or behind them",
    "surfaces_found": "of those, the segments found whole: a reported surface on the segment "
                      "with the right material and both ends within {end_tolerance} m; "
                      "truth-pose run",
    "surfaces_spurious": "reported surfaces on no reflective segment, or a second report of "
                         "one; truth-pose run",
    "prefilter_precision": "of the measured returns the pre-filter labels reflective (on or "
                           "behind a surface), the share that truly are; truth-pose run",
    "prefilter_recall": "of the truly reflective returns, the share the pre-filter labels so; "
                        "truth-pose run",
    "mapped_phantoms_kept": "phantoms_kept of the run whose poses the mapper estimates",
    "mapped_valid_removed": "valid_removed of the mapped run",
    "mapped_surfaces_found": "surfaces_found of the mapped run",
    "mapped_surfaces_spurious": "surfaces_spurious of the mapped run",
    "trajectory_rms": "RMS distance of the mapped run's sensor positions from the truth, over "
                      "every scan",
    "map_ghost_cells": "share of the occupied cells of the mapped run's refined map farther "
                       "than {map_tolerance} m from every segment of the world",
    "map_free_outside": "share of the map's free cells outside the scene's floor (behind the "
                        "outer walls, where no beam can have cleared space)",
    "nav_stopped_at_surface": "of the beams of postfilter/scan whose first segment is glass or "
                              "specular where the post-filter knew a typed surface then, the "
                              "share ending within {navigation_tolerance} m of it; truth-pose "
                              "run, each scan on the surfaces known when it came",
    "nav_behind_specular": "share of postfilter/scan's finite ranges that end behind a mirror "
                           "or metal segment (phantoms); first pass by each surface included",
    "nav_behind_known_specular": "of the same ranges, the share whose beam crossed the mirror or "
                                 "metal where a typed surface the post-filter knew then lay on "
                                 "it: the phantoms postfilter/scan lets through itself",
    "nav_short_off_surface": "beams postfilter/scan cut short of their first real return "
                             "farther than {navigation_tolerance} m from every glass or "
                             "specular segment",
    "nav_short_into_open": "of those, the beams ending more than {navigation_tolerance} m short "
                           "of the first segment that stops the beam (all but glass): an "
                           "obstacle in open space, not a drop-out given the range of the "
                           "wall it missed or of a line beyond it",
    "seconds": "processor time of the scene's two runs (per scene only)",
}

# The per-scene table: (heading, how a row's cell is made).
SCENE_COLUMNS = [
    ("scans", lambda r: fmt_figure("scans", r.get("scans"))),
    ("phantoms kept", lambda r: fmt_figure("phantoms_kept", r.get("phantoms_kept"))),
    ("behind glass kept", lambda r: fmt_figure("behind_glass_kept", r.get("behind_glass_kept"))),
    ("valid removed", lambda r: fmt_figure("valid_removed", r.get("valid_removed"))),
    ("surfaces found", lambda r: "%s of %s" % (fmt_figure("surfaces_found", r.get(
        "surfaces_found")), fmt_figure("surfaces_real", r.get("surfaces_real")))),
    ("spurious", lambda r: fmt_figure("surfaces_spurious", r.get("surfaces_spurious"))),
    ("pre-filter precision", lambda r: fmt_figure("prefilter_precision",
                                                  r.get("prefilter_precision"))),
    ("pre-filter recall", lambda r: fmt_figure("prefilter_recall", r.get("prefilter_recall"))),
    ("mapped surfaces found", lambda r: fmt_figure("mapped_surfaces_found",
                                                   r.get("mapped_surfaces_found"))),
    ("trajectory RMS", lambda r: fmt_figure("trajectory_rms", r.get("trajectory_rms"))),
    ("map ghost cells", lambda r: fmt_figure("map_ghost_cells", r.get("map_ghost_cells"))),
    ("map free outside", lambda r: fmt_figure("map_free_outside", r.get("map_free_outside"))),
    ("seconds", lambda r: fmt_figure("seconds", r.get("seconds"))),
]

# Keys of a Google Benchmark JSON run that are not user counters.
BENCHMARK_KEYS = {
    "name", "family_index", "per_family_instance_index", "run_name", "run_type", "repetitions",
    "repetition_index", "threads", "iterations", "real_time", "cpu_time", "time_unit",
    "bytes_per_second", "items_per_second", "label", "error_occurred", "error_message",
    "aggregate_name", "aggregate_unit", "big_o", "rms", "complexity_n", "skipped",
    "skip_message", "memory_iterations", "max_bytes_used", "total_allocated_bytes",
    "net_heap_growth", "total_allocs",
}


def rel(path):
    return path.relative_to(REPO).as_posix()


def read_text(path):
    try:
        return path.read_text(encoding="utf-8")
    except OSError:
        return None


def number(value):
    """A figure as float: evaluate_scenes prints C++ streams' numbers (1e-05, nan), which YAML
    does not all read as floats."""
    if value is None:
        return None
    try:
        return float(str(value))
    except ValueError:
        return None


def leading_comment(text, marker):
    """The comment lines a file opens with, joined into one paragraph."""
    lines = []
    for line in (text or "").splitlines():
        stripped = line.strip()
        if stripped.startswith(marker):
            lines.append(stripped[len(marker):].strip())
        elif stripped or lines:
            break
    return " ".join(line for line in lines if line)


def ordinal(n):
    if n == 1:
        return "one"
    suffix = "th" if 10 <= n % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(n % 10, "th")
    return "%d%s" % (n, suffix)


def table(headings, rows, align=None):
    align = align or ["---"] * len(headings)
    out = ["| " + " | ".join(headings) + " |", "|" + "|".join(align) + "|"]
    for row in rows:
        out.append("| " + " | ".join(str(cell).replace("|", "\\|") for cell in row) + " |")
    return out


def fmt_significant(value):
    if value is None or math.isnan(value):
        return "n/a"
    size = abs(value)
    if size >= 100 or value == int(value):
        return "%.0f" % value
    if size >= 10:
        return "%.1f" % value
    if size >= 1:
        return "%.2f" % value
    return "%.3g" % value


def fmt_load(values):
    """A load average triple as /proc/loadavg gives it, with commas: "0.27, 1.00, 1.33"."""
    return ", ".join(MISSING if number(v) is None else "%.2f" % number(v) for v in values)


def fmt_figure(name, value):
    """A figure as evaluate_scenes prints it (its format())."""
    value = number(value)
    if value is None or math.isnan(value):
        return "n/a"
    if name == "trajectory_rms":
        return "%.1f cm" % (100.0 * value)
    if "surfaces" in name or name == "scans" or name.startswith("nav_short"):
        return "%.0f" % value
    if name == "seconds":
        return "%.1f s" % value
    if "precision" in name or "recall" in name:
        return "%.3f" % value
    if name == "nav_behind_known_specular":
        return "%.4f %%" % (100.0 * value)
    if name == "nav_behind_specular":
        return "%.3f %%" % (100.0 * value)
    return "%.2f %%" % (100.0 * value)


# ----------------------------------------------------------------------------- sources

def seed_range(function):
    """(first, last) of the seed set `function` in scene_generator.cpp, None when it is not a
    plain loop over a range."""
    text = read_text(REPO / "src" / "emulator" / "scene_generator.cpp") or ""
    match = re.search(r"std::vector<uint32_t>\s+%s\(\)\s*\{(.*?)\n\}" % function, text, re.S)
    if not match:
        return None
    loop = re.search(r"for\s*\(uint32_t\s+s\s*=\s*(\d+);\s*s\s*<=\s*(\d+);", match.group(1))
    return (int(loop.group(1)), int(loop.group(2))) if loop else None


def evaluation_defaults():
    """SceneEvaluationOptions' defaults that the figures' meanings name."""
    text = read_text(REPO / "include" / "reflection_classifier" / "evaluation" /
                     "scene_evaluation.h") or ""
    found = {}
    for key, field in (("min_returns", "min_surface_returns"),
                       ("end_tolerance", "surface_end_tolerance"),
                       ("map_tolerance", "map_tolerance"),
                       ("navigation_tolerance", "navigation_tolerance")):
        match = re.search(r"\b%s\s*=\s*([0-9.]+)" % field, text)
        found[key] = match.group(1) if match else "(see scene_evaluation.h)"
    return found


def regression_bags():
    """Per golden file: its values, comments, and how its bag is made and replayed."""
    made = {}
    script = read_text(REPO / "scripts" / "make_regression_bags.sh") or ""
    for match in re.finditer(r"^make_bag\s+(\S+)\s+(\d+)\s+(\d+)\s*$", script, re.M):
        made[match.group(1)] = (int(match.group(2)), int(match.group(3)))
    tests = {}
    for launch in sorted((REPO / "test" / "ros").glob("*.test")):
        text = read_text(launch) or ""
        for match in re.finditer(r"test/bags/([\w.-]+)\.yaml", text):
            rate = re.search(r'<arg name="rate" value="([^"]+)"', text)
            tests[match.group(1)] = (launch, rate.group(1) if rate else None)
    bags = []
    for path in sorted((REPO / "test" / "bags").glob("*.yaml")):
        text = read_text(path)
        data = yaml.safe_load(text) or {}
        # Other files beside the bags (a surfaces file a test loads) hold no golden metrics.
        if not isinstance(data, dict) or "golden" not in data:
            continue
        # Comments: those before the first key describe the file, those above a golden entry
        # that entry.
        header, notes, pending = [], {}, []
        seen_key = False
        for line in text.splitlines():
            stripped = line.strip()
            if stripped.startswith("#"):
                (pending if seen_key else header).append(stripped[1:].strip())
                continue
            key = re.match(r"\s*([A-Za-z_]\w*)\s*:", line)
            if key:
                seen_key = True
                if pending:
                    notes[key.group(1)] = " ".join(pending)
                    pending = []
        name = path.stem
        world = REPO / "worlds" / (name + ".yaml")
        bags.append({
            "name": name,
            "path": path,
            "bag": path.with_suffix(".bag"),
            "scans": data.get("scans"),
            "golden": data.get("golden") or {},
            "header": " ".join(header),
            "notes": notes,
            "made": made.get(name),
            "world": world if world.exists() else None,
            "world_text": leading_comment(read_text(world), "#") if world.exists() else "",
            "test": tests.get(name),
        })
    return bags


def benchmark_programs():
    """(target, source) of each bench/ program, in CMakeLists.txt's order."""
    text = read_text(REPO / "CMakeLists.txt") or ""
    return [(m.group(1), REPO / m.group(2)) for m in
            re.finditer(r"add_executable\((bench_\w+)\s+(bench/[\w.]+\.cpp)\)", text)]


def load_results(path):
    """A result file's JSON object, None when the file is absent or is not one."""
    text = read_text(path)
    if text is None:
        return None
    try:
        data = json.loads(text)
    except ValueError:
        return None
    return data if isinstance(data, dict) else None


def benchmark_run(data, name):
    """The run of benchmark `name` (its name before the first "/") in Google Benchmark JSON,
    None when the file lacks it or the run failed or was skipped."""
    for run in (data or {}).get("benchmarks") or []:
        if (isinstance(run, dict) and str(run.get("name", "")).split("/")[0] == name and
                not run.get("error_occurred") and not run.get("skipped")):
            return run
    return None


def counter(entry, key):
    """A figure of a benchmark run or a JSON object as float, None when absent or not a
    finite number."""
    value = number(entry.get(key)) if isinstance(entry, dict) else None
    return value if value is not None and math.isfinite(value) else None


def run_text(run):
    """A classification run's wall time, with its CPU time and threads when the file has them."""
    text = fmt_measured([run_seconds(run)], "s")
    cpu = counter(run, "cpu_time")
    scale = SECONDS_PER_UNIT.get((run or {}).get("time_unit", "ns"))
    threads = counter(run, "run_threads")
    if text != MISSING and cpu is not None and scale and threads:
        text += "; %s s of CPU on %d threads" % (fmt_significant(cpu * scale), int(threads))
    return text


def run_seconds(run):
    """A benchmark run's wall time per iteration in seconds, None when it has none."""
    value = counter(run, "real_time")
    scale = SECONDS_PER_UNIT.get((run or {}).get("time_unit", "ns"))
    return value * scale if value is not None and scale else None


# ----------------------------------------------------------------------------- sections

def golden_section(bags):
    out = ["## Golden regression bags", ""]
    out.append(
        "Emulator bags committed in `test/bags/`, replayed through the whole chain "
        "(`launch/replay.launch`) by the rostests `test/ros/regression_*.test`; "
        "`test/ros/test_regression_bag.cpp` compares every stage's output with the bag's truth "
        "and fails when a metric leaves its golden value by more than the tolerance, or when "
        "a stage did not see every scan of the bag. The values below are the golden files "
        "themselves.")
    out.append("")
    if not bags:
        out += ["No golden files in `test/bags/`.", ""]
        return out
    rows = []
    for bag in bags:
        made = bag["made"]
        world = "`%s`" % rel(bag["world"]) if bag["world"] else "n/a"
        emulated = "%d (every %s written)" % (made[0], ordinal(made[1])) if made else "n/a"
        test = bag["test"]
        rows.append([bag["name"], world, emulated,
                     bag["scans"] if bag["scans"] is not None else "n/a",
                     ("%sx" % test[1]) if test and test[1] else "n/a",
                     "`%s`" % rel(test[0]) if test else "n/a"])
    out += table(["bag", "world", "emulated scans", "scans in the bag", "replayed at", "rostest"],
                 rows, ["---", "---", "---:", "---:", "---:", "---"])
    out.append("")
    for bag in bags:
        out += ["### %s" % bag["name"], ""]
        if bag["world_text"]:
            out += ["World: %s" % bag["world_text"], ""]
        if bag["header"]:
            out += ["From `%s`: %s" % (rel(bag["path"]), bag["header"]), ""]
        rows = []
        for metric, entry in bag["golden"].items():
            if not isinstance(entry, list) or len(entry) != 2:
                rows.append([metric, "malformed: %r" % (entry,), "", "", ""])
                continue
            value, tolerance = number(entry[0]), number(entry[1])
            if value is None or tolerance is None:
                rows.append([metric, "malformed: %r" % (entry,), "", "", ""])
                continue
            # Shares lie in [0, 1]; distances (trajectory_*, m) and surface counts (*_surfaces)
            # are not negative.
            low, high = max(value - tolerance, 0.0), value + tolerance
            # Four decimals as the golden files write them, unless the file holds more.
            shown = "%.4f" if float("%.4f" % value) == value else "%r"
            if metric.endswith("_surfaces"):
                shown = "%g"
            elif not metric.startswith("trajectory"):
                high = min(high, 1.0)
            rows.append([metric, shown % value, "%g" % tolerance,
                         "%.4g to %.4g" % (low, high) if shown == "%g" else
                         "%.4f to %.4f" % (low, high), GOLDEN_MEANING.get(metric, "")])
        out += table(["metric", "golden", "tolerance", "passes within", "what it is"], rows,
                     ["---", "---:", "---:", "---:", "---"])
        out.append("")
        for metric, note in bag["notes"].items():
            out.append("- `%s`: %s" % (metric, note))
        if bag["notes"]:
            out.append("")
    return out


def scene_set_section(label, physics, title, folder, function, defaults):
    span = seed_range(function)
    seeds = list(range(span[0], span[1] + 1)) if span else None
    heading = "### %s (%s)" % (title, "%d to %d" % span if span else "see scene_generator.cpp")
    out = [heading, ""]
    directory = RESULTS / folder
    summary = directory / "evaluation.yaml"
    command = ("`rosrun reflection_classifier evaluate_scenes --seeds %s%s --jobs 1 --out "
               "/tmp/eval_%s`, then copy `evaluation.yaml`, `evaluation.csv` and "
               "`evaluation.png` from there to `%s/`, write the command line to `command.txt` "
               "there and run `%s`" % (label, " --physics held-out" if physics == "held-out"
                                       else "", folder, rel(directory), COMMAND))
    if not summary.exists():
        out.append("**Not measured**: `%s` is absent%s. To measure: %s." % (
            rel(summary),
            " (`evaluation.csv` is there, but the pooled figures are only in the YAML)"
            if (directory / "evaluation.csv").exists() else "", command))
        out.append("")
        return out
    try:
        data = yaml.safe_load(read_text(summary)) or {}
    except yaml.YAMLError as error:
        out += ["**Unreadable**: `%s`: %s" % (rel(summary), str(error).splitlines()[0]), ""]
        return out
    aggregate = data.get("aggregate") or {}
    worst = data.get("worst") or {}
    scenes = data.get("scenes") or []
    measured = [int(number(s.get("seed"))) for s in scenes if number(s.get("seed")) is not None]
    recorded = (read_text(directory / "command.txt") or "").strip()
    if recorded:
        out.append("From `%s` (%d scenes), written by `%s` (`%s`)." % (
            rel(summary), len(scenes), recorded.splitlines()[0], rel(directory / "command.txt")))
    else:
        out.append("From `%s` (%d scenes). `%s`, which names the command that wrote it, is "
                   "absent: the default parameters are assumed." % (
                       rel(summary), len(scenes), rel(directory / "command.txt")))
    if seeds is not None and sorted(measured) != seeds:
        missing = sorted(set(seeds) - set(measured))
        extra = sorted(set(measured) - set(seeds))
        out.append("")
        out.append("**These results do not cover this set as scene_generator.cpp defines it**"
                   "%s%s. To measure again: %s." % (
                       "; missing seeds: %s" % ", ".join(map(str, missing)) if missing else "",
                       "; other seeds: %s" % ", ".join(map(str, extra)) if extra else "",
                       command))
    out.append("")
    rows = []
    for name, value in aggregate.items():
        entry = worst.get(name)
        worst_text = ""
        if isinstance(entry, dict):
            worst_text = "%s (seed %s)" % (fmt_figure(name, entry.get("value")),
                                           entry.get("seed"))
        rows.append([name, fmt_figure(name, value), worst_text,
                     FIGURE_MEANING.get(name, "").format(**defaults)])
    out += table(["figure", "all scenes, pooled", "worst scene", "what it is"], rows,
                 ["---", "---:", "---:", "---"])
    out.append("")
    bands = data.get("confidence") or []
    if bands:
        out += ["Material confidence against the truth (truth-pose runs): of the real surfaces a "
                "report lies on, per band of that report's confidence, how many were typed "
                "right (a mirror typed metal is wrong):", ""]
        rows = []
        for band in bands:
            total = int(number(band.get("surfaces")) or 0)
            right = int(number(band.get("typed_right")) or 0)
            rows.append(["%.2f to %.2f" % (number(band.get("from")) or 0.0,
                                           number(band.get("to")) or 0.0),
                         str(total), str(right),
                         "%.0f %%" % (100.0 * right / total) if total else "n/a"])
        out += table(["confidence", "surfaces", "typed right", "share"], rows,
                     ["---", "---:", "---:", "---:"])
        out.append("")
        picture = directory / "confidence.png"
        if picture.exists():
            link = pathlib.Path(os.path.relpath(picture, OUTPUT.parent)).as_posix()
            out += ["As a picture: [%s](%s)." % (rel(picture), link), ""]
    if scenes:
        out += ["Per scene (every column in `%s`):" % rel(directory / "evaluation.csv"), ""]
        rows = [[s.get("name", "n/a"), s.get("seed", "n/a")] + [make(s) for _, make in
                                                                 SCENE_COLUMNS]
                for s in scenes]
        out += table(["scene", "seed"] + [h for h, _ in SCENE_COLUMNS], rows,
                     ["---", "---:"] + ["---:"] * len(SCENE_COLUMNS))
        out.append("")
    csv_path = directory / "evaluation.csv"
    if csv_path.exists():
        with open(csv_path, newline="", encoding="utf-8") as handle:
            csv_rows = list(csv.DictReader(handle))
        csv_seeds = sorted(int(r["seed"]) for r in csv_rows if r.get("seed", "").isdigit())
        if csv_seeds != sorted(measured):
            out += ["**`%s` and `%s` hold different seeds**: copy both from the same run." % (
                rel(csv_path), rel(summary)), ""]
    png = directory / "evaluation.png"
    if png.exists():
        link = pathlib.Path(os.path.relpath(png, OUTPUT.parent)).as_posix()
        out += ["The table as evaluate_scenes draws it, the worst value of each column in red: "
                "[%s](%s)." % (rel(png), link), ""]
    return out


def scenes_section(defaults):
    out = ["## Generated scenes", ""]
    header = read_text(REPO / "include" / "reflection_classifier" / "emulator" /
                       "scene_generator.h") or ""
    description = leading_comment(header, "//")
    out.append(
        "Scenes that `rc::emulator::generateScene(seed)` composes (src/emulator/"
        "scene_generator.cpp), each emulated scan by scan and run through the offline chain "
        "twice by `evaluate_scenes`: once with the truth poses and once with the poses the "
        "mapper estimates (no tf; wheel odometry only with `--odometry`), then scored against "
        "the scene's truth. "
        "Figures over all scenes are pooled from the summed counts, not averaged over scenes.")
    if description:
        out += ["", "The scenes: %s" % description]
    out.append("")
    for label, physics, title, folder, function in SEED_SETS:
        out += scene_set_section(label, physics, title, folder, function, defaults)
    return out


def benchmark_runs(data):
    rows = []
    for run in data.get("benchmarks") or []:
        name = run.get("name", "n/a")
        if run.get("error_occurred") or run.get("skipped"):
            message = run.get("error_message") or run.get("skip_message") or "skipped"
            rows.append([name, "not run: %s" % message, "", "", ""])
            continue
        unit = run.get("time_unit", "ns")
        counters = []
        for key, value in run.items():
            if key in BENCHMARK_KEYS or not isinstance(value, (int, float)):
                continue
            counters.append("%s %s" % (key, fmt_significant(float(value))))
        if run.get("bytes_per_second"):
            counters.append("%s MB/s" % fmt_significant(run["bytes_per_second"] / 1e6))
        rows.append([name,
                     "%s %s" % (fmt_significant(number(run.get("real_time"))), unit),
                     "%s %s" % (fmt_significant(number(run.get("cpu_time"))), unit),
                     run.get("iterations", "n/a"), ", ".join(counters)])
    return rows


def benchmarks_section():
    out = ["## Benchmarks", ""]
    programs = benchmark_programs()
    out.append(
        "Google Benchmark programs in `bench/`, built when libbenchmark-dev is installed "
        "(CMakeLists.txt). Each table is the program's JSON output as committed in "
        "`%s/`; times depend on the machine, which each table names." %
        rel(BENCHMARKS))
    out.append("")
    for target, source in programs:
        out += ["### %s" % target, ""]
        description = leading_comment(read_text(source), "//")
        if description:
            out += ["`%s`: %s" % (rel(source), description), ""]
        path = BENCHMARKS / (target + ".json")
        command = ("`rosrun reflection_classifier %s --benchmark_out=%s "
                   "--benchmark_out_format=json` from the repository's root on an otherwise "
                   "idle machine, then run `%s`" % (target, rel(path), COMMAND))
        if not path.exists():
            out += ["**Not measured**: `%s` is absent. To measure: %s." % (rel(path), command),
                    ""]
            continue
        try:
            data = json.loads(read_text(path))
        except ValueError as error:
            out += ["**Unreadable**: `%s`: %s" % (rel(path), error), ""]
            continue
        context = data.get("context") or {}
        facts = []
        if context.get("date"):
            facts.append("run %s" % context["date"])
        if context.get("num_cpus"):
            facts.append("%s CPUs" % context["num_cpus"])
        if context.get("mhz_per_cpu"):
            facts.append("%s MHz" % context["mhz_per_cpu"])
        if context.get("library_build_type"):
            facts.append("benchmark library %s build" % context["library_build_type"])
        if context.get("load_avg"):
            facts.append("load average %s" % fmt_load(context["load_avg"]))
        out += ["From `%s`%s." % (rel(path), ": " + "; ".join(facts) if facts else ""), ""]
        rows = benchmark_runs(data)
        if rows:
            out += table(["benchmark", "wall time", "CPU time", "iterations", "counters"], rows,
                         ["---", "---:", "---:", "---:", "---"])
        else:
            out.append("The file holds no benchmark runs.")
        out.append("")
    if not programs:
        out += ["CMakeLists.txt names no bench/ programs.", ""]
    return out


def hector_load(data):
    """The 1-minute load averages over a hector_side_by_side.json's runs, as "0.52 to 1.15"."""
    loads = []
    for entry in ((data or {}).get("configurations") or {}).values():
        for run in (entry.get("runs") or []) if isinstance(entry, dict) else []:
            load = run.get("load_avg") if isinstance(run, dict) else None
            if isinstance(load, list) and load and number(load[0]) is not None:
                loads.append(number(load[0]))
    if not loads:
        return None
    return "%s to %s" % (fmt_significant(min(loads)), fmt_significant(max(loads)))


def hector_section():
    out = ["### hector_side_by_side", ""]
    out.append(
        "`%s`: the TsdMapper (bench_tsd) beside hector_mapping on the real UTM-30LX-EW "
        "recording, the two in alternating order round by round; its header says what each "
        "side's time includes." % HECTOR_COMMAND)
    out.append("")
    data = load_results(HECTOR)
    if data is None:
        state = "absent" if read_text(HECTOR) is None else "unreadable"
        out += ["**Not measured**: `%s` is %s. To measure: `RC_HECTOR_OUT=%s bash %s` from the "
                "repository's root on an otherwise idle machine (it needs hector_mapping's "
                "source and the recording beside the repository), then run `%s`." % (
                    rel(HECTOR), state, rel(HECTOR), HECTOR_COMMAND, COMMAND), ""]
        return out
    facts = ["run %s" % data.get("date", "n/a"),
             "%s rounds" % data.get("rounds", "n/a"),
             "%s scans of %s" % (data.get("recording_scans", "n/a"),
                                 data.get("recording", "the recording"))]
    load = hector_load(data)
    if load:
        facts.append("load average (1 minute) %s over the runs" % load)
    out += ["From `%s`: %s. Per scan, the median over the rounds of each round's median and "
            "95th percentile." % (rel(HECTOR), "; ".join(facts)), ""]
    configurations = data.get("configurations") or {}
    rows = []
    for key, entry in configurations.items():
        entry = entry if isinstance(entry, dict) else {}
        ratios = entry.get("ours_over_hector")
        rows.append([entry.get("label", key),
                     fmt_measured([counter(entry, "median_ms")], "ms"),
                     fmt_measured([counter(entry, "p95_ms")], "ms"),
                     fmt_ratio(counter(ratios, "median")) if ratios else "",
                     fmt_ratio(counter(ratios, "p95")) if ratios else "",
                     entry.get("rounds", MISSING), entry.get("scans", MISSING)])
    out += table(["configuration", "median", "p95", "ours/hector median", "ours/hector p95",
                  "rounds", "fewest scans"], rows,
                 ["---", "---:", "---:", "---:", "---:", "---:", "---:"])
    out.append("")
    for side, text in (data.get("includes") or {}).items():
        out.append("- **%s**: %s" % (side, text))
    out.append("")
    return out


def method_section(defaults):
    return [
        "## Method",
        "",
        "### Golden regression bags",
        "",
        "Each bag is written by `emulate_bag` from a world file in `worlds/` "
        "(`scripts/make_regression_bags.sh`, deterministic in world, seed and options): every "
        "K-th scan of a drive as multi-echo scans, the emulator's truth labels "
        "(`ground_truth/classified`) and wheel odometry (odom -> base_link, drifting), but no "
        "truth tf, so that in the replay the mapper provides map -> odom. The rostest replays "
        "the bag, triggers a last post-filter run over the whole history and scores its "
        "labels, the pre-filter's labels as they arrived, the mapper's poses and the surfaces "
        "published at the end. The golden value of each metric is what the chain measured on "
        "the bag, the tolerance how far a run may stray (the pre-filter recall depends on when "
        "the post-filter's surfaces reach the pre-filter, which varies between runs). A change "
        "that moves a metric on purpose updates `test/bags/*.yaml`; this document follows.",
        "",
        "### Label shares",
        "",
        "`src/evaluation/label_scores.*`: final labels against the emulator's truth, return by "
        "return. A return is kept when the chain keeps it as real: real objects (VALID), the "
        "reflective surfaces themselves, and objects seen through glass "
        "(TRANSPARENT_AFFECTED); not noise, not what lies behind a mirror or an untyped "
        "surface. Only measured returns count: a beam without a return has no truth, and a "
        "beam that went into a mirror and never came back is labelled MIRROR_AFFECTED on "
        "purpose, so that it clears no free space behind the mirror. Phantoms are the returns "
        "whose truth is MIRROR_AFFECTED; \"kept\"/\"removed\" shares are of the returns with "
        "that truth. A share with nothing to count is 1.",
        "",
        "### Surface scores",
        "",
        "`src/evaluation/surface_scores.*`: the surfaces a run reports against the world's "
        "reflective segments. A report lies on a segment when parallel within 0.1 (sine), its "
        "middle within 0.1 m of the segment's line and overlapping it; each report goes to the "
        "segment it overlaps most. A segment is found when a report lies on it with the right "
        "material and both ends within {end_tolerance} m (the larger of the two ends' "
        "distances, ends paired either way round). A report on no reflective segment, or a "
        "second report of one, is spurious. Only segments with at least {min_returns} returns "
        "on or behind them during the drive count: one the robot barely saw cannot be asked "
        "for.".format(**defaults),
        "",
        "### Generated scenes",
        "",
        "`evaluate_scenes` (src/tools/evaluate_scenes.cpp, src/evaluation/scene_evaluation.cpp) "
        "generates each seed's scene, emulates its drive, and runs the core's chain as "
        "`classify_bag` does: once with the truth poses (labels, surfaces, pre-filter "
        "precision and recall) and once with the mapper's poses (the `mapped_` figures, the "
        "trajectory and the map). The pre-filter is scored per measured return: reflective "
        "means on or behind a reflective surface. The map is the mapped run's map rebuilt from "
        "the final history; a ghost cell is an occupied cell farther than {map_tolerance} m "
        "from the world. Training seeds are the ones thresholds are chosen by looking at; the "
        "held-out seeds are for measuring on scenes nobody tuned for. Both sets come from the "
        "same generator (rc::emulator::trainingSeeds() and heldOutSeeds() in "
        "src/emulator/scene_generator.cpp).".format(**defaults),
        "",
        "### Benchmarks",
        "",
        "Google Benchmark's JSON: wall and CPU time per iteration in the benchmark's unit, and "
        "the counters each benchmark reports (its scans, surfaces, percentiles or memory; see "
        "the program's source). Times from a machine under load are not comparable; the "
        "line above each table names the machine's CPUs and its load average.",
        "",
        "### Regenerating this document",
        "",
        "`/usr/bin/python3 %s` rewrites this file from the inputs above; `%s --check` (run by "
        "`scripts/test.sh`) fails with a diff when this file disagrees with them. The golden "
        "values are the ones the rostests hold the chain to; the generated-scene and benchmark "
        "tables are as current as their files in `docs/results/`, to be measured again after a "
        "change to the chain. `rosrun` needs the workspace's `devel/setup.bash` sourced; the "
        "programs lie in the workspace's `devel/lib/reflection_classifier/`." % (COMMAND, COMMAND),
        "",
    ]


def build():
    defaults = evaluation_defaults()
    lines = [
        "# Evaluation",
        "",
        "<!-- Generated by %s from test/bags/*.yaml, docs/results/ and the sources it names; "
        "edit those and run it again, not this file. -->" % COMMAND,
        "",
        "The figures the chain is held to and measured at. Every number here comes from a "
        "committed file: the golden metrics of the regression bags, the result files in "
        "`docs/results/`; a set without its file says it was not measured.",
        "",
    ]
    lines += golden_section(regression_bags())
    lines += scenes_section(defaults)
    lines += benchmarks_section()
    lines += hector_section()
    lines += method_section(defaults)
    while lines and lines[-1] == "":
        lines.pop()
    return "\n".join(lines) + "\n"


# ----------------------------------------------------------------------------- README

def fmt_measured(values, unit):
    """Figures joined by " / " and followed by their unit; a missing one is a dash."""
    cells = [MISSING if v is None else fmt_significant(v) for v in values]
    if all(cell == MISSING for cell in cells):
        return MISSING
    return "%s %s" % (" / ".join(cells), unit)


def fmt_ratio(value):
    return MISSING if value is None else "%.2f%s" % (value, TIMES)


def fmt_goal(goal, value, limit):
    """A goal, and whether the measured value meets it (at most `limit`)."""
    if value is None:
        return goal
    return "%s: %s" % (goal, "met" if value <= limit else "missed")


def fmt_date(text):
    """An ISO date with time zone as "2026-12-22 15:18" in UTC; the text as it is when it is
    not one."""
    try:
        when = datetime.datetime.fromisoformat(str(text))
    except ValueError:
        return str(text)
    if when.tzinfo is not None:
        when = when.astimezone(datetime.timezone.utc)
    return when.strftime("%Y-%m-%d %H:%M")


def fmt_context(date, load):
    """When a result file was measured and under what load; a dash when it says neither."""
    if date is None and load is None:
        return MISSING
    return "%s, load %s" % (MISSING if date is None else fmt_date(date), load or MISSING)


def run_context(data):
    """When a Google Benchmark file was measured and its load average then."""
    context = (data or {}).get("context") or {}
    load = context.get("load_avg")
    return fmt_context(context.get("date"),
                       fmt_load(load) if isinstance(load, list) and load else None)


def hector_row():
    """The mapper's time beside hector_mapping's, ours/hector from hector_side_by_side.json."""
    figure = "mapper beside hector_mapping, ours / hector per scan (median / p95)"
    data = load_results(HECTOR)
    goals = ["median %s %g%s at %s" % (AT_MOST, limit, TIMES, label)
             for _, label, limit in HECTOR_CONFIGURATIONS]
    if data is None:
        return [figure, "not measured (`%s`)" % HECTOR_COMMAND, "; ".join(goals), MISSING]
    measured, met = [], []
    for goal, (key, label, limit) in zip(goals, HECTOR_CONFIGURATIONS):
        entry = (data.get("configurations") or {}).get(key)
        ratios = entry.get("ours_over_hector") if isinstance(entry, dict) else None
        median, p95 = counter(ratios, "median"), counter(ratios, "p95")
        measured.append("%s / %s at %s" % (fmt_ratio(median), fmt_ratio(p95), label))
        met.append(fmt_goal(goal, median, limit))
    load = hector_load(data)
    return [figure, "; ".join(measured), "; ".join(met),
            fmt_context(data.get("date"), load and load + " (1 minute)")]


def soak_row():
    """The manager's peak RSS in a soak whose history reached its cap, from soak.yaml."""
    figure = "the chain's peak RSS in a soak, history at its 10 000-scan cap (docs/soak.png)"
    goal = AT_MOST + " 300 MB"
    text = read_text(SOAK)
    try:
        import yaml  # python3-yaml (rosbag needs it); only this row reads YAML
        data = yaml.safe_load(text) if text is not None else None
    except Exception:  # no yaml module, or a damaged file: read as absent
        data = None
    if not isinstance(data, dict):
        return [figure, "not measured (`%s`)" % SOAK_COMMAND, goal, MISSING]
    rss = data.get("manager_rss_mb") or {}
    peak = rss.get("peak") if isinstance(rss, dict) else None
    scans = (data.get("diagnostics_at_end") or {}).get("history_scans")
    measured = fmt_measured([peak], "MB")
    if isinstance(rss, dict) and rss.get("last_third_max") is not None:
        measured += " (sampled every 10 s: up to %s)" % fmt_measured([rss["last_third_max"]], "MB")
    if scans is not None and data.get("duration_s") is not None:
        measured += ", %d scans stored after %d min" % (scans, round(data["duration_s"] / 60.0))
    # Whether the chain kept its place meanwhile (older summaries do not say).
    end = data.get("diagnostics_at_end") or {}
    if end.get("mapper_times_lost") is not None and end.get("surfaces") is not None:
        lost = int(end["mapper_times_lost"])
        measured += "; mapper lost %d time%s, %d surfaces at the end" % (
            lost, "" if lost == 1 else "s", end["surfaces"])
    # The soak loads the machine itself (the emulator and the chain): no load to state.
    date = data.get("date")
    return [figure, measured, fmt_goal(goal, peak, 300.0), MISSING if date is None else fmt_date(date)]


def readme_rows():
    """One row per figure: what it is, as measured, its goal, when and under what load."""
    prefilter = load_results(BENCHMARKS / "bench_prefilter.json")
    chain = load_results(BENCHMARKS / "bench_chain.json")
    tsd = load_results(BENCHMARKS / "bench_tsd.json")
    postfilter = load_results(BENCHMARKS / "bench_postfilter.json")
    stage = benchmark_run(prefilter, "BM_WholeStageBenchmarkScans")
    whole = benchmark_run(chain, "BM_ChainPerScan")
    mapper = benchmark_run(tsd, "BM_RegisterAndIntegratePerScan")
    run = benchmark_run(postfilter, "BM_ClassificationRun10000Scans")
    chain_ms = [None if v is None else v / 1e3 for v in
                (counter(whole, "total_med_us"), counter(whole, "total_p99_us"))]
    shares = fmt_measured([counter(whole, "core_share_med_pct"),
                           counter(whole, "core_share_p99_pct")], "%")
    chain_text = fmt_measured(chain_ms, "ms")
    if shares != MISSING:
        chain_text += ", %s of a core at 40 Hz" % shares
    peak, history = counter(run, "run_peak_MB"), counter(run, "history_MB")
    peak_share = peak / history if peak is not None and history else None
    peak_text = fmt_measured([peak], "MB")
    if peak_share is not None:
        peak_text += " on a %s history: %s" % (fmt_measured([history], "MB"),
                                               fmt_ratio(peak_share))
    per_scan = counter(run, "bytes_per_scan")
    mapper_text = fmt_measured([counter(mapper, "median_ms"), counter(mapper, "p95_ms")], "ms")
    integrated = counter(mapper, "integrated_scans")
    if integrated is not None:
        mapper_text += "; registration alone %s, the %d scans also integrated %s" % (
            fmt_measured([counter(mapper, "registered_only_median_ms")], "ms"), integrated,
            fmt_measured([counter(mapper, "integrated_median_ms")], "ms"))
    return [
        ["pre-filter per scan (median / p99)",
         fmt_measured([counter(stage, "median_us"), counter(stage, "p99_us")], MICRO + "s"), "",
         run_context(prefilter)],
        ["whole chain, CPU per scan (median / p99)",
         chain_text,
         fmt_goal(AT_MOST + " 1 ms median", chain_ms[0], 1.0), run_context(chain)],
        ["mapper per scan on the real recording (median / p95; medians of its parts)",
         mapper_text, "", run_context(tsd)],
        hector_row(),
        ["one classification run over 10 000 stored scans (wall time; CPU time of its threads)",
         run_text(run), fmt_goal(AT_MOST + " 0.4 s", run_seconds(run), 0.4),
         run_context(postfilter)],
        ["its memory peak on top of the history",
         peak_text,
         fmt_goal(AT_MOST + " 1" + TIMES, peak_share, 1.0), run_context(postfilter)],
        ["bytes per stored scan",
         fmt_measured([None if per_scan is None else per_scan / 1e3], "kB"),
         fmt_goal(AT_MOST + " 4 kB", per_scan, 4000.0), run_context(postfilter)],
        soak_row(),
    ]


def readme_block():
    """The generated lines of README.md, markers included."""
    rows = readme_rows()
    return ([README_BEGIN] +
            table(["figure (`%s/*.json`)" % rel(BENCHMARKS), "measured", "goal",
                   "measured at (UTC), load average"], rows) +
            ["", README_END])


def readme_text(current):
    """README.md's text with its generated lines made anew, None when it lacks the markers."""
    begin = current.find(README_BEGIN)
    end = current.find(README_END, begin + 1)
    if begin < 0 or end < 0:
        return None
    return current[:begin] + "\n".join(readme_block()) + current[end + len(README_END):]


def differs(path, current, text):
    """False when `current` (the file's text, None when absent) is `text`; else prints a diff
    naming the file and says how to make it anew."""
    if current == text:
        return False
    diff = difflib.unified_diff((current or "").splitlines(True), text.splitlines(True),
                                rel(path), rel(path) + " (generated)")
    sys.stdout.writelines(diff)
    print("== %s is %s: run /usr/bin/python3 %s and commit the result" % (
        rel(path), "missing" if current is None else "out of date", COMMAND), file=sys.stderr)
    return True


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true",
                        help="exit 1 with a diff when %s or %s's table is not what the inputs "
                        "give" % (rel(OUTPUT), rel(README)))
    args = parser.parse_args()
    text = build()
    readme = read_text(README)
    readme_new = readme_text(readme) if readme is not None else None
    if readme_new is None:
        print("== %s lacks the lines %s and %s that the benchmark table goes between" % (
            rel(README), README_BEGIN, README_END), file=sys.stderr)
    if args.check:
        failed = differs(OUTPUT, read_text(OUTPUT), text)
        if readme_new is not None:
            failed = differs(README, readme, readme_new) or failed
        return 1 if failed or readme_new is None else 0
    OUTPUT.write_text(text, encoding="utf-8")
    print("wrote %s" % rel(OUTPUT))
    if readme_new is None:
        return 1
    if readme_new != readme:
        README.write_text(readme_new, encoding="utf-8")
        print("wrote the benchmark table of %s" % rel(README))
    return 0


if __name__ == "__main__":
    sys.exit(main())
