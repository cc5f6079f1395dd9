#!/usr/bin/env python3
"""Samples a running chain for scripts/soak.sh: every WINDOW seconds the manager's and the
emulator's memory and CPU, each stage's output rate, and the counts the nodes' diagnostics
report. Writes CSV rows as it goes; at the end a summary (YAML) and a PNG plot.

  soak_monitor.py DURATION_S OUT_PREFIX [WINDOW_S]
"""
import datetime
import os
import subprocess
import sys
import threading
import time

import rospy
from diagnostic_msgs.msg import DiagnosticArray
from PIL import Image, ImageDraw

TOPICS = {"served": "/ground_truth/classified", "echoes": "/echoes",
          "prefilter": "/prefilter/classified", "postfilter": "/postfilter/classified",
          "mapper": "/pose"}
DIAGNOSTICS = {"reconnects": ("Connection", "Reconnects"),
               "driver_dropped": ("Scan errors", "Scans dropped"),
               "history_scans": ("History", "Stored scans"),
               "history_mb": ("History", "Bytes"),
               "runs": ("History", "Classification runs"),
               "post_rejected": ("History", "Rejected scans"),
               "post_without_pose": ("History", "Dropped without pose"),
               "post_queue_drops": ("History", "Dropped before arrival (input queue full)"),
               "mapper_queue_drops": ("Mapper", "Scans dropped: input queue full"),
               "mapper_late": ("Mapper", "Scans late (processed > 0.25 s after their stamp)"),
               "mapper_times_lost": ("Mapper", "Times lost"),
               "mapper_rejected": ("Mapper", "Registrations rejected (pose from the prediction)"),
               "surfaces": ("History", "Surfaces")}
TICKS = os.sysconf("SC_CLK_TCK")


def pid_of(name):
    out = subprocess.run(["pgrep", "-f", "__name:=" + name], capture_output=True, text=True)
    pids = [int(p) for p in out.stdout.split()]
    return pids[0] if pids else None


