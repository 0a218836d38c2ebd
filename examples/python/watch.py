#!/usr/bin/env python3
"""Follow a running swarm-ppl run from Python: print every expert call and,
about once a second, the robots' poses.

    python watch.py RUN_DIR [--wait] [--plot FILE.png]

RUN_DIR is the run's --out directory: its telemetry.json names the run's
iceoryx2 domain and telemetry services (docs/TELEMETRY.md). --wait waits for the run
to start; the script ends when the run finishes or fails. --plot writes the
best-so-far curve with matplotlib (if installed) at the end.
"""

import argparse
import ctypes
import json
import math
import os
import sys
import time

import iceoryx2 as iox

# The records' C layouts come from the run itself: its telemetry.json
# carries them under `layouts` (docs/TELEMETRY.md), so this script declares
# no structure by hand: it reads the fields by name, whatever their offsets.
SCALARS = {"u32": ctypes.c_uint32, "u64": ctypes.c_uint64, "f32": ctypes.c_float, "f64": ctypes.c_double}


class Record(ctypes.Structure):
    """A fixed-layout telemetry record; iceoryx2 matches it by TYPE_NAME."""

    TYPE_NAME = ""

    @classmethod
    def type_name(cls) -> str:
        return cls.TYPE_NAME


def record_types(info, path):
    """A ctypes structure per record of info["layouts"], checked against the
    sizes and offsets stated there."""
    if not info.get("layouts"):
        sys.exit(f"{path}: no `layouts`: the run was made by a swarm-ppl older than this script")
    types = {}
    for layout in info["layouts"]:
        fields = []
        for f in layout["fields"]:
            ctype = SCALARS.get(f["type"]) or types[f["type"]]
            fields.append((f["name"], ctype * f["count"] if "count" in f else ctype))
        cls = type(layout["name"], (Record,), {"_fields_": fields, "TYPE_NAME": layout["type_name"]})
        wrong = [f["name"] for f in layout["fields"] if getattr(cls, f["name"]).offset != f["offset"]]
        if ctypes.sizeof(cls) != layout["size"] or ctypes.alignment(cls) != layout["align"] or wrong:
            sys.exit(f"{path}: {layout['name']}: ctypes lays it out otherwise ({wrong or 'size'})")
        types[layout["name"]] = cls
    return types


EVENTS = {1: "started", 2: "init done", 3: "call shown", 4: "finished", 5: "failed"}


def telemetry_of(run_dir, wait):
    """RUN_DIR/telemetry.json (waiting for it if asked)."""
    path = os.path.join(run_dir, "telemetry.json")
    deadline = time.monotonic() + 300
    while True:
        try:
            with open(path, encoding="utf-8") as f:
                return json.load(f)
        except (FileNotFoundError, json.JSONDecodeError):
            if not wait or time.monotonic() > deadline:
                sys.exit(
                    f"{path}: missing: the run has not started (pass --wait) "
                    "or was started with --no-telemetry"
                )
            time.sleep(0.005)


def subscribe(info, types, wait):
    """A node in the run's domain and a subscriber to each service."""
    config = iox.config.default()
    config.global_cfg.prefix = iox.FileName.new(info["prefix"])
    root = info["root"] if info["root"].endswith("/") else info["root"] + "/"
    config.global_cfg.root_path = iox.Path.new(root)
    node = iox.NodeBuilder.new().config(config).create(iox.ServiceType.Ipc)
    deadline = time.monotonic() + 300
    while True:
        try:
            subs = {}
            for key, record in (("calls", "CallSample"), ("poses", "PoseSample"), ("events", "RunEvent")):
                name = iox.ServiceName.new(info[key + "_service"])
                service = node.service_builder(name).publish_subscribe(types[record]).open()
                subs[key] = service.subscriber_builder().create()
            return node, subs
        except Exception as e:  # the run has not created its services yet
            if not wait or time.monotonic() > deadline:
                sys.exit(f"cannot open the run's telemetry services: {e}")
            time.sleep(0.005)


def fmt(v):
    return "-" if math.isnan(v) else f"{v:.4f}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("run_dir")
    parser.add_argument("--wait", action="store_true", help="wait for the run to start")
    parser.add_argument("--plot", help="write the best-so-far curve to this PNG at the end")
    args = parser.parse_args()
    iox.set_log_level_from_env_or(iox.LogLevel.Error)
    info = telemetry_of(args.run_dir, args.wait)
    types = record_types(info, os.path.join(args.run_dir, "telemetry.json"))
    node, subs = subscribe(info, types, args.wait)
    curve, last_pose_print, ended = [], 0.0, None
    while ended is None:
        # Events first: a call published before an event is already buffered.
        while (s := subs["events"].receive()) is not None:
            kind = EVENTS.get(s.payload().contents.kind, "?")
            if kind in ("finished", "failed"):
                ended = kind
        while (s := subs["calls"].receive()) is not None:
            c = s.payload().contents
            curve.append((c.call, c.best_so_far))
            print(
                f"call {c.call} of {c.queries}: return {fmt(c.true_return)} best {fmt(c.best_so_far)} "
                f"alpha {fmt(c.alpha)} sigma {fmt(c.sigma)} states {c.bvr_states} pairs {c.pairs} "
                f"fit {fmt(c.fit_objective)} robot-steps {c.robot_steps} t {c.wall_seconds:.2f}s",
                flush=True,
            )
        latest = None
        while (s := subs["poses"].receive()) is not None:
            p = s.payload().contents
            latest = (p.seq, p.call, p.step, p.robots, p.lanes,
                      [(q.x, q.y, q.heading) for q in p.poses[: min(p.count, len(p.poses))]])
        now = time.monotonic()
        if latest is not None and now - last_pose_print > 1.0:
            seq, call, step, robots, lanes, poses = latest
            first_lane = " ".join(f"({x:.1f}, {y:.1f}, {h:.2f})" for x, y, h in poses[:robots])
            print(f"poses #{seq} during call {call}, step {step}, {lanes} lanes: lane 0 {first_lane}",
                  flush=True)
            last_pose_print = now
        if ended is None and not os.path.isdir(info["root"]):
            ended = "ended (domain gone)"
        time.sleep(0.002)
    print(f"run {ended} after {len(curve)} expert calls", flush=True)
    if args.plot:
        try:
            import matplotlib

            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            print("--plot needs matplotlib (pip install matplotlib)", file=sys.stderr)
            return
        plt.plot([c for c, _ in curve], [b for _, b in curve])
        plt.xlabel("expert call")
        plt.ylabel("best true return so far")
        plt.savefig(args.plot)


if __name__ == "__main__":
    main()
