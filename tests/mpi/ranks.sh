#!/usr/bin/env bash
# sphsolve on several MPI ranks gives the result of one rank bit for bit (docs/mpi.md):
# the same files (final state, checkpoint, every snapshot: dataset-identical, each rank reading
# and writing only its rows; the retired body, gathered: byte-identical) on 1, 2 and 3 ranks with
# dormant bodies, a stage, variable h, XSPH, artificial stress and a pressure-only pair; a
# restart from 2 ranks onto 1, from 1 onto 2, from 4 onto 3, from 3 onto 2 and onto 1 (and a
# 3-rank checkpoint equal to one process's); the run.stop monitor; a stage by event
# (retire_when); a signal; diagnostics within round-off; a corrupt row in the second rank's share
# is found (checksum chained over the ranks); bad input exits 2 on every rank.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.bash" "$@" # BIN, SRC, MPIEXEC, T, fail, Open MPI settings
mpi() { local n=$1; shift; "$MPIEXEC" -np "$n" -x OMP_NUM_THREADS=1 "$BIN/sphsolve" "$@" -q --threads 1; }
same() { cmp -s "$1" "$2" || fail "$1 differs from $2"; }
# Files written by several ranks (each rank its rows, docs/mpi.md "Files") are dataset-identical
# to one process's: the same datasets, values and attributes (h5diff finds no difference).
command -v h5diff >/dev/null || fail "h5diff is missing (Debian package hdf5-tools)"
same_h5() {
  [[ -f $1 && -f $2 ]] || fail "missing $1 or $2"
  h5diff "$1" "$2" > "$T/h5diff.out" 2>&1 || { cat "$T/h5diff.out" >&2; fail "$2 differs from $1"; }
}

cp "$SRC/tests/cli/data/mpi-stages.toml" "$T/m.toml"
cp "$SRC/tests/cli/data/small-impact.toml" "$T/s.toml"
"$BIN/foamgen" "$T/m.toml" -o "$T/pm.h5" >/dev/null 2>&1
"$BIN/foamgen" "$T/s.toml" -o "$T/ps.h5" >/dev/null 2>&1

# References on one process (two threads).
"$BIN/sphsolve" "$T/m.toml" "$T/pm.h5" -o "$T/m1" -q --threads 2 >/dev/null
"$BIN/sphsolve" "$T/s.toml" "$T/ps.h5" -o "$T/s1" -q --threads 2 >/dev/null
[[ -f $T/m1/retired_bumper.h5 ]] || fail "the stage did not retire the bumper"

snaps=$(cd "$T/m1" && ls snap_*.h5)
[[ $(wc -w <<< "$snaps") -ge 2 ]] || fail "the reference run wrote fewer than 2 snapshots"
for n in 2 3; do
  mpi $n "$T/m.toml" "$T/pm.h5" -o "$T/m$n" > "$T/m$n.out"
  for f in final.h5 checkpoint.h5 $snaps; do same_h5 "$T/m1/$f" "$T/m$n/$f"; done
  same "$T/m1/retired_bumper.h5" "$T/m$n/retired_bumper.h5"
  [[ $(cd "$T/m$n" && ls snap_*.h5) == "$snaps" ]] || fail "$n ranks wrote other snapshots"
  ! ls "$T/m$n" | grep -q '\.tmp\.' || fail "$n ranks left a temporary file behind"
  grep -q "$n ranks: communication" "$T/m$n.out" || fail "no communication summary on $n ranks"
  # How the ranks wrote (CMake sets SPH_EXPECT_WRITES: "MPI-IO" with HDF5's MPI build).
  if [[ -n ${SPH_EXPECT_WRITES:-} ]]; then
    grep -q "states written.*$SPH_EXPECT_WRITES" "$T/m$n.out" ||
      fail "$n ranks did not write their rows as expected ($SPH_EXPECT_WRITES): $(grep 'states written' "$T/m$n.out")"
  fi
