#!/usr/bin/env python3
"""CPU time (user + sys, seconds) of compiling one translation unit with its build's own command.

  scripts/tu-cpu-time.py BUILD/compile_commands.json SOURCE_SUFFIX [EXTRA FLAG...]

Re-runs SOURCE's command from the compilation database (without ccache), with the extra flags
appended (so they win: e.g. -O0, -g0, -include-pch X), object to a temporary file. On a machine
shared with other builds, wall times mean little; CPU time of pairs compiled back to back is the
figure to compare (bench/RESULTS.md, CI time)."""
import json, os, resource, shlex, subprocess, sys, tempfile

db = json.load(open(sys.argv[1]))
suffix, extra = sys.argv[2], sys.argv[3:]
entry = next(e for e in db if e["file"].endswith(suffix))
args = shlex.split(entry["command"]) if "command" in entry else list(entry["arguments"])
if os.path.basename(args[0]) == "ccache":
    args = args[1:]
cmd, skip = [], False
for a in args:
    if skip:
        skip = False
        continue
    if a == "-o":
        skip = True
        continue
    cmd.append(a)
with tempfile.TemporaryDirectory() as tmp:
    cmd += extra + ["-o", os.path.join(tmp, "tu.o")]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    run = subprocess.run(cmd, cwd=entry["directory"], capture_output=True, text=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
if run.returncode:
    sys.stderr.write(run.stderr[-2000:])
    sys.exit(run.returncode)
cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
print("%.2f %s %s" % (cpu, suffix, " ".join(extra)))
