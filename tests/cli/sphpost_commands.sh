#!/usr/bin/env bash
# End-to-end test of sphpost on a synthetic run directory (made by test_analysis):
# metrics JSON + table + resolved scene, VTK series, pictures, and the exit codes of bad input.
# Args: $1 = bin dir, $2 = source dir.
set -uo pipefail
BIN=${1:?bin dir}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
expect_rc() { # expected-rc description command...
  local want=$1 what=$2; shift 2
  "$@" >"$tmp/out.txt" 2>"$tmp/err.txt"
  local rc=$?
  [[ $rc -eq $want ]] || { cat "$tmp/out.txt" "$tmp/err.txt" >&2; fail "$what: exit $rc, expected $want"; }
}

[[ -x $BIN/sphpost ]] || fail "no $BIN/sphpost"
[[ -x $BIN/test_analysis ]] || fail "no $BIN/test_analysis (it writes the synthetic run)"
SPH_SYNTH_RUN="$tmp/run" "$BIN/test_analysis" --gtest_filter=Synthetic.WriteRunForCli >/dev/null ||
  fail "could not write the synthetic run"
[[ -f $tmp/run/final.h5 && -f $tmp/run/scene.toml ]] || fail "synthetic run incomplete"

expect_rc 0 "--help" "$BIN/sphpost" --help
grep -q "metrics" "$tmp/out.txt" || fail "--help does not list the metrics command"
expect_rc 0 "--version" "$BIN/sphpost" --version
grep -q "sphpost" "$tmp/out.txt" || fail "--version does not name the tool"
expect_rc 2 "no subcommand" "$BIN/sphpost"

# metrics
expect_rc 0 "metrics" "$BIN/sphpost" metrics "$tmp/run/scene.toml" "$tmp/run" -o "$tmp/out/metrics.json"
grep -q "hole diameter" "$tmp/out.txt" || fail "no table on the terminal"
grep -q '"bumper1"' "$tmp/out/metrics.json" || fail "metrics.json has no bumper1"
grep -Eq '"hole_diameter_mm": (9\.[5-9]|10\.[0-4])' "$tmp/out/metrics.json" || fail "hole diameter not ~10 mm"
grep -q '"experiment_hole_diameter_mm": 11.3' "$tmp/out/metrics.json" || fail "no experiment value"
grep -q '"relative_error"' "$tmp/out/metrics.json" || fail "no relative error"
grep -q '"perforated": true' "$tmp/out/metrics.json" || fail "not perforated"
grep -q '"debris_cloud"' "$tmp/out/metrics.json" || fail "no debris_cloud section"
grep -q '"balance"' "$tmp/out/metrics.json" || fail "no balance section"
[[ -s $tmp/out/metrics.scene.toml ]] || fail "no resolved scene beside metrics.json"
ls "$tmp/out" | grep -q tmp && fail "temporary files left behind"
expect_rc 0 "metrics --set" "$BIN/sphpost" metrics "$tmp/run/scene.toml" "$tmp/run" -o "$tmp/out/m2.json" \
  --set 'run.end_time="5 us"'
[[ -s $tmp/out/m2.scene.toml ]] || fail "no resolved scene for --set run"

# bad input: exit 2 with a message naming the thing at fault
expect_rc 2 "missing run dir" "$BIN/sphpost" metrics "$tmp/run/scene.toml" "$tmp/nope" -o "$tmp/x.json"
grep -q "sphpost" "$tmp/err.txt" && grep -q "nope" "$tmp/err.txt" || fail "message does not name the run dir"
expect_rc 2 "missing scene" "$BIN/sphpost" metrics "$tmp/none.toml" "$tmp/run" -o "$tmp/x.json"
expect_rc 2 "bad --set key" "$BIN/sphpost" metrics "$tmp/run/scene.toml" "$tmp/run" -o "$tmp/x.json" --set nokey.at_all=1
mkdir -p "$tmp/empty"
expect_rc 2 "empty run dir" "$BIN/sphpost" vtk "$tmp/empty" -o "$tmp/v"
[[ -e $tmp/x.json ]] && fail "an output was written despite the error"

# vtk
expect_rc 0 "vtk" "$BIN/sphpost" vtk "$tmp/run" -o "$tmp/vtk"
[[ -s $tmp/vtk/series.pvd && -s $tmp/vtk/snap_000000.vtu && -s $tmp/vtk/snap_000001.vtu ]] || fail "vtk files missing"
grep -q 'snap_000001.vtu' "$tmp/vtk/series.pvd" || fail "series.pvd does not list the snapshots"

# pictures
expect_rc 0 "picture" "$BIN/sphpost" picture "$tmp/run" -o "$tmp/pic" --field p --width 600
for f in section_final_p.png section_final_body.png hole_bumper1.png hole_bumper1_rear.png energy.png momentum.png; do
  [[ -s $tmp/pic/$f ]] || fail "picture $f missing"
  head -c 8 "$tmp/pic/$f" | grep -q PNG || fail "$f is not a PNG"
done
expect_rc 2 "unknown field" "$BIN/sphpost" picture "$tmp/run" -o "$tmp/pic" --field nonsense
grep -q nonsense "$tmp/err.txt" || fail "message does not name the field"
expect_rc 2 "unknown body" "$BIN/sphpost" picture "$tmp/run" -o "$tmp/pic" --body backwall
grep -q backwall "$tmp/err.txt" || fail "message does not name the body"
echo "sphpost commands: ok"
