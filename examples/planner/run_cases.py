"""Runs the four planning case studies against a kbreg server and prints each plan.

    cargo run --release -- serve &            # prints its address
    python examples/planner/run_cases.py --addr 127.0.0.1:50051

Exit status 0 when every case gives the thesis' plan and costs.
"""

from __future__ import annotations

import argparse
import pathlib
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

from cases import CASES, CaseFailed, cleanup  # noqa: E402
from kbreg import Client, KbregError  # noqa: E402
from planner import show  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--addr", default="127.0.0.1:50051", help="the kbreg server")
    parser.add_argument("--repeat", type=int, default=1, help="plan each case this many times (timing)")
    args = parser.parse_args()
    kb = Client(args.addr)
    kb.wait_ready()
    passed = failed = 0
    for title, case in CASES:
        try:
            started = time.perf_counter()
            plan, notes = case(kb)
            seconds = [plan.seconds]
            for _ in range(args.repeat - 1):
                seconds.append(case(kb)[0].seconds)
            total = time.perf_counter() - started
        except (CaseFailed, KbregError) as e:
            failed += 1
            print(f"{title}\n  FAILED: {e}\n")
            continue
        passed += 1
        print(show(title, plan))
        for n in notes:
            print(f"  ({n})")
        best = min(seconds) * 1e3
        print(f"  planner run time: {best:.1f} ms (best of {len(seconds)}); case with agent set-up {total * 1e3:.0f} ms\n")
    cleanup(kb)
    print(f"planner cases: {passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
