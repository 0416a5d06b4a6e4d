#!/usr/bin/env bash
# No rank holds the whole problem (docs/mpi-scaling.md, "Memory per rank"): a bar of N and of
# 4N particles (the length along x grows, the cross-section and so the ghost layer between two
# ranks' regions does not) runs 3 steps with a snapshot and a checkpoint at every step, on one
# process and on 2 ranks; each process's peak RSS comes from /usr/bin/time.
#
# The bound: G1 = peak(4N) - peak(N) on one process is what the 3N extra particles cost when one
# process holds them all. A rank that held the whole problem at any time (read the whole file,
# or gathered an output) would grow by at least G1 (the code before issue 31: 1.75 G1 on rank 0,
# it also held the gathered copy). A rank holding its share grows by half of it plus transients
# of at most about a share's columns (the first migration from the file's row ranges to the
# regions; an output's redistribution into one process's order, one column at a time), and a
# ghost layer that does not grow with N: measured 0.58-0.73 G1. The test asserts < 0.9 G1 on
# each rank. It can fail by noise on the peaks (allocator and MPI buffers: glibc keeps freed
# message buffers in the heap, some MB; G1 is some 90 MB here), or if the bisection cut the bar
# along another axis (the ghost layer would then grow with N).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.bash" "$@" # BIN, SRC, MPIEXEC, T, fail, Open MPI settings
[[ -x /usr/bin/time ]] || fail "/usr/bin/time is missing (Debian package 'time', scripts/setup.sh)"
cp "$SRC/tests/cli/data/mpi-memory.toml" "$T/m.toml"
declare -A LEN=([1]="4 mm" [4]="16 mm")
for k in 1 4; do
  S=(--set "body.bar.shape.max=[\"${LEN[$k]}\", \"4 mm\", \"4 mm\"]")
  "$BIN/foamgen" "$T/m.toml" "${S[@]}" -o "$T/p$k.h5" >/dev/null 2>&1
  /usr/bin/time -f %M -o "$T/rss1_$k.0" "$BIN/sphsolve" "$T/m.toml" "$T/p$k.h5" "${S[@]}" \
    -o "$T/r1_$k" -q --threads 1 > "$T/out1_$k"
  "$MPIEXEC" -np 2 -x OMP_NUM_THREADS=1 bash -c '/usr/bin/time -f %M -o "$0.$OMPI_COMM_WORLD_RANK" "$@"' \
    "$T/rss2_$k" "$BIN/sphsolve" "$T/m.toml" "$T/p$k.h5" "${S[@]}" -o "$T/r2_$k" --threads 1 \
    > "$T/out2_$k"
  ls "$T/r2_$k"/snap_000003.h5 "$T/r2_$k"/checkpoint.h5 "$T/r2_$k"/final.h5 >/dev/null ||
    fail "the 2-rank run of ${LEN[$k]} did not write its snapshots, checkpoint and final state"
  grep -q "2 ranks: communication" "$T/out2_$k" || fail "no communication summary on 2 ranks"
done
n1=$(h5dump -a /count "$T/p1.h5" | awk '/\(0\)/ {print $2}')
n4=$(h5dump -a /count "$T/p4.h5" | awk '/\(0\)/ {print $2}')
echo "particles: $n1 (N), $n4 (4N)"
for k in 1 4; do
  s=$([[ $k == 1 ]] && echo N || echo 4N)
  echo "1 process $s: $(grep 'files:' "$T/out1_$k" || true)"
  echo "2 ranks $s: $(grep 'files:' "$T/out2_$k" || true)"
done
echo "bytes per particle (4N): checkpoint $(( $(stat -c %s "$T/r2_4/checkpoint.h5") / n4 )), snapshot $(( $(stat -c %s "$T/r2_4/final.h5") / n4 ))"
# The ghosts per rank and step do not grow with N (the cut across the bar); there are some.
g1=$(sed -n 's/.* \([0-9]*\) ghosts$/\1/p' "$T/out2_1")
g4=$(sed -n 's/.* \([0-9]*\) ghosts$/\1/p' "$T/out2_4")
echo "ghosts per rank and step: $g1 (N), $g4 (4N)"
[[ $g1 -gt 0 && $g4 -le $((g1 * 3 / 2)) ]] || fail "ghosts $g1 (N) and $g4 (4N): not one fixed layer"
python3 - "$T" <<'PY'
import sys
T = sys.argv[1]
def kib(n): return int(open(f"{T}/{n}").read().split()[-1])
g1 = kib("rss1_4.0") - kib("rss1_1.0")
print(f"1 process: peak RSS {kib('rss1_1.0')} KiB (N), {kib('rss1_4.0')} KiB (4N), growth {g1} KiB")
assert g1 > 20000, f"the 4N run grew by only {g1} KiB on one process: the sizes do not differ"
bad = []
for r in (0, 1):
    a, b = kib(f"rss2_1.{r}"), kib(f"rss2_4.{r}")
    print(f"2 ranks, rank {r}: peak RSS {a} KiB (N), {b} KiB (4N), growth {b - a} KiB "
          f"= {(b - a) / g1:.2f} of one process's")
    if b - a >= 0.9 * g1:
        bad.append(f"rank {r} grew by {b - a} KiB, over 0.9 of one process's {g1} KiB")
assert not bad, "; ".join(bad)
PY
echo "load average: $(cut -d' ' -f1 /proc/loadavg)"
echo "mpi memory: each rank grows by its share"
