#!/usr/bin/env python3
"""Turns the JSON of bench_predictor_step (--benchmark_out=FILE --benchmark_out_format=json,
run with --benchmark_repetitions=N --benchmark_report_aggregates_only=true) into the Markdown
tables of docs/benchmarks.md. Only medians are used; every number comes from the one file.

    python3 bench/summarize_benchmarks.py build-bench/bench_predictor_step.json
"""

import json
import sys

SCALE = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}


def load(path):
    with open(path, encoding="utf-8") as f:
        data = json.load(f)
    medians = {}
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") == "median":
            unit = SCALE[b.get("time_unit", "ns")]
            b["real_ns"] = b["real_time"] * unit
            b["cpu_ns"] = b["cpu_time"] * unit
            medians[b["run_name"]] = b
    return data["context"], medians


def fmt(ns):
    return f"{ns:.1f}" if ns < 1000 else f"{ns:.0f}"


def main(path):
    context, m = load(path)
    out = []
    out.append(f"Context: {context.get('date')}, {context.get('num_cpus')} CPUs at "
               f"{context.get('mhz_per_cpu')} MHz, load average {context.get('load_avg')}, "
               f"libbenchmark build type {context.get('library_build_type')}.")
    out.append("")

    dims = sorted({int(k.split("/n:")[1].split("/")[0]) for k in m if k.startswith("BM_PolytopicStep/")})
    verts = sorted({int(k.split("vertices:")[1]) for k in m if k.startswith("BM_PolytopicStep/")})
    for clock, key in (("CPU time", "cpu_ns"), ("wall-clock time", "real_ns")):
        out.append(f"Median {clock} per step [ns]; ratio = polytopic / reference:")
        out.append("")
        out.append("| n | vertices | polytopic (IP_main) | naive (IP_direct) | reference loop | ratio | allocs/step (poly, naive) |")
        out.append("|---:|---:|---:|---:|---:|---:|:---:|")
        for n in dims:
            for v in verts:
                suffix = f"/n:{n}/vertices:{v}"
                p, q, r = (m.get(name + suffix) for name in ("BM_PolytopicStep", "BM_NaiveStep", "BM_ReferenceStep"))
                if not (p and q and r):
                    continue
                ratio = p[key] / r[key]
                mark = "**" if (n == 4 and v == 8) else ""
                out.append(f"| {mark}{n}{mark} | {mark}{v}{mark} | {fmt(p[key])} | {fmt(q[key])} | {fmt(r[key])} | "
                           f"{mark}{ratio:.2f}{mark} | {p['allocs_per_step']:g}, {q['allocs_per_step']:g} |")
        out.append("")

    der = [k for k in m if k.startswith("BM_PolytopicDerivative/")]
    if der:
        out.append("PolytopicPredictor::derivative alone (8 vertices), median CPU / wall [ns]:")
        out.append("")
        out.append("| n | derivative | full step | reference step |")
        out.append("|---:|---:|---:|---:|")
        for k in sorted(der, key=lambda s: int(s.split("/n:")[1].split("/")[0])):
            n = int(k.split("/n:")[1].split("/")[0])
            step = m.get(f"BM_PolytopicStep/n:{n}/vertices:8")
            ref = m.get(f"BM_ReferenceStep/n:{n}/vertices:8")
            out.append(f"| {n} | {fmt(m[k]['cpu_ns'])} / {fmt(m[k]['real_ns'])} | "
                       f"{fmt(step['cpu_ns'])} / {fmt(step['real_ns'])} | {fmt(ref['cpu_ns'])} / {fmt(ref['real_ns'])} |")
        out.append("")

    paired = sorted((k for k in m if k.startswith("BM_PairedRatio/")),
                    key=lambda s: int(s.split("/n:")[1].split("/")[0]))
    if paired:
        out.append("Polytopic step and reference timed in alternating 200-step chunks (`BM_PairedRatio`, "
                   "8 vertices, wall clock), medians:")
        out.append("")
        out.append("| n | polytopic [ns/step] | reference [ns/step] | ratio |")
        out.append("|---:|---:|---:|---:|")
        for k in paired:
            n = int(k.split("/n:")[1].split("/")[0])
            b = m[k]
            out.append(f"| {n} | {fmt(b['polytopic_ns'])} | {fmt(b['reference_ns'])} | {b['ratio']:.2f} |")
        out.append("")

    split = m.get("BM_PolytopicStepSplit/n:4/vertices:8")
    if split:
        out.append(f"Polytopic step with a non-Metzler A0 (split, -N x term active), n = 4, 8 vertices: "
                   f"{fmt(split['cpu_ns'])} ns CPU, {fmt(split['real_ns'])} ns wall, "
                   f"{split['allocs_per_step']:g} allocs/step.")
        out.append("")

    rows = [
        ("BM_HorizonPredictNovel", "predict(), novel (IP_main), euler"),
        ("BM_HorizonPredictNaive", "predict(), naive (IP_direct), euler"),
        ("BM_HorizonStepLoopNovel/store:0", "200 x EulerIntegrator::step, polytopic, nothing stored"),
        ("BM_HorizonStepLoopNovel/store:1", "same, each step copied into preallocated arrays"),
        ("BM_HorizonStepLoopNaive/store:0", "200 x EulerIntegrator::step, naive, nothing stored"),
        ("BM_HorizonStepLoopNaive/store:1", "same, each step copied into preallocated arrays"),
        ("BM_HorizonSetupTransform", "choose_metzler_transform(A0) alone (identity case)"),
        ("BM_HorizonSetupPredictor", "PolytopicPredictor + EulerIntegrator construction alone"),
    ]
    out.append("2 s horizon at dt = 0.01 (200 steps), n = 4, 8 vertices, medians [us]:")
    out.append("")
    out.append("| what | CPU [us] | wall [us] | heap allocations per call |")
    out.append("|:---|---:|---:|---:|")
    for name, what in rows:
        b = m.get(name)
        if b:
            out.append(f"| {what} (`{name}`) | {b['cpu_ns'] / 1e3:.2f} | {b['real_ns'] / 1e3:.2f} | "
                       f"{b['allocs_per_call']:g} |")
    out.append("")
    print("\n".join(out))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "build-bench/bench_predictor_step.json")
