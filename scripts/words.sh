#!/usr/bin/env bash
# The machine listener on English words said from text: renders each word of a fixed list with
# `tractus say --text WORD` and with espeak-ng (en-us), normalises both to one peak level, and
# asks the judge which word of the list each file sounds like (forced choice among the list,
# the judge's --cands with the words themselves, looked up in its own CMU dictionary).
#
#   scripts/words.sh [--level DBFS] [--out DIR]
#
# The words (50) use only the phonemes the front end has today (vowels æ ɑ ʌ ə ɔ ɛ i u ʊ,
# consonants p b m f v t d n s z ʃ l k g ŋ h). The judge and its environment are those of
# scripts/intelligibility.sh: TRACTUS_JUDGE (default ../shared/tools/asr/judge.py beside the
# repository), TRACTUS_JUDGE_VENV (default ${XDG_CACHE_HOME:-~/.cache}/tractus/judge-venv, which
# intelligibility.sh creates). The tractus binary: TRACTUS_BIN, else built with cargo.
# Needs espeak-ng and sox.
#
# Options:
#   --level DBFS  the peak level both voices are normalised to (default -12)
#   --out DIR     keep the WAVs and the judge's output in DIR (default: a temporary folder)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

die() {
  echo "words.sh: $*" >&2
  exit 2
}

level=-12
out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --level)
      [ $# -ge 2 ] || die "--level needs a peak level in dBFS"
      [[ "$2" =~ ^-[0-9]+$ ]] || die "--level $2: give a negative whole number of dBFS"
      level=$2
      shift 2
      ;;
    --out)
      [ $# -ge 2 ] || die "--out needs a folder"
      out=$2
      shift 2
      ;;
    *) die "unknown argument $1 (see the comment at the top of scripts/words.sh)" ;;
  esac
done

words=(mask bad cat sad man map pan fan van gas bus sun fun cup mud dog song cut nut pad
  tab back bag laugh half shop shut push book good food moon soon spoon boot shoe pool
  knock lock sock dust love above fuss buzz cough golf lamb snack stop)
[ ${#words[@]} -eq 50 ] || die "the list has ${#words[@]} words, not 50"

judge=${TRACTUS_JUDGE:-$root/../shared/tools/asr/judge.py}
venv=${TRACTUS_JUDGE_VENV:-${XDG_CACHE_HOME:-$HOME/.cache}/tractus/judge-venv}
[ -f "$judge" ] || die "no judge at $judge (set TRACTUS_JUDGE to judge.py's path)"
[ -x "$venv/bin/python" ] || die "no judge environment at $venv (scripts/intelligibility.sh makes it)"
command -v espeak-ng >/dev/null || die "espeak-ng is not installed"
command -v sox >/dev/null || die "sox is not installed"

if [ -n "${TRACTUS_BIN:-}" ]; then
  tractus=$TRACTUS_BIN
else
  (cd "$root" && cargo build --release -q --bin tractus)
  tractus=${CARGO_TARGET_DIR:-$root/target}/release/tractus
fi
[ -x "$tractus" ] || die "no tractus binary at $tractus"

if [ -n "$out" ]; then
  mkdir -p "$out"
  work=$(cd "$out" && pwd)
else
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
fi
mkdir -p "$work/raw/tractus" "$work/raw/espeak" "$work/tractus" "$work/espeak"

for w in "${words[@]}"; do
  "$tractus" say --text "$w" -o "$work/raw/tractus/$w.wav" >/dev/null 2>"$work/raw/$w.log" ||
    die "tractus say --text '$w' failed: $(cat "$work/raw/$w.log")"
  espeak-ng -v en-us -w "$work/raw/espeak/$w.wav" "$w"
  for voice in tractus espeak; do
    sox -R "$work/raw/$voice/$w.wav" "$work/$voice/$w.wav" norm "$level"
  done
done

cands=$(IFS='|'; printf '%s' "${words[*]}")
echo "machine listener: $judge; ${#words[@]} words at $level dBFS, forced choice among them"
for voice in tractus espeak; do
  log="$work/judge-$voice.txt"
  "$venv/bin/python" "$judge" --cands "$cands" "$work/$voice" >"$log" 2>"$log.err" ||
    die "the judge failed on $voice: $(tail -3 "$log.err")"
  fc=$(sed -n 's/^forced-choice accuracy: \([0-9]*\/[0-9]*\).*/\1/p' "$log")
  [ -n "$fc" ] || die "no accuracy in the judge's output for $voice (see $log)"
  wrong=$(awk '/ ref=/ {
      for (i = 1; i <= NF; i++) { if ($i ~ /^ref=/) r = substr($i, 5); if ($i ~ /^fc=/) f = substr($i, 4) }
      if (r != f) printf "%s→%s ", r, f }' "$log")
  printf '  %-8s %6s   %s\n' "$voice" "$fc" "${wrong:-}"
done
[ -n "$out" ] && echo "WAVs and the judge's output: $work"
exit 0
