#!/usr/bin/env bash
# foamgen --stream (docs/foam-model.md, "At scale: --stream"): the particles made in slabs of
# lattice layers and written as they come. Args: $1 = bin dir, $2 = source dir.
#
# (a) Identity: the streamed file is the in-memory one (h5diff: no difference, checksums and
#     metadata included) for a quarter model (symmetry planes) of a sphere, a plate and a foam
#     whose alpha is solved, and for an hcp scene of bodies that cut each other (one a foam of
#     given alpha), a homogenised foam and a fitted spacing; slabs of one lattice row (every
#     slab boundary runs through pores several rows across) and of 7777 sites (the hcp scene).
# (b) Memory: the peak RSS of a foam plate of N and of 4N particles. A process that holds every
#     particle grows by at least the bytes of the 3N extra particles' data (G), the in-memory
#     path by several times that (the store, the lattice, its masks and the VTK buffers): the
#     test checks > G, which shows the bound below can fail. The streamed process holds one slab
#     (fixed size), the pores (about 200 bytes each, one pore per some 90 particles here: 1-2 %
#     of G; measured 0.01 G at 10 x 10 mm and 20 x 20 mm, 0.06 G at 6 x 6 mm and 12 x 12 mm) and fixed buffers: the test asserts growth < 0.3 G (room for allocator noise).
# (c) Bad input exits 2 before anything is written: no file under the output name, no
#     temporary, and an older file there stays as it was.
source "$(dirname "${BASH_SOURCE[0]}")/lib/common.bash" "$@" # BIN, SRC, T, fail
D=$SRC/tests/cli/data
FG=("$BIN/foamgen" -q --threads 2)

# (a) identity
for s in stream-quarter stream-cuts; do
  "${FG[@]}" "$D/$s.toml" -o "$T/$s/mem.h5" 2>/dev/null || fail "$s in memory"
  slabs=(1 7777)
  [ $s = stream-quarter ] && slabs=(1) # its alpha solve is the slow part: the thinnest slabs only
  for slab in "${slabs[@]}"; do
    "${FG[@]}" "$D/$s.toml" -o "$T/$s/s$slab.h5" --stream --slab-sites $slab 2>/dev/null ||
      fail "$s streamed ($slab sites a slab)"
    h5diff "$T/$s/mem.h5" "$T/$s/s$slab.h5" > "$T/diff" 2>&1 ||
      { head -20 "$T/diff"; fail "$s: streamed ($slab sites a slab) differs from in memory"; }
  done
  [ ! -e "$T/$s/s1.vtu" ] && [ ! -e "$T/$s/s1.section.png" ] || fail "$s: --stream wrote a .vtu or picture"
  grep -q '"streamed": true' "$T/$s/s1.foam.json" || fail "$s: the report does not say streamed"
  cmp -s "$T/$s/mem.scene.toml" "$T/$s/s1.scene.toml" || fail "$s: resolved scenes differ"
  # The report: the same bodies and pore statistics; the lattice's fields null.
  python3 - "$T/$s/mem.foam.json" "$T/$s/s1.foam.json" <<'PY' || fail "$s: reports differ"
import json, sys
m, s = (json.load(open(f)) for f in sys.argv[1:])
lattice = {"void_sites", "open_share", "closed_void_regions", "solid_pieces", "largest_piece_share",
           "holds_together", "wall_particles_median", "thin_wall_share"}
skip = {"time_s", "kd_tree_passes", "warnings", "lattice_statistics"}
assert [{k: v for k, v in b.items()} for b in m["bodies"]] == s["bodies"], "bodies differ"
assert m["particles"] == s["particles"]
for a, b in zip(m["foams"], s["foams"], strict=True):
    for k in a.keys() | b.keys():
        if k in skip: continue
        if k in lattice:
            assert b[k] is None, f"{k} given in the streamed report"
        else:
            assert a[k] == b[k], f"{k}: {a[k]} in memory, {b[k]} streamed"
PY
  echo "$s: $(h5dump -a /count "$T/$s/mem.h5" | awk '/\(0\)/ {print $2}') particles, streamed = in memory"
done
grep -q '"removed_by_cuts": [1-9]' "$T/stream-cuts/mem.foam.json" || fail "stream-cuts: nothing cut"
grep -q '"alpha_solved": true' "$T/stream-quarter/mem.foam.json" || fail "stream-quarter: alpha not solved"