def proc_sample(pid):
    """(RSS MB, CPU seconds, peak RSS MB) of a process, or nans once it is gone. The peak is the
    kernel's high-water mark (VmHWM): a classification run's peak lasts less than a sample's
    window, and the RSS sampled every 10 s misses most of them."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        cpu = (int(fields[11]) + int(fields[12])) / TICKS
        with open(f"/proc/{pid}/status") as f:
            status = {l.split(":")[0]: l.split()[1] for l in f if l.startswith(("VmRSS", "VmHWM"))}
        return int(status["VmRSS"]) / 1024.0, cpu, int(status["VmHWM"]) / 1024.0
    except (OSError, KeyError, IndexError, TypeError):
        return float("nan"), float("nan"), float("nan")


class Counters:
    def __init__(self):
        self.lock = threading.Lock()
        self.counts = {k: 0 for k in TOPICS}
        self.values = {k: 0.0 for k in DIAGNOSTICS}
        for key, topic in TOPICS.items():
            rospy.Subscriber(topic, rospy.AnyMsg, self.count, key, queue_size=200)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.diagnostics, queue_size=50)

    def count(self, _msg, key):
        with self.lock:
            self.counts[key] += 1

    def diagnostics(self, msg):
        with self.lock:
            for status in msg.status:
                for kv in status.values:
                    for key, (task, name) in DIAGNOSTICS.items():
                        if status.name.endswith(task) and kv.key == name:
                            try:
                                self.values[key] = float(kv.value)
                            except ValueError:
                                pass

    def snapshot(self):
        with self.lock:
            return dict(self.counts), dict(self.values)


def plot(rows, path):
    """Four panels over time: memory (sampled, and the high-water mark), CPU, output rates and
    the post-filter's history."""
    width, height, left, top = 1000, 960, 70, 30
    image = Image.new("RGB", (width, height), "white")
    draw = ImageDraw.Draw(image)
    t = [r["t_s"] / 60.0 for r in rows]
    panels = [("manager RSS (MB)", [("manager_rss_mb", (200, 0, 0)),
                                    ("manager_peak_rss_mb", (0, 0, 0))]),
              ("CPU (% of one core)", [("manager_cpu_pct", (200, 0, 0)),
                                       ("emulator_cpu_pct", (0, 0, 200))]),
              ("output rate (Hz)", [("echoes_hz", (0, 0, 200)), ("prefilter_hz", (0, 150, 0)),
                                    ("postfilter_hz", (200, 0, 0)), ("mapper_hz", (150, 0, 150))]),
              ("post-filter history (stored scans)", [("history_scans", (0, 110, 110))])]
    panel_h = (height - top - 40) // len(panels)
    for p, (title, series) in enumerate(panels):
        y0 = top + p * panel_h
        values = [r[k] for k, _ in series for r in rows if r[k] == r[k]]
        lo, hi = 0.0, max(values + [1.0]) * 1.1
        draw.rectangle([left, y0, width - 20, y0 + panel_h - 30], outline="black")
        draw.text((left + 5, y0 + 3), title, fill="black")
        for frac in (0.0, 0.5, 1.0):
            y = y0 + panel_h - 30 - frac * (panel_h - 30)
            draw.text((5, y - 6), f"{lo + frac * (hi - lo):.0f}", fill="black")
        x_of = lambda m: left + (m - t[0]) / max(t[-1] - t[0], 1e-9) * (width - 20 - left)
        y_of = lambda v: y0 + panel_h - 30 - (v - lo) / (hi - lo) * (panel_h - 30)
        for k, (key, colour) in enumerate(series):
            points = [(x_of(m), y_of(r[key])) for m, r in zip(t, rows) if r[key] == r[key]]
            if len(points) > 1:
                draw.line(points, fill=colour, width=2)
            draw.text((width - 220, y0 + 5 + 12 * k), key, fill=colour)
    draw.text((width // 2 - 40, height - 25), "time (min)", fill="black")
    for m in range(0, int(t[-1]) + 1, max(1, int(t[-1]) // 10 or 1)):
        draw.text((left + (m - t[0]) / max(t[-1] - t[0], 1e-9) * (width - 20 - left) - 5,
                   height - 38), str(m), fill="black")
    image.save(path)


def main():
    duration, prefix = float(sys.argv[1]), sys.argv[2]
    window = float(sys.argv[3]) if len(sys.argv) > 3 else 10.0
    rospy.init_node("soak_monitor", disable_signals=True)
    counters = Counters()
    manager, emulator = None, None
    while manager is None or emulator is None:
        manager = pid_of("reflection_classifier_manager")
        emulator = pid_of("scip_emulator")
        time.sleep(0.5)
    columns = ["t_s", "manager_rss_mb", "manager_peak_rss_mb", "manager_cpu_pct", "emulator_rss_mb",
               "emulator_cpu_pct"] + \
        [k + "_hz" for k in TOPICS] + list(DIAGNOSTICS)
    rows = []
    start = time.time()
    last_counts, _ = counters.snapshot()
    _, last_cpu, _ = proc_sample(manager)
    _, last_emulator_cpu, _ = proc_sample(emulator)
    first_counts, first_cpu = dict(last_counts), last_cpu
    with open(prefix + ".csv", "w") as csv:
        csv.write(",".join(columns) + "\n")
        while time.time() - start < duration:
            time.sleep(window)
            counts, values = counters.snapshot()
            rss, cpu, peak = proc_sample(manager)
            emulator_rss, emulator_cpu, _ = proc_sample(emulator)
            row = {"t_s": time.time() - start, "manager_rss_mb": rss, "manager_peak_rss_mb": peak,
                   "manager_cpu_pct": 100.0 * (cpu - last_cpu) / window,
                   "emulator_rss_mb": emulator_rss,
                   "emulator_cpu_pct": 100.0 * (emulator_cpu - last_emulator_cpu) / window}
            for k in TOPICS:
                row[k + "_hz"] = (counts[k] - last_counts[k]) / window
            row.update(values)
            row["history_mb"] = values["history_mb"] / 1e6
            rows.append(row)
            csv.write(",".join(f"{row[c]:.3f}" for c in columns) + "\n")
            csv.flush()
            sys.stderr.write(f"\r[soak] {row['t_s'] / 60:5.1f} of {duration / 60:.0f} min: RSS "
                             f"{rss:6.1f} MB, CPU {row['manager_cpu_pct']:5.1f} %, echoes "
                             f"{row['echoes_hz']:4.1f} Hz, mapper {row['mapper_hz']:4.1f} Hz, "
                             f"history {int(values['history_scans'])} scans")
            last_counts, last_cpu, last_emulator_cpu = counts, cpu, emulator_cpu
    sys.stderr.write("\n")
    plot(rows, prefix + ".png")

    # Totals over the whole soak and what each fault did to the rates.
    counts, values = counters.snapshot()
    total = {k: counts[k] - first_counts[k] for k in TOPICS}
    nominal = sorted(r["echoes_hz"] for r in rows)[len(rows) // 2]
    faults, recoveries = [], []
    for i in range(1, len(rows)):
        if rows[i]["reconnects"] > rows[i - 1]["reconnects"]:
            after = next((j for j in range(i + 1, len(rows))
                          if all(rows[j][k + "_hz"] >= 0.95 * nominal
                                 for k in ("echoes", "prefilter", "postfilter", "mapper"))), None)
            faults.append(rows[i]["t_s"])
            recoveries.append(None if after is None else rows[after]["t_s"] - rows[i]["t_s"])
    third = max(1, len(rows) // 3)
    with open(prefix + ".yaml", "w") as out:
        out.write(f"date: {datetime.datetime.now(datetime.timezone.utc).isoformat(timespec='seconds')}\n")
        out.write(f"duration_s: {rows[-1]['t_s']:.0f}\nnominal_rate_hz: {nominal:.2f}\n")
        out.write("scans:\n" + "".join(f"  {k}: {v}\n" for k, v in total.items()))
        out.write(f"lost_between_stages:\n  served_to_echoes: {total['served'] - total['echoes']}\n"
                  f"  echoes_to_prefilter: {total['echoes'] - total['prefilter']}\n"
                  f"  prefilter_to_postfilter: {total['prefilter'] - total['postfilter']}\n"
                  f"  prefilter_to_mapper: {total['prefilter'] - total['mapper']}\n")
        values["history_mb"] /= 1e6
        out.write("diagnostics_at_end:\n" + "".join(f"  {k}: {v:g}\n" for k, v in values.items()))
        out.write(f"connection_drops: {len(faults)}\nrecovery_s: {recoveries}\n")
        out.write(f"manager_cpu_s_per_scan_ms: {1000.0 * (last_cpu - first_cpu) / max(1, total['echoes']):.2f}\n")
        out.write(f"manager_rss_mb:\n  first_third_max: {max(r['manager_rss_mb'] for r in rows[:third]):.1f}\n"
                  f"  middle_third_max: {max(r['manager_rss_mb'] for r in rows[third:2 * third]):.1f}\n"
                  f"  last_third_max: {max(r['manager_rss_mb'] for r in rows[2 * third:]):.1f}\n"
                  f"  end: {rows[-1]['manager_rss_mb']:.1f}\n"
                  f"  peak: {rows[-1]['manager_peak_rss_mb']:.1f}\n")
    with open(prefix + ".yaml") as summary:
        print(summary.read())
    rospy.signal_shutdown("done")


if __name__ == "__main__":
    main()
