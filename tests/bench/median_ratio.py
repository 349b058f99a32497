#!/usr/bin/env python3
"""Ratio of the median CPU times of two benchmarks in a Google Benchmark JSON output.

usage: median_ratio.py results.json NUMERATOR DENOMINATOR
(run the benchmarks with --benchmark_repetitions=N so that the "_median" aggregates exist)
"""
import json
import sys


def median_cpu_time(benchmarks, name):
    for b in benchmarks:
        if b.get("run_name") == name and b.get("aggregate_name") == "median":
            return b["cpu_time"]
    sys.exit(f"no median for {name}: run with --benchmark_repetitions > 1")


results, numerator, denominator = sys.argv[1], sys.argv[2], sys.argv[3]
benchmarks = json.load(open(results))["benchmarks"]
a, b = median_cpu_time(benchmarks, numerator), median_cpu_time(benchmarks, denominator)
print(f"{numerator} / {denominator} = {a:.6g} / {b:.6g} = {a / b:.4f}")
