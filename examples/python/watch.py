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

MAX_POSES = 2048  # MAX_SWARM (64) x MAX_LANES (32)


# The layouts of docs/TELEMETRY.md; the Rust test `records::tests` pins the
# same sizes and offsets. The type names must match the Rust ones exactly.
class Record(ctypes.Structure):
    """A fixed-layout telemetry record; iceoryx2 matches it by TYPE_NAME."""

    TYPE_NAME = ""

    @classmethod
    def type_name(cls) -> str:
        return cls.TYPE_NAME


class CallSample(Record):
    _fields_ = [
        ("call", ctypes.c_uint64),
        ("true_return", ctypes.c_double),
        ("best_so_far", ctypes.c_double),
        ("alpha", ctypes.c_double),
        ("sigma", ctypes.c_double),
        ("bvr_states", ctypes.c_uint64),
        ("pairs", ctypes.c_uint64),
        ("fit_objective", ctypes.c_double),
        ("robot_steps", ctypes.c_uint64),
        ("wall_seconds", ctypes.c_double),
        ("queries", ctypes.c_uint32),
        ("fit_at_pass_limit", ctypes.c_uint32),
    ]

    TYPE_NAME = "swarm_ppl::telemetry::CallSample/v1"


class Pose(Record):
    _fields_ = [("x", ctypes.c_float), ("y", ctypes.c_float), ("heading", ctypes.c_float)]

    TYPE_NAME = "swarm_ppl::telemetry::Pose/v1"


class PoseSample(Record):
    _fields_ = [
        ("seq", ctypes.c_uint64),
        ("call", ctypes.c_uint32),
        ("step", ctypes.c_uint32),
        ("robots", ctypes.c_uint32),
        ("lanes", ctypes.c_uint32),
        ("count", ctypes.c_uint32),
        ("reserved", ctypes.c_uint32),
        ("poses", Pose * MAX_POSES),
    ]

    TYPE_NAME = "swarm_ppl::telemetry::PoseSample/v1"


class RunEvent(Record):
    _fields_ = [
        ("kind", ctypes.c_uint32),
        ("robots", ctypes.c_uint32),
        ("calls", ctypes.c_uint64),
        ("queries", ctypes.c_uint64),
        ("wall_seconds", ctypes.c_double),
        ("best_so_far", ctypes.c_double),
        ("arena_width", ctypes.c_double),
        ("lanes", ctypes.c_uint32),
        ("reserved", ctypes.c_uint32),
        ("arena_height", ctypes.c_double),
    ]

    TYPE_NAME = "swarm_ppl::telemetry::RunEvent/v2"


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


def subscribe(info, wait):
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
            for key, ctype in (("calls", CallSample), ("poses", PoseSample), ("events", RunEvent)):
                name = iox.ServiceName.new(info[key + "_service"])
                service = node.service_builder(name).publish_subscribe(ctype).open()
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
    node, subs = subscribe(info, args.wait)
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
                      [(q.x, q.y, q.heading) for q in p.poses[: min(p.count, MAX_POSES)]])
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
