"""REG round trips from Python over loopback: p50/p99 for one apartment target and for a batch
of ten, and REG per second through `refer_plan` (1000 planned states of ten targets in one
call) — the same requests as examples/grpc_bench.rs, which creates the `bench_apartment` agent;
this script creates it too when it is missing.

    python clients/python/bench.py --addr 127.0.0.1:50051 [--calls 2000]
"""

import argparse
import pathlib
import time

from kbreg import Client, NotFound, replace

ROOT = pathlib.Path(__file__).resolve().parents[2]
APARTMENT = ROOT / "corpora/sarthou_apartment/ontology"
AGENT, TARGET = "bench_apartment", "cup_O_2"
BATCH = [f"room_B_cup_{i}" for i in range(7)] + ["cup_O_0", "cup_O_2", "cup_O_3"]
# the states of kbreg_core::corpus::plan: one object repainted per state
REPAINTED = ["room_B_cube_0", "room_B_cube_1", "room_B_cup_2", "room_B_cup_5", "cup_O_3"]
COLOURS = ["green", "red", "blue", "yellow", "black", "white"]


def percentiles(us):
    us = sorted(us)
    at = lambda q: us[round((len(us) - 1) * q)]  # noqa: E731
    return at(0.5), at(0.99)


def measure(what, call, n):
    for _ in range(min(100, n)):
        call()
    us = []
    for _ in range(n):
        t = time.perf_counter()
        call()
        us.append((time.perf_counter() - t) * 1e6)
    p50, p99 = percentiles(us)
    print(f"{what:<44} p50 {p50:>8.1f} µs   p99 {p99:>8.1f} µs   ({n} calls)")
    return p50, p99


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--addr", default="127.0.0.1:50051")
    parser.add_argument("--calls", type=int, default=2000)
    args = parser.parse_args()
    kb = Client(args.addr)
    kb.wait_ready()
    try:
        kb.agent(AGENT)
    except NotFound:
        files = ["expe_ontology.owl", "living_room.owl", "office.owl", "bedroom.owl"]
        kb.create_agent(AGENT, files=[APARTMENT / f for f in files])
    e = kb.refer(AGENT, TARGET)
    print(f'{TARGET}: "{e.text}" cost {e.cost:g} ({e.nodes} nodes)')
    overlay = [replace("room_B_cube_0", "hasColor", ["green"])]
    n = args.calls
    for what, call in [
        ("Python Refer, one target", lambda: kb.refer(AGENT, TARGET)),
        ("Python Refer, one target, on an overlay", lambda: kb.refer(AGENT, TARGET, overlay=overlay)),
        ("Python ReferBatch, 10 targets", lambda: kb.refer_batch(AGENT, BATCH)),
    ]:
        measure(what, call, n if "Batch" not in what else n // 4)
    states = [
        ([replace(REPAINTED[i % len(REPAINTED)], "hasColor", [COLOURS[i % len(COLOURS)]])], BATCH) for i in range(1000)
    ]
    for brief in [False, True]:
        rates = []
        for _ in range(max(3, n // 400)):
            t = time.perf_counter()
            kb.refer_plan(AGENT, states, brief=brief)
            rates.append(len(states) * len(BATCH) / (time.perf_counter() - t))
        rates.sort()
        what = "brief" if brief else "full answers"
        print(f"Python refer_plan, 1000 states x 10 targets ({what}): median {rates[len(rates) // 2]:.0f} REG/s")


if __name__ == "__main__":
    main()
