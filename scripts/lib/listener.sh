# What scripts/intelligibility.sh and scripts/words.sh share: the judge and its environment,
# the tractus binary, the work folder and the level normalisation. Sourced, not run; the caller
# sets `root` (the repository) and `die`.
#
# The judge: TRACTUS_JUDGE (default tools/asr/judge.py), a PocketSphinx 5.1.1 closed-set
# listener, run in the virtual environment TRACTUS_JUDGE_VENV (default
# ${XDG_CACHE_HOME:-~/.cache}/tractus/judge-venv), made and filled from PyPI (pocketsphinx==5.1.1
# numpy scipy) when missing. The binary: TRACTUS_BIN, else built with cargo (release) into
# CARGO_TARGET_DIR.

# listener_judge: sets `judge` and `py` (the environment's python), making the environment if
# it is missing. Needs python3 with venv, and sox.
listener_judge() {
  judge=${TRACTUS_JUDGE:-$root/tools/asr/judge.py}
  local venv=${TRACTUS_JUDGE_VENV:-${XDG_CACHE_HOME:-$HOME/.cache}/tractus/judge-venv}
  [ -f "$judge" ] || die "no judge at $judge (set TRACTUS_JUDGE to judge.py's path)"
  command -v sox >/dev/null || die "sox is missing (Debian and Ubuntu: apt-get install sox)"
  if ! "$venv/bin/python" -c 'import pocketsphinx, numpy, scipy' 2>/dev/null; then
    echo "installing the judge's environment in $venv (pocketsphinx==5.1.1 numpy scipy)"
    python3 -m venv "$venv" || die "python3 -m venv $venv failed (Debian and Ubuntu: apt-get install python3-venv)"
    "$venv/bin/pip" install -q pocketsphinx==5.1.1 numpy scipy || die "pip could not install the judge's packages into $venv"
  fi
  py="$venv/bin/python"
}

# listener_tractus: sets `tractus`, the binary to render with.
listener_tractus() {
  if [ -n "${TRACTUS_BIN:-}" ]; then
    tractus=$TRACTUS_BIN
  else
    (cd "$root" && cargo build --release -q --bin tractus)
    tractus=${CARGO_TARGET_DIR:-$root/target}/release/tractus
  fi
  [ -x "$tractus" ] || die "no tractus binary at $tractus"
}

# listener_work OUT: sets `work`, OUT when given (kept), else a temporary folder removed on exit.
listener_work() {
  if [ -n "$1" ]; then
    mkdir -p "$1"
    work=$(cd "$1" && pwd)
  else
    work=$(mktemp -d)
    trap 'rm -rf "$work"' EXIT
  fi
}

# listener_normalise SRC DST LEVEL: every WAV of SRC into DST with its peak at LEVEL dBFS
# (`sox -R`: the dither repeatable).
listener_normalise() {
  local src=$1 dst=$2 level=$3 f
  mkdir -p "$dst"
  for f in "$src"/*.wav; do
    sox -R "$f" "$dst/$(basename "$f")" norm "$level"
  done
}

# listener_wrong LOG: each file the judge got wrong in its output LOG, as stimulus→answer.
listener_wrong() {
  awk '/ ref=/ {
      for (i = 1; i <= NF; i++) { if ($i ~ /^ref=/) r = substr($i, 5); if ($i ~ /^fc=/) f = substr($i, 4) }
      if (r != f) printf "%s→%s ", r, f }' "$1"
}
