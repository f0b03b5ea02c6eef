#!/usr/bin/env python3
"""Strong scaling of `mpirun -np R tviv ...` against one process (issue 15; bench/RESULTS.md,
Session 7: MPI). Wall time of whole runs (start-up included), each configuration `--reps` times
interleaved, and the per-rank figures of the "distributed" report section (time per rank, bytes
sent, cache hit rates). Usage:
  python3 bench/mpi_scaling.py build/apps/tviv DATA.vti [--steps 5] [--reps 3]
"""
import argparse, json, os, statistics, subprocess, tempfile, time

p = argparse.ArgumentParser()
p.add_argument("tviv"); p.add_argument("data")
p.add_argument("--steps", type=int, default=5); p.add_argument("--reps", type=int, default=3)
p.add_argument("--threads", type=int, default=1)
p.add_argument("--mpirun-options", default="", help="e.g. \"--bind-to none\"")
p.add_argument("--kinds", default="extract,validate,render")
a = p.parse_args()
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
tmp = tempfile.mkdtemp(prefix="tviv-mpi-scaling-")
series = ["--data", a.data, "--scale-steps", str(a.steps), "--scale", "0.05"]
seed = os.path.join(tmp, "seed.xit")
subprocess.run([a.tviv, "extract", *series, "--alpha", "20", "--beta", "40", "--no-validate",
                "-o", os.path.join(tmp, "w.tv4"), "--table-cache", seed, "--quiet"], check=True, env=env)

def command(kind, out):
    if kind == "extract":
        return ["extract", *series, "--alpha", "20", "--beta", "40", "--no-validate", "--json",
                "--table-cache", seed, "-o", out + ".tv4"]
    if kind == "validate":
        return ["validate", *series, "--alpha", "20", "--beta", "40", "--json", "--table-cache", seed]
    return ["render", *series, "--interval", "20", "40", "--effects", "volume", "--size", "256", "256",
            "--json", "-o", out + ".png"]

def run(kind, ranks, i):
    out = os.path.join(tmp, f"{kind}-{ranks}-{i}")
    args = [a.tviv, *command(kind, out), "--threads", str(a.threads), "--quiet"]
    if ranks:
        args = ["mpirun", "-q", "--oversubscribe", *a.mpirun_options.split(), "-np", str(ranks), *args]
    load = open("/proc/loadavg").read().split()[0]
    t = time.monotonic()
    r = subprocess.run(args, capture_output=True, text=True, env=env)
    wall = time.monotonic() - t
    if r.returncode != 0:
        raise SystemExit(r.stderr)
    return wall, json.loads(r.stdout), load

for kind in a.kinds.split(","):
    walls = {0: [], 2: []}
    last = {}
    loads = []
    for i in range(a.reps):
        for ranks in (0, 2):
            w, j, load = run(kind, ranks, i)
            walls[ranks].append(w); last[ranks] = j; loads.append(load)
    m0, m2 = statistics.median(walls[0]), statistics.median(walls[2])
    print(f"{kind}: one process {m0:.2f} s, 2 ranks {m2:.2f} s (medians of {a.reps}; "
          f"speed-up {m0 / m2:.2f}); load averages seen {min(loads)}-{max(loads)}")
    d = last[2].get("distributed", {})
    for r in d.get("per_rank", []):
        print(f"   rank {r['rank']} pairs {r['pairs']}: extract {r['seconds']['extract']:.2f} s, "
              f"join+hand-over {r['seconds']['join_and_hand_over']:.2f} s, sent {r['bytes']['sent']} B, "
              f"received {r['bytes']['received']} B, shared points {r['points_shared_with_previous_rank']}, "
              f"cache hit rate {r['cache']['hit_rate']:.4f} ({r['cache']['misses']} misses)")
    if kind != "render":
        s = last[0]["stats"]
        print(f"   one process: extraction {s['seconds']['extract_total']:.2f} s over {a.steps - 1} pairs, "
              f"{s['simplices']} simplices, cache hit rate {s['cache']['hit_rate']:.4f}")
    else:
        print("   stages (one process):", {st["name"]: round(st["seconds"], 2) for st in last[0]["stages"]})
        print("   stages (2 ranks, rank 0):", {st["name"]: round(st["seconds"], 2) for st in last[2]["stages"]})