done
mpi 2 "$T/s.toml" "$T/ps.h5" -o "$T/s2" >/dev/null
same_h5 "$T/s1/final.h5" "$T/s2/final.h5"
# sphpost reads the files of 3 ranks as one process's (the restarts below read checkpoints of 2, 3
# and 4 ranks on one process: their checksums, chained over the ranks' rows, hold).
if [[ -x $BIN/sphpost ]]; then
  "$BIN/sphpost" vtk "$T/m1" -o "$T/v1" >/dev/null
  "$BIN/sphpost" vtk "$T/m3" -o "$T/v3" >/dev/null
  for f in "$T"/v1/*.vtu; do same "$f" "$T/v3/$(basename "$f")"; done
fi

# Diagnostics: sums of per-rank sums, equal within round-off.
python3 - "$T/m1/diagnostics.csv" "$T/m2/diagnostics.csv" <<'PY'
import csv, sys
a = list(csv.DictReader(open(sys.argv[1])))
b = list(csv.DictReader(open(sys.argv[2])))
assert len(a) == len(b) > 10, (len(a), len(b))
for ra, rb in zip(a, b):
    assert ra["step"] == rb["step"] and ra["time"] == rb["time"] and ra["dt"] == rb["dt"]
    assert ra["dt_limiter"] == rb["dt_limiter"] and ra["n_active"] == rb["n_active"]
    for k in ("mass", "e_kin", "e_int", "e_total"):
        x, y = float(ra[k]), float(rb[k])
        assert abs(x - y) <= 1e-12 * abs(x), (ra["step"], k, x, y)
PY

# Restarts across rank counts continue exactly.
mpi 2 "$T/m.toml" "$T/pm.h5" -o "$T/r21" --set run.max_steps=100 >/dev/null
"$BIN/sphsolve" "$T/m.toml" -o "$T/r21" --restart -q --threads 2 >/dev/null
same "$T/m1/final.h5" "$T/r21/final.h5"
"$BIN/sphsolve" "$T/m.toml" "$T/pm.h5" -o "$T/r12" -q --threads 1 --set run.max_steps=130 >/dev/null
mpi 2 "$T/m.toml" -o "$T/r12" --restart >/dev/null
same_h5 "$T/m1/final.h5" "$T/r12/final.h5"
mpi 4 "$T/m.toml" "$T/pm.h5" -o "$T/r43" --set run.max_steps=60 >/dev/null
mpi 3 "$T/m.toml" -o "$T/r43" --restart >/dev/null
same_h5 "$T/m1/final.h5" "$T/r43/final.h5"
# A checkpoint of 3 ranks is that of one process at the same step; 3 ranks onto 2 and onto 1.
"$BIN/sphsolve" "$T/m.toml" "$T/pm.h5" -o "$T/c1" -q --threads 1 --set run.max_steps=80 >/dev/null
mpi 3 "$T/m.toml" "$T/pm.h5" -o "$T/r32" --set run.max_steps=80 >/dev/null
same_h5 "$T/c1/checkpoint.h5" "$T/r32/checkpoint.h5"
cp -r "$T/r32" "$T/r31"
mpi 2 "$T/m.toml" -o "$T/r32" --restart >/dev/null
same_h5 "$T/m1/final.h5" "$T/r32/final.h5"
"$BIN/sphsolve" "$T/m.toml" -o "$T/r31" --restart -q --threads 2 >/dev/null
same "$T/m1/final.h5" "$T/r31/final.h5"

# The run.stop monitor measures the gathered state: same probes, same end.
cat >> "$T/s.toml" <<'TOML'
stop = { metric = "hole_diameter", body = "plate", every = "0.3 us", tolerance = 0.5 }
TOML
"$BIN/sphsolve" "$T/s.toml" "$T/ps.h5" -o "$T/t1" -q --threads 2 > "$T/t1.out"
mpi 2 "$T/s.toml" "$T/ps.h5" -o "$T/t2" > "$T/t2.out"
grep "hole_diameter" "$T/t1.out" > "$T/t1.probes" || fail "no stop probes"
grep "hole_diameter" "$T/t2.out" > "$T/t2.probes" || fail "no stop probes on 2 ranks"
same "$T/t1.probes" "$T/t2.probes"
same_h5 "$T/t1/final.h5" "$T/t2/final.h5"

# A stage by event (body.retire_when) samples the gathered state too: the same samples, the
# same retirement, the same files.
W=(--set 'run.end_time=10 us' --set 'body.plate.retire_when={every="0.25 us", tolerance=0.01, after="1 us"}')
grep -v '^stop' "$T/s.toml" > "$T/w.toml"
"$BIN/sphsolve" "$T/w.toml" "$T/ps.h5" -o "$T/w1" -q --threads 2 "${W[@]}" > "$T/w1.out"
mpi 2 "$T/w.toml" "$T/ps.h5" -o "$T/w2" "${W[@]}" > "$T/w2.out"
grep -q "settled: retiring the body" "$T/w1.out" || fail "retire_when did not retire the plate"
grep "hole_diameter\|retired" "$T/w1.out" > "$T/w1.probes"
grep "hole_diameter\|retired" "$T/w2.out" > "$T/w2.probes"
same "$T/w1.probes" "$T/w2.probes"
same_h5 "$T/w1/final.h5" "$T/w2/final.h5"
same "$T/w1/retired_plate.h5" "$T/w2/retired_plate.h5"

# SIGTERM reaches every rank: checkpoint written, exit 1, and the restart finishes exactly.
sed 's/^end_time = .*/end_time = "40 us"/' "$T/s.toml" | grep -v '^stop' > "$T/long.toml"
"$BIN/sphsolve" "$T/long.toml" "$T/ps.h5" -o "$T/L1" -q --threads 2 --set run.max_steps=2500 >/dev/null
set +e
"$MPIEXEC" -np 2 -x OMP_NUM_THREADS=1 "$BIN/sphsolve" "$T/long.toml" "$T/ps.h5" -o "$T/L2" -q \
  --threads 1 --set run.max_steps=2500 >/dev/null 2>"$T/L2.err" &
