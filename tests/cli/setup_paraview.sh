#!/usr/bin/env bash
# scripts/setup.sh beside ParaView's Python: python3-paraview conflicts with python3-vtk9, a hard
# dependency of libvtk9-dev, so where python3-paraview is installed setup.sh installs ParaView's
# VTK (paraview-dev) instead of libvtk9-dev, says why, and is silent once all is there; where
# apt-get fails it says how to get both. dpkg-query, apt-get and id are stand-ins on PATH here:
# nothing is installed. Args: $1 = bin dir, $2 = source dir.
source "$(dirname "${BASH_SOURCE[0]}")/lib/common.bash" "$@" # BIN, SRC, T, fail
mkdir -p "$T/shim"
# dpkg-query -W -f=... PKG: "installed" for the packages listed in $T/installed.
cat > "$T/shim/dpkg-query" <<'SH'
#!/usr/bin/env bash
p=${!#}
grep -qx -- "$p" "$SHIM_DIR/installed" && printf 'install ok installed' && exit 0
exit 1
SH
cat > "$T/shim/apt-get" <<'SH'
#!/usr/bin/env bash
echo "$*" >> "$SHIM_DIR/apt.log"
[[ $1 == install && -f $SHIM_DIR/apt-fails ]] && exit 100
exit 0
SH
printf '#!/usr/bin/env bash\necho 0\n' > "$T/shim/id"
chmod +x "$T/shim"/*
export SHIM_DIR=$T PATH=$T/shim:$PATH
base=(cmake g++ make pkg-config libcgal-dev libgmp-dev libmpfr-dev libboost-dev libhdf5-dev libhdf5-openmpi-dev
      hdf5-tools libeigen3-dev libcli11-dev libtomlplusplus-dev libgtest-dev libbenchmark-dev time
      libopenmpi-dev openmpi-bin)

# 1. ParaView's Python installed, no VTK headers yet: paraview-dev, not libvtk9-dev.
printf '%s\n' "${base[@]}" python3-paraview paraview > "$T/installed"
rm -f "$T/apt.log"
bash "$SRC/scripts/setup.sh" > "$T/out" 2>&1 || fail "setup.sh with python3-paraview: $(cat "$T/out")"
grep -q "install .*paraview-dev" "$T/apt.log" || fail "paraview-dev not installed: $(cat "$T/apt.log")"
grep -q "libvtk9-dev" "$T/apt.log" && fail "setup.sh tried libvtk9-dev beside python3-paraview"
grep -q "conflicts with python3-vtk9" "$T/out" || fail "setup.sh does not say why: $(cat "$T/out")"
echo "with python3-paraview: $(cat "$T/out")"

# 2. Everything there (with paraview-dev): silent, nothing installed.
echo paraview-dev >> "$T/installed"
rm -f "$T/apt.log"
bash "$SRC/scripts/setup.sh" > "$T/out" 2>&1 || fail "setup.sh with all present: $(cat "$T/out")"
[[ -s $T/out ]] && fail "setup.sh is not silent when all is present: $(cat "$T/out")"
[[ -e $T/apt.log ]] && fail "setup.sh ran apt-get with all present: $(cat "$T/apt.log")"

# 3. Without ParaView: libvtk9-dev as before.
printf '%s\n' "${base[@]}" > "$T/installed"
rm -f "$T/apt.log"
bash "$SRC/scripts/setup.sh" > "$T/out" 2>&1 || fail "setup.sh without ParaView: $(cat "$T/out")"
grep -q "install .*libvtk9-dev" "$T/apt.log" || fail "libvtk9-dev not installed: $(cat "$T/apt.log")"

# 4. apt-get fails (say, on the conflict): exit 1 with what to do.
touch "$T/apt-fails"
set +e
bash "$SRC/scripts/setup.sh" > "$T/out" 2>&1
rc=$?
set -e
[[ $rc -ne 0 ]] || fail "setup.sh succeeded although apt-get failed"
grep -q "apt-get install python3-paraview paraview-dev" "$T/out" ||
  fail "no advice on the ParaView conflict: $(cat "$T/out")"
echo "setup_paraview: ok"
