#!/usr/bin/env bash
# run.stop metric "perforation": a shot ends when its answer is known. The small impact (4 mm
# sphere, 3 km/s, 1.5 mm plate) stops at the first sample where the plate is perforated, long
# before run.end_time, and sphpost makes the same call on the state it stopped at; at 100 m/s the
# plate is not perforated and the run stops once the plate is at rest at two successive samples
# (rear face below rest_speed, no debris approaching it). Bad stop keys exit 2 naming the key.
# Args: $1 = bin dir, $2 = source dir.
source "$(dirname "${BASH_SOURCE[0]}")/lib/common.bash" "$@" # BIN, SRC, T, fail
SCENE=$SRC/tests/cli/data/small-impact.toml
STOP='run.stop={metric="perforation", body="plate", every="0.25 us"}'

"$BIN/foamgen" "$SCENE" -o "$T/p.h5" -q >/dev/null 2>&1 || fail "foamgen"
"$BIN/sphsolve" "$SCENE" "$T/p.h5" -o "$T/run" -q --threads 2 --set 'run.end_time=10 us' \
  --set "$STOP" >"$T/out.txt" || fail "sphsolve with stop: $(cat "$T/out.txt")"
grep -q "plate: perforated: yes (through-hole .*(perforated: ending the run)" "$T/out.txt" ||
  fail "no perforated sample: $(cat "$T/out.txt")"
grep -q "stopped by run.stop (perforated at t = " "$T/out.txt" ||
  fail "the summary does not say why the run stopped: $(cat "$T/out.txt")"
t=$(grep -o 'stopped by run.stop (perforated at t = [0-9.]* us' "$T/out.txt" | awk '{print $(NF-1)}')
awk -v t="$t" 'BEGIN { exit !(t > 0 && t < 2) }' || fail "stopped at '$t' us, not early"
"$BIN/sphpost" metrics "$SCENE" "$T/run" -o "$T/m.json" \
  --set 'post.metric=[{kind="perforation", body="plate"}]' >/dev/null || fail "sphpost metrics"
python3 - "$T/m.json" <<'PY' || fail "metrics: $(cat "$T/m.json")"
import json, sys
m = json.load(open(sys.argv[1]))["plate"]
assert m["perforated"] is True and m["perforation"] is True, m
assert m["perforation_reason"].startswith("through-hole"), m["perforation_reason"]
assert m["hole_width_mm"] >= m["hole_min_width_mm"] > 0, m
PY
echo "perforated: stopped at $t us"

# Not perforated: 100 m/s; at rest once the rear face moves slower than 40 m/s (about its
# ringing at this coarse spacing) with no debris approaching, twice in a row.
V='body.projectile.velocity=["0 m/s", "0 m/s", "-100 m/s"]'
REST='run.stop={metric="perforation", body="plate", every="1 us", rest_speed="40 m/s"}'
"$BIN/foamgen" "$SCENE" -o "$T/p2.h5" -q --set "$V" >/dev/null 2>&1 || fail "foamgen 100 m/s"
"$BIN/sphsolve" "$SCENE" "$T/p2.h5" -o "$T/run2" -q --threads 2 --set 'run.end_time=30 us' \
  --set "$V" --set "$REST" >"$T/out2.txt" || fail "sphsolve 100 m/s: $(cat "$T/out2.txt")"
grep -q "perforated: yes" "$T/out2.txt" && fail "100 m/s perforated: $(cat "$T/out2.txt")"
grep -q "(not perforated, at rest at two successive samples: ending the run)" "$T/out2.txt" ||
  fail "no rest stop: $(cat "$T/out2.txt")"
t2=$(grep -o 'stopped by run.stop (not perforated.* at t = [0-9.]* us' "$T/out2.txt" |
  awk '{print $(NF-1)}')
awk -v t="$t2" 'BEGIN { exit !(t > 2 && t < 30) }' || fail "rest stop at '$t2' us"
# the sample before the stop was at rest too, the one before that was not moving slowly yet
n_rest=$(grep -c ": at rest" "$T/out2.txt")
[[ $n_rest -ge 2 ]] || fail "$n_rest samples at rest before the stop"
echo "not perforated: stopped at $t2 us"

# The probes' lines reach a log file as they happen (stdout is line-buffered into a pipe or a
# file, as a case's `| tee log.sphsolve`): the first sample's line (at 10 us, about a second in
# here) is in the file within 6 s while the run goes on; a block buffer would hold it until 4 kB
# of lines (20 samples, 200 us, some 20 s) had come. Then the run is killed.
"$BIN/sphsolve" "$SCENE" "$T/p2.h5" -o "$T/run3" -q --threads 1 --set 'run.end_time=1 ms' \
  --set "$V" --set 'run.stop={metric="perforation", body="plate", every="10 us", rest_speed="0.001 m/s"}' \
  >"$T/out3.txt" &
pid=$!
for _ in $(seq 1 120); do
  grep -q "plate: perforated: no" "$T/out3.txt" && break
  sleep 0.05
done
running=0
kill -0 $pid 2>/dev/null && running=1
kill -9 $pid 2>/dev/null || true
wait $pid 2>/dev/null || true
[[ $running -eq 1 ]] || fail "the run ended before it was killed: $(cat "$T/out3.txt")"
grep -q "plate: perforated: no" "$T/out3.txt" || fail "no probe line in the log of the running run"
echo "probe lines in the log of the running run: $(grep -c "perforated: no" "$T/out3.txt")"

# Bad input: exit 2 naming the key; nothing written.
"$BIN/sphsolve" "$SCENE" "$T/p.h5" -o "$T/bad" -q \
  --set 'run.stop={metric="perforation", body="plate", debris_energy_fraction=0}' \
  2>"$T/err.txt" >/dev/null
rc=$?
[[ $rc -eq 2 ]] || fail "debris_energy_fraction = 0: exit $rc, expected 2"
grep -q "run.stop.debris_energy_fraction" "$T/err.txt" || fail "message: $(cat "$T/err.txt")"
[[ -e $T/bad ]] && fail "output written for bad input"
echo "stop on perforation: ok"
