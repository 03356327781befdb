"""Run every benchmark and write bench/results.json and bench/RESULTS.md."""

from __future__ import annotations

import json
import os
import platform
import sys
from datetime import UTC, datetime
from pathlib import Path

from bench import (
    brain_bench,
    colony_bench,
    evolve_bench,
    friction_bench,
    loop_bench,
    replicate_bench,
    startup_bench,
    vision_bench,
)
from selfrep_cli.record.metadata import environment, git_revision

HERE = Path(__file__).resolve().parent


def machine() -> dict[str, str]:
    return {
        "date": f"{datetime.now(UTC):%Y-%m-%d %H:%M} UTC",
        "revision": git_revision(),
        "processor": platform.processor() or platform.machine(),
        "cpus": str(os.cpu_count()),
        **environment(),
    }


def main() -> int:
    results = (
        startup_bench.run()
        + brain_bench.run()
        + loop_bench.run()
        + friction_bench.run()
        + evolve_bench.run()
        + replicate_bench.run()
        + colony_bench.run()
        + vision_bench.run()
    )
    doc = {"machine": machine(), "benchmarks": results}
    (HERE / "results.json").write_text(json.dumps(doc, indent=2) + "\n")
    lines = [
        "# Benchmark results",
        "",
        "Written by `make bench` (generated: do not edit). Run: "
        + ", ".join(f"{k} {v}" for k, v in doc["machine"].items()),
        "",
        "| benchmark | figures | judged by | ratio |",
        "|---|---|---|---|",
    ]
    for r in results:
        figures = "; ".join(f"{k} = {v:.4g}" for k, v in r["figures"].items())
        lines.append(f"| {r['name']} | {figures} | {r['ratio_name']} | {r['ratio']:.3g} |")
    (HERE / "RESULTS.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