pid=$!
for _ in $(seq 100); do [[ -f $T/L2/snap_000000.h5 ]] && break; sleep 0.1; done
sleep 1
kill -TERM $pid
wait $pid
rc=$?
set -e
[[ $rc -ne 0 ]] || fail "the signalled run ended with exit 0 (did it finish before the signal?)"
[[ -f $T/L2/checkpoint.h5 ]] || fail "no checkpoint after SIGTERM"
mpi 2 "$T/long.toml" -o "$T/L2" --restart --set run.max_steps=2500 >/dev/null
same_h5 "$T/L1/final.h5" "$T/L2/final.h5"

# Bad input: exit 2 with the message, nothing written.
sed 's/^end_time/end_tme/' "$T/m.toml" > "$T/bad.toml"
set +e
"$MPIEXEC" -np 2 "$BIN/sphsolve" "$T/bad.toml" "$T/pm.h5" -o "$T/bad" -q 2> "$T/bad.err"
rc=$?
set -e
[[ $rc -eq 2 ]] || fail "misspelt key on 2 ranks gave exit $rc"
grep -q "end_tme" "$T/bad.err" || fail "message does not name the key"
[[ ! -e $T/bad ]] || fail "a run directory was written for a bad scene"
# A corrupt value in the last rank's rows: its share's checksum, chained from rank 0's, fails.
off=$(h5dump -p -H -d /particles/x "$T/pm.h5" | awk '/OFFSET/ {print $2; exit}')
cnt=$(h5dump -p -H -d /particles/x "$T/pm.h5" | awk '/DATASPACE/ {gsub(/[(),]/, " "); print $4; exit}')
cp "$T/pm.h5" "$T/corrupt.h5"
python3 - "$T/corrupt.h5" $((off + 8 * (cnt - 3))) <<'PY'
import sys
with open(sys.argv[1], "r+b") as f:
    f.seek(int(sys.argv[2]))
    b = f.read(1)
    f.seek(int(sys.argv[2]))
    f.write(bytes([b[0] ^ 1]))
PY
set +e
"$MPIEXEC" -np 2 -x OMP_NUM_THREADS=1 "$BIN/sphsolve" "$T/m.toml" "$T/corrupt.h5" -o "$T/corrupt" \
  -q --threads 1 2> "$T/corrupt.err"
rc=$?
set -e
[[ $rc -eq 2 ]] || fail "a corrupt row on 2 ranks gave exit $rc"
grep -q "corrupt.h5': dataset /particles/x: checksum mismatch" "$T/corrupt.err" ||
  fail "the corrupt row was not reported: $(cat "$T/corrupt.err")"

echo "mpi ranks: all identical"
