#!/usr/bin/env bash
# Stages by event (body.retire_when): the small impact's plate leaves the run once its hole
# diameter has settled (two samples 0.25 us apart within 1 %). The plate's main piece is written to
# RUN/retired_plate.h5 and the run goes on without it; a run stopped between two samples and
# restarted from its checkpoint retires the plate at the same step and ends in the same state
# (the last sample travels in the checkpoint); a retire_when with a body key exits 2.
# Args: $1 = bin dir, $2 = source dir.
source "$(dirname "${BASH_SOURCE[0]}")/lib/common.bash" "$@" # BIN, SRC, T, fail
state() { h5dump -d /particles/x -d /particles/vz -d /particles/e -d /particles/sxz "$1" | tail -n +2; }
count() { h5dump -H "$1" | grep -A3 'DATASET "x"' | grep -o 'DATASPACE  SIMPLE { ( [0-9]*' | awk '{print $NF}'; }
SCENE=$SRC/tests/cli/data/small-impact.toml
# (The hole settles at about 8.8 us; until the perforation call's seam fix a seam "hole" of
# 1.1-1.4 mm at the plate's centre settled at 1.8 us, before the real hole had opened.)
W=(--set 'run.end_time=10 us' --set 'body.plate.retire_when={every="0.25 us", tolerance=0.01, after="1 us"}')

"$BIN/foamgen" "$SCENE" -o "$T/p.h5" -q >/dev/null 2>&1 || fail "foamgen"
"$BIN/sphsolve" "$SCENE" "$T/p.h5" -o "$T/run" -q --threads 2 "${W[@]}" >"$T/out.txt" ||
  fail "sphsolve with retire_when"
grep -q "hole_diameter of plate = .* (settled: retiring the body)" "$T/out.txt" ||
  fail "no settled sample in the output: $(cat "$T/out.txt")"
grep -q "plate retired" "$T/out.txt" || fail "the plate was not retired: $(cat "$T/out.txt")"
[[ -f $T/run/retired_plate.h5 ]] || fail "no retired_plate.h5"
n0=$(count "$T/p.h5"); nr=$(count "$T/run/retired_plate.h5"); nf=$(count "$T/run/final.h5")
[[ -n $n0 && -n $nr && -n $nf ]] || fail "cannot read the particle counts"
[[ $((nr + nf)) -eq $n0 ]] || fail "retired $nr + left $nf particles != $n0 at the start"
# The samples before the settled one grew by more than the tolerance (no early retirement).
ts=$(grep "settled: retiring" "$T/out.txt" | grep -o 't = [0-9.]* us' | awk '{print $3}')
awk -v t="$ts" 'BEGIN { exit !(t > 1.2) }' || fail "retired at $ts us, before two samples"
echo "plate retired at $ts us ($nr particles); $nf left in the run"

# Stopped between the samples (before the settled one) and restarted: the same retirement.
tstop=$(awk -v t="$ts" 'BEGIN { printf "%.3f", t - 0.1 }')
"$BIN/sphsolve" "$SCENE" "$T/p.h5" -o "$T/part" -q --threads 2 "${W[@]}" \
  --set "run.end_time=$tstop us" >/dev/null || fail "sphsolve to $tstop us"
[[ -f $T/part/retired_plate.h5 ]] && fail "the plate was retired before $tstop us"
"$BIN/sphsolve" "$SCENE" -o "$T/part" -q --threads 2 --restart "${W[@]}" >"$T/out2.txt" ||
  fail "restart"
grep -q "t = $ts us: plate retired" "$T/out2.txt" ||
  fail "restarted run retired the plate elsewhere: $(grep retired "$T/out2.txt")"
cmp -s <(state "$T/run/retired_plate.h5") <(state "$T/part/retired_plate.h5") ||
  fail "restarted run retired a different plate"
cmp -s <(state "$T/run/final.h5") <(state "$T/part/final.h5") ||
  fail "restarted run ends in a different state"

# Bad input: exit 2 naming the key; nothing written.
"$BIN/sphsolve" "$SCENE" "$T/p.h5" -o "$T/bad" -q \
  --set 'body.plate.retire_when={body="plate"}' 2>"$T/err.txt" >/dev/null
rc=$?
[[ $rc -eq 2 ]] || fail "retire_when with a body key: exit $rc, expected 2"
grep -q "body.plate.retire_when" "$T/err.txt" || fail "message does not name the key: $(cat "$T/err.txt")"
[[ -e $T/bad ]] && fail "output written for bad input"
echo "stage when settled: ok"
