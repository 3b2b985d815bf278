#!/usr/bin/env bash
# Scale benchmark of posekit's pose-graph optimizer (issue 4, "Scale"): the synthetic
# generator at 10^4, 10^5 and 10^6 poses, optimised with the default pipeline; time per
# phase and peak memory (maximum resident set size from /usr/bin/time -v) per size.
#
#   bench/run_scale_bench.sh                         # sphere, 1e4 1e5 1e6 poses, seed 1
#   bench/run_scale_bench.sh --sizes "10000 100000"  # a subset
#   bench/run_scale_bench.sh --kind torus --seed 3 --timeout 1800
#   bench/run_scale_bench.sh --update-docs           # also rewrite the Scale results block
#                                                    # of bench/README.md and BENCHMARKS.md
#   bench/run_scale_bench.sh -- --rotation-sigma 0.05   # anything after -- goes to the example
#   bench/run_scale_bench.sh --render-only [--update-docs]  # redo the tables from the last logs
#
# Sets up what it needs: GNU time (apt-get install time, as root, if /usr/bin/time is
# missing) and the example (cargo build --release -p posekit-pgo --example scale).
# Each size runs once, in its own process, one after the other:
#   /usr/bin/time -v target/release/examples/scale --poses N --kind K --seed S --verbose
# Logs: bench/.work/scale/N.log (the example's output, one line per iteration) and N.time
# (GNU time's report). Results: bench/results/scale.md and bench/results/scale.json.
# A size that fails (out of memory, timeout) gets a row saying so, with what its log shows.
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(dirname "$HERE")"
SIZES="10000 100000 1000000"
KIND=sphere
SEED=1
TIMEOUT=0
UPDATE_DOCS=0
RENDER_ONLY=0
EXTRA=()
while [ $# -gt 0 ]; do
  case "$1" in
    --sizes) SIZES="$2"; shift 2 ;;
    --kind) KIND="$2"; shift 2 ;;
    --seed) SEED="$2"; shift 2 ;;
    --timeout) TIMEOUT="$2"; shift 2 ;;
    --update-docs) UPDATE_DOCS=1; shift ;;
    --render-only) RENDER_ONLY=1; shift ;;
    --) shift; EXTRA=("$@"); break ;;
    -h|--help) sed -n '2,19p' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) echo "unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done

log() { printf '[scale] %s\n' "$*" >&2; }

WORK="$HERE/.work/scale"
if [ "$RENDER_ONLY" = 1 ]; then
  # The sizes, start time and load averages of the last run (its logs are in $WORK).
  # shellcheck disable=SC1091
  . "$WORK/meta"
else
# 1. GNU time (for the maximum resident set size).
if [ ! -x /usr/bin/time ]; then
  if [ "$(id -u)" -ne 0 ]; then
    log "/usr/bin/time is missing: run as root, or: sudo apt-get install -y time"
    exit 1
  fi
  log "installing GNU time"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq time >/dev/null
fi

# 2. The example.
log "building the example (cargo build --release -p posekit-pgo --example scale)"
cargo build --release --quiet --manifest-path "$ROOT/Cargo.toml" -p posekit-pgo --example scale
TARGET_DIR="$(cargo metadata --format-version 1 --no-deps --manifest-path "$ROOT/Cargo.toml" \
  | python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')"
BIN="$TARGET_DIR/release/examples/scale"

# 3. Run each size.
mkdir -p "$WORK" "$HERE/results"
START="$(date -u '+%Y-%m-%d %H:%M UTC')"
LOAD_START="$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo n/a)"
for n in $SIZES; do
  log "$n poses: $BIN --poses $n --kind $KIND --seed $SEED --verbose ${EXTRA[*]:-}"
  cmd=("$BIN" --poses "$n" --kind "$KIND" --seed "$SEED" --verbose "${EXTRA[@]}")
  if [ "$TIMEOUT" != 0 ]; then
    # --foreground: timeout signals only the example and then reaps it, so that GNU time
    # still reports the killed process's peak RSS.
    cmd=(timeout --foreground --signal=KILL "$TIMEOUT" "${cmd[@]}")
  fi
  set +e
  /usr/bin/time -v -o "$WORK/$n.time" "${cmd[@]}" >"$WORK/$n.log" 2>&1
  status=$?
  set -e
  echo "$status" >"$WORK/$n.status"
  grep -E '^(phases|memory|iterations|final|at ground)' "$WORK/$n.log" | sed 's/^/    /' >&2 || true
  grep -E 'Maximum resident|Elapsed' "$WORK/$n.time" | sed 's/^\s*/    /' >&2 || true
  [ "$status" = 0 ] || log "$n poses: exit status $status (see $WORK/$n.log, $WORK/$n.time)"
