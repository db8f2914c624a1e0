#!/usr/bin/env python3
"""The figures of bench/pipeline/run.sh, one JSON object per line on stdout.

  summarise.py run --layout single|netns --shards N --impenetrable 0|1 --frames F --muscles M
      --hz TICKS --status0 S0 --status1 S1 --cpu0 C0 --cpu1 C1 --recording FRAMES --peers PEERS
  summarise.py soak --seconds T --frames F --status S --rss RSS --first FRAMES --last FRAMES --muscles M

S0/S1: `msk-launch status --json` when the source had started and when it was done; C0/C1:
"service clock-ticks" of user+system CPU at those moments; FRAMES: `msk-bag frames --json` of
the fibre sets recorded at the end of the pipeline; PEERS: a JSON file where the single-host
run's figures are kept so that each namespace run's line carries them as `single_host`.
RSS: "seconds service kB" samples.
"""
import argparse
import json
import os
import sys


def rows(path):
    out = {}
    with open(path) as f:
        for line in f:
            if line.strip():
                r = json.loads(line)
                out[r["service"]] = r
    return out


def ticks(path):
    out = {}
    with open(path) as f:
        for line in f:
            name, value = line.split()
            out[name] = int(value)
    return out


def frames(path):
    out = []
    with open(path) as f:
        for line in f:
            if line.strip():
                out.append(json.loads(line))
    return out


def emit(metric, value, unit, **fields):
    line = {"bench": "pipeline", "metric": metric, "value": round(value, 4) if isinstance(value, float) else value,
            "unit": unit}
    line.update(fields)
    print(json.dumps(line))


def is_wrapping(name):
    return name == "wrapping" or name.startswith("wrapping-")


def run(a):
    s0, s1 = rows(a.status0), rows(a.status1)
    c0, c1 = ticks(a.cpu0), ticks(a.cpu1)
    peers = {}
    if os.path.exists(a.peers):
        with open(a.peers) as f:
            peers = json.load(f)
    single = a.layout == "single"
    if single:
        peers = {k: v for k, v in peers.items() if not k.startswith(f"{a.impenetrable}|")}
    base = {"layout": a.layout, "shards": a.shards, "impenetrable": bool(a.impenetrable)}

    def out(metric, value, unit, key=None, **fields):
        k = f"{a.impenetrable}|{metric}|{key or ''}"
        extra = dict(base, **fields)
        if single:
            peers[k] = value
        elif k in peers and metric not in ("frames_out", "frames_dropped"):  # a shard's counts are its share
            extra["single_host"] = round(peers[k], 4) if isinstance(peers[k], float) else peers[k]
        emit(metric, value, unit, **extra)

    sent = a.frames  # the trial's frames, all sent (a finished source's status is gone with it)
    out("frames_sent", sent, "frames")
    held_all, p99_worst = 0, 0.0
    for r in frames(a.recording):
        muscle = r["instance"].split("/", 1)[-1]
        held_all += r["frames"]
        p99_worst = max(p99_worst, r["latency_p99_ms"])
        out("fibre_sets", r["frames"], "muscle-frames", muscle, muscle=muscle)
        out("fibre_sets_lost", sent - r["frames"], "muscle-frames", muscle, muscle=muscle)
        out("latency_median", r["latency_median_ms"], "ms", muscle, muscle=muscle)
        out("latency_p99", r["latency_p99_ms"], "ms", muscle, muscle=muscle)
    out("fibre_sets_lost_total", sent * a.muscles - held_all, "muscle-frames")
    out("latency_p99_worst_muscle", p99_worst, "ms")
    for name, r in sorted(s1.items()):
        if name not in c0 or name not in c1 or name == "source" or r["frames_out"] == 0:
            continue
        done = r["frames_out"] - s0.get(name, {}).get("frames_out", 0)
        cpu_s = (c1[name] - c0[name]) / a.hz
        role = "wrapping" if is_wrapping(name) else name
        unit = "muscle-frames" if role in ("wrapping", "fibres") else "frames"
        out("frames_out", r["frames_out"], unit, role, service=name, host=r["host"])
        out("frames_dropped", r["frames_dropped"], unit, role, service=name, host=r["host"])
        if done > 0:
            out("cpu_per_frame_out", cpu_s * 1e3 / done, "ms", role, service=name, host=r["host"])
    with open(a.peers, "w") as f:
        json.dump(peers, f)


def soak(a):
    s = rows(a.status)
    base = {"layout": "single", "soak_s": a.seconds}
    sent = a.frames
    emit("soak_frames_sent", sent, "frames", **base)
    emit("soak_frames_lost_fusion", sent - s["fusion"]["frames_out"], "frames", **base)
    wrapped = s["wrapping"]["frames_out"]
    emit("soak_muscle_frames_lost_wrapping", s["fusion"]["frames_out"] * a.muscles - wrapped, "muscle-frames", **base)
    emit("soak_muscle_frames_lost_fibres", wrapped - s["fibres"]["frames_out"], "muscle-frames", **base)
    series = {}
    with open(a.rss) as f:
        for line in f:
            t, name, kb = line.split()
            series.setdefault(name, []).append((int(t), int(kb)))
    for name, points in sorted(series.items()):
        if name == "source":
            continue
        # From the first sample after a minute (warm-up: first model, first frames) to the last.
        later = [p for p in points if p[0] >= min(60, a.seconds // 4)] or points
        (t0, k0), (t1, k1) = later[0], later[-1]
        if t1 > t0:
            emit("soak_rss_growth", (k1 - k0) / 1024 / ((t1 - t0) / 60), "MB/min", service=name, rss_mb=round(k1 / 1024, 1),
                 **base)
    for which, path in (("first", a.first), ("last", a.last)):
        rs = frames(path)
        if rs:
            emit(f"soak_latency_p99_{which}_window", max(r["latency_p99_ms"] for r in rs), "ms",
                 samples=sum(r["samples"] for r in rs), **base)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="verb", required=True)
    r = sub.add_parser("run")
    for flag in ("layout", "status0", "status1", "cpu0", "cpu1", "recording", "peers"):
        r.add_argument(f"--{flag}", required=True)
    for flag in ("shards", "impenetrable", "frames", "muscles", "hz"):
        r.add_argument(f"--{flag}", type=int, required=True)
    k = sub.add_parser("soak")
    for flag in ("status", "rss", "first", "last"):
        k.add_argument(f"--{flag}", required=True)
    k.add_argument("--seconds", type=int, required=True)
    k.add_argument("--frames", type=int, required=True)
    k.add_argument("--muscles", type=int, required=True)
    a = p.parse_args()
    run(a) if a.verb == "run" else soak(a)
    return 0


if __name__ == "__main__":
    sys.exit(main())