# (b) memory
[[ -x /usr/bin/time ]] || fail "/usr/bin/time is missing (Debian package 'time', scripts/setup.sh)"
declare -A EXT=([1]='["6 mm", "6 mm", "3.5 mm"]' [4]='["12 mm", "12 mm", "3.5 mm"]')
for k in 1 4; do
  S=(--set "body.foam.shape.max=${EXT[$k]}")
  /usr/bin/time -f %M -o "$T/rss_mem_$k" "${FG[@]}" "$D/stream-memory.toml" "${S[@]}" \
    -o "$T/m$k/p.h5" 2>/dev/null || fail "memory scene $k in memory"
  /usr/bin/time -f %M -o "$T/rss_str_$k" "${FG[@]}" "$D/stream-memory.toml" "${S[@]}" \
    -o "$T/s$k/p.h5" --stream --slab-sites 50000 2>/dev/null || fail "memory scene $k streamed"
  h5diff "$T/m$k/p.h5" "$T/s$k/p.h5" >/dev/null 2>&1 || fail "memory scene $k: streamed differs"
done
python3 - "$T" <<'PY' || exit 1
import os, subprocess, sys
T = sys.argv[1]
def kib(n): return int(open(f"{T}/{n}").read().split()[-1])
def count(f):
    out = subprocess.run(["h5dump", "-a", "/count", f], capture_output=True, text=True).stdout
    return int(out.split("(0):")[1].split()[0])
n1, n4 = count(f"{T}/m1/p.h5"), count(f"{T}/m4/p.h5")
# The particle data: the file's bytes (contiguous datasets; metadata a few kB).
g = (os.path.getsize(f"{T}/m4/p.h5") - os.path.getsize(f"{T}/m1/p.h5")) / 1024
gm = kib("rss_mem_4") - kib("rss_mem_1")
gs = kib("rss_str_4") - kib("rss_str_1")
print(f"particles {n1} (N), {n4} (4N); data of the 3N more: {g:.0f} KiB")
print(f"in memory: peak {kib('rss_mem_1')} / {kib('rss_mem_4')} KiB, growth {gm} KiB = {gm / g:.2f} of the data")
print(f"streamed:  peak {kib('rss_str_1')} / {kib('rss_str_4')} KiB, growth {gs} KiB = {gs / g:.2f} of the data")
assert n4 > 3.5 * n1, "the sizes do not differ by 4"
assert gm > g, f"the in-memory path grew by only {gm} KiB, under the {g:.0f} KiB of data: the bound would not discriminate"
assert gs < 0.3 * g, f"the streamed path grew by {gs} KiB, over 0.3 of the {g:.0f} KiB of data"
PY

# (c) bad input: exit 2, nothing written, an older file untouched
expect2() {
  local name=$1; shift
  mkdir -p "$T/bad"
  echo old > "$T/bad/p.h5"
  "${FG[@]}" "$@" -o "$T/bad/p.h5" --stream 2> "$T/err"
  local rc=$?
  [ $rc = 2 ] || { cat "$T/err"; fail "$name: exit $rc, not 2"; }
  [ "$(cat "$T/bad/p.h5")" = old ] || fail "$name: the old file was replaced"
  [ "$(ls "$T/bad")" = p.h5 ] || fail "$name: files left: $(ls "$T/bad")"
}
expect2 glass "$D/stream-quarter.toml" --set discretization.lattice=glass --set run.symmetry=[]
grep -q 'stream-quarter.toml: body .projectile.: lattice = "glass".*--stream' "$T/err" ||
  { cat "$T/err"; fail "glass: not refused with the file, body and key"; }
expect2 overlap "$D/stream-cuts.toml" --set 'body.rod.cuts=[]'
grep -q "bodies 'plate' and 'rod' overlap" "$T/err" || { cat "$T/err"; fail "overlap not named"; }
expect2 empty "$D/stream-quarter.toml" --set 'run.symmetry_point=["2.5 mm", "0 mm", "0 mm"]'
grep -q "stream-quarter.toml: body 'projectile': no particles left" "$T/err" ||
  { cat "$T/err"; fail "a body without particles not named"; }
expect2 slab "$D/stream-quarter.toml" --slab-sites 0
grep -q "slab-sites" "$T/err" || { cat "$T/err"; fail "--slab-sites 0 not named"; }
echo "OK"