done
LOAD_END="$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo n/a)"
printf 'SIZES=%q\nKIND=%q\nSEED=%q\nSTART=%q\nLOAD_START=%q\nLOAD_END=%q\nEXTRA=(%s)\n' \
  "$SIZES" "$KIND" "$SEED" "$START" "$LOAD_START" "$LOAD_END" "$(printf '%q ' "${EXTRA[@]}")" >"$WORK/meta"
fi

# 4. The tables.
export SIZES KIND SEED WORK START LOAD_START LOAD_END UPDATE_DOCS HERE ROOT
export EXTRA_ARGS="${EXTRA[*]:-}"
python3 - <<'PY'
import json, os, platform, re

work, here, root = os.environ["WORK"], os.environ["HERE"], os.environ["ROOT"]
sizes = [int(s) for s in os.environ["SIZES"].split()]
rows = []
for n in sizes:
    text = open(os.path.join(work, f"{n}.log"), errors="replace").read()
    tv = open(os.path.join(work, f"{n}.time"), errors="replace").read()
    status = int(open(os.path.join(work, f"{n}.status")).read().strip())
    m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", tv)
    rss = int(m.group(1)) * 1024 if m else None
    m = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): ([\d:.]+)", tv)
    wall = None
    if m:
        parts = [float(p) for p in m.group(1).split(":")]
        wall = sum(p * 60 ** k for k, p in enumerate(reversed(parts)))
    res = None
    for line in text.splitlines():
        if line.startswith("RESULT "):
            res = json.loads(line[len("RESULT "):])
    row = {"poses": n, "status": status, "max_rss_bytes": rss, "process_wall_s": wall, "result": res}
    if res is None:
        # Partial: what the log shows (graph size, generation, iterations done).
        g = re.search(r"(\d+) poses, (\d+) edges", text)
        row["edges"] = int(g.group(2)) if g else None
        g = re.search(r"generation: ([\d.]+) s", text)
        row["generation_s"] = float(g.group(1)) if g else None
        its = re.findall(r"stage (\d)\s+(\w+) it\s+(\d+)\s+cost (\S+).*t = ([\d.]+) s", text)
        row["iterations_done"] = [
            {"stage": int(s), "objective": o, "iteration": int(i), "cost": float(c), "elapsed_s": float(t)}
            for s, o, i, c, t in its
        ]
        row["tail"] = text.strip().splitlines()[-3:] if text.strip() else []
    rows.append(row)

def gib(b):
    if b is None:
        return "n/a"
    return f"{b / 2**30:.2f} GiB" if b >= 2**30 else f"{b / 2**20:.0f} MiB"

def f3(x):
    if x is None:
        return "n/a"
    return f"{x:.3f}" if x < 10 else f"{x:.1f}" if x < 1000 else f"{x:.0f}"

kind, seed = os.environ["KIND"], os.environ["SEED"]
extra = os.environ.get("EXTRA_ARGS", "")
cmd = f"bench/run_scale_bench.sh" + (f" --kind {kind}" if kind != "sphere" else "") \
    + (f" --seed {seed}" if seed != "1" else "") \
    + (f" --sizes \"{os.environ['SIZES']}\"" if os.environ["SIZES"] != "10000 100000 1000000" else "") \
    + (f" -- {extra}" if extra else "")
first = next((r["result"] for r in rows if r["result"]), None)
noise = (f"σ_R = {first['rotation_sigma']} rad, σ_t = {first['translation_sigma']}, "
         f"loop-closure probability {first['loop_closure_probability']}") if first else None
if noise is None:
    for r in rows:
        m = re.search(r"^noise: (.*)$", open(os.path.join(work, f"{r['poses']}.log"), errors="replace").read(), re.M)
        if m:
            noise = m.group(1)
            break
noise = noise or "noise: see the logs"
out = []
out.append(f"Measured {os.environ['START']} with `{cmd}` "
           f"(one run per size; load average {os.environ['LOAD_START']} at the start, "
           f"{os.environ['LOAD_END']} at the end; {platform.platform()}, {os.cpu_count()} cores).")
out.append("")
out.append(f"Graph: `synthetic::generate_3d`, {kind} trajectory, seed {seed}, {noise}, "
           "odometry initial values (unused: the default pipeline initialises by the chordal relaxation). "
           "Solver: `Options::default()` (chordal init → chordal objective, tol 1e-3 → full ½χ², tol 1e-8; LM; "
           "linear solves by sparse Cholesky while the factor fits the 3 GiB budget, else PCG with a subgraph preconditioner — "
           "*linear solves* says which ran, the stage cells the CG iterations). "
           "Times in seconds; *solver* = `Solution::timings.total` (setup + init + stages + final evaluation), "
           "*process* = wall time of the whole process (also generation, the ground-truth evaluation, printing); "
           "peak RSS = GNU time's maximum resident set size.")
out.append("")
out.append("| poses | edges | linear solves | generation | setup | init | chordal stage (it) | full stage (it) | solver | process | iterations | peak RSS | final ½χ² | ½χ² at ground truth | final / truth |")
out.append("|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
def solver_of(n):
    # the example's "linear solver: Direct (budget 3072 MiB), CG iterations …" line
    text = open(os.path.join(work, f"{n}.log"), errors="replace").read()
    m = re.search(r"^linear solver: (\w+)", text, re.M)
    return {"Direct": "direct (Cholesky)", "Iterative": "iterative (PCG)"}.get(m.group(1), m.group(1)) if m else "n/a"

for r in rows:
    res = r["result"]
    if res:
        st = {s["objective"]: s for s in res["stages"]}
        def stage(name):
            s = st.get(name)
            if s is None:
                return "–"
            cg = s.get("cg_iterations") or 0
            return f"{f3(s['time_s'])} ({s['iterations']}{f'; {cg} CG' if cg else ''})"
        out.append(
            f"| {res['poses']:,} | {res['edges']:,} | {solver_of(r['poses'])} | {f3(res['generation_s'])} | {f3(res['setup_s'])} | "
            f"{f3(res['init_s'])} | {stage('chordal')} | {stage('full')} | {f3(res['solver_total_s'])} | "
            f"{f3(r['process_wall_s'])} | {res['iterations']} | {gib(r['max_rss_bytes'])} | "
            f"{res['final_cost']:.6f} | {res['truth_cost']:.6f} | {res['final_cost'] / res['truth_cost']:.6f} |")
    else:
        done = r.get("iterations_done") or []
        what = (f"stopped (exit status {r['status']}{', killed' if r['status'] == 137 else ''}) "
                f"after {len(done)} iteration{'' if len(done) == 1 else 's'}, "
                f"last at t = {done[-1]['elapsed_s']:.1f} s" if done else f"stopped (exit status {r['status']}) before the first iteration")
        out.append(
            f"| {r['poses']:,} | {format(r['edges'], ',') if r['edges'] is not None else 'n/a'} | {solver_of(r['poses'])} | {f3(r['generation_s'])} | "
            f"{what} | | | | | {f3(r['process_wall_s'])} | | {gib(r['max_rss_bytes'])} | | | |")
out.append("")
out.append("Per iteration (elapsed time since `optimize` started, from the example's `--verbose` lines):")
out.append("")
out.append("| poses | iterations (stage objective it: cost @ elapsed s) |")
out.append("|---:|---|")
for r in rows:
    text = open(os.path.join(work, f"{r['poses']}.log"), errors="replace").read()
    its = re.findall(r"stage (\d)\s+(\w+) it\s+(\d+)\s+cost (\S+).*(accepted|rejected)\s+(?:CG\s+\d+\s+)?t = ([\d.]+) s", text)
    cells = "; ".join(f"{o} {i}: {float(c):.6e}{'' if a == 'accepted' else ' (rejected)'} @ {float(t):.1f}"
                      for s, o, i, c, a, t in its)
    out.append(f"| {r['poses']:,} | {cells or 'n/a'} |")
md = "\n".join(out) + "\n"
with open(os.path.join(here, "results", "scale.md"), "w") as f:
    f.write("# Scale benchmark\n\n" + md)
with open(os.path.join(here, "results", "scale.json"), "w") as f:
    json.dump({"measured": os.environ["START"], "command": cmd, "rows": rows}, f, indent=1)

if os.environ.get("UPDATE_DOCS") == "1":
    begin, end = "<!-- scale-bench:begin -->", "<!-- scale-bench:end -->"
    for doc in (os.path.join(here, "README.md"), os.path.join(root, "BENCHMARKS.md")):
        text = open(doc).read()
        a, b = text.find(begin), text.find(end)
        if a < 0 or b < a:
            print(f"[scale] {doc}: no {begin} … {end} block; not updated")
            continue
        with open(doc, "w") as f:
            f.write(text[: a + len(begin)] + "\n" + md + text[b:])
        print(f"[scale] updated {doc}")
print(md)
PY
