#!/usr/bin/env bash
# English words through the machine listener: every word of a list said by
# `tractus say --text WORD` (and, with --reference, by espeak-ng's American voice), normalised
# to peak levels (three by default) and judged by forced choice among the whole list.
#
#   scripts/words.sh [--list FILE] [--levels "DB ..."] [--rate HZ] [--out DIR] [--reference] [--verbose]
#
# The list: scripts/data/words.txt by default (one word per line, '#' comments), every word in
# the CMU Pronouncing Dictionary (the judge's and the synthesizer's). Levels: peaks of -1, -12
# and -25 dBFS (`sox -R IN OUT norm LEVEL`), as in scripts/intelligibility.sh, whose judge,
# virtual environment and binary settings (scripts/lib/listener.sh) this script shares (TRACTUS_JUDGE,
# TRACTUS_JUDGE_VENV, TRACTUS_BIN, CARGO_TARGET_DIR). A score is the judge's forced-choice
# accuracy: the share of words heard as themselves among all the words of the list.
#
# Options:
#   --list FILE   the words (default scripts/data/words.txt)
#   --levels "…"  the peak levels, dBFS (default "-1 -12 -25"); the judge takes some 2–5 s
#                 per file against 60 candidates, so one level is a quicker look
#   --rate HZ     render at HZ (say's --rate; default say's own, 44 100 Hz)
#   --out DIR     keep the WAVs and the judge's output in DIR (default: a temporary folder)
#   --reference   also judge espeak-ng (`espeak-ng -v en-us`) on the same list and levels
#   --verbose     print the judge's whole output (per file, confusions)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source=scripts/lib/listener.sh
. "$root/scripts/lib/listener.sh"

die() {
  echo "words.sh: $*" >&2
  exit 2
}

list=$root/scripts/data/words.txt
levels=(-1 -12 -25)
rate=""
out=""
reference=0
verbose=0
while [ $# -gt 0 ]; do
  case "$1" in
    --list)
      [ $# -ge 2 ] || die "--list needs a file of words"
      list=$2
      shift 2
      ;;
    --levels)
      [ $# -ge 2 ] || die "--levels needs peak levels in dBFS, e.g. \"-12\" or \"-1 -12 -25\""
      read -r -a levels <<<"$2"
      for l in "${levels[@]}"; do
        [[ "$l" =~ ^-[0-9]+(\.[0-9]+)?$ ]] || die "--levels: '$l' is not a negative level in dBFS"
      done
      [ ${#levels[@]} -ge 1 ] || die "--levels needs at least one level"
      shift 2
      ;;
    --rate)
      [ $# -ge 2 ] || die "--rate needs a sample rate in Hz"
      rate=$2
      shift 2
      ;;
    --out)
      [ $# -ge 2 ] || die "--out needs a folder"
      out=$2
      shift 2
      ;;
    --reference)
      reference=1
      shift
      ;;
    --verbose)
      verbose=1
      shift
      ;;
    -h | --help)
      sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'
      exit 0
      ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done

[ -f "$list" ] || die "no word list at $list"
mapfile -t words < <(sed 's/#.*//; s/^[[:space:]]*//; s/[[:space:]]*$//' "$list" | grep -v '^$')
[ ${#words[@]} -ge 2 ] || die "$list has fewer than two words"
for w in "${words[@]}"; do
  [[ "$w" =~ ^[a-z\']+$ ]] || die "$list: '$w' is not one lower-case word"
done
dupes=$(printf '%s\n' "${words[@]}" | sort | uniq -d)
[ -z "$dupes" ] || die "$list names these words twice: $dupes"

listener_judge
listener_tractus
if [ $reference = 1 ]; then
  command -v espeak-ng >/dev/null || die "espeak-ng is missing (Debian and Ubuntu: apt-get install espeak-ng)"
fi
listener_work "$out"

mkdir -p "$work/render/tractus"
for w in "${words[@]}"; do
  "$tractus" say --text "$w" -o "$work/render/tractus/$w.wav" ${rate:+--rate "$rate"} \
    >/dev/null 2>"$work/render/tractus/$w.log" ||
    die "tractus say --text '$w' failed: $(cat "$work/render/tractus/$w.log")"
done
voices=(tractus)
if [ $reference = 1 ]; then
  mkdir -p "$work/render/espeak-ng"
  for w in "${words[@]}"; do
    espeak-ng -v en-us -w "$work/render/espeak-ng/$w.wav" "$w"
  done
  voices+=(espeak-ng)
fi

cands=$(IFS='|'; printf '%s' "${words[*]}")
echo "machine listener: $judge"
echo "words: $list (${#words[@]})"
echo "tractus: $("$tractus" --version 2>/dev/null || echo "$tractus")${rate:+ at $rate Hz}"
for level in "${levels[@]}"; do
  echo "peak $level dBFS"
  for voice in "${voices[@]}"; do
    dir="$work/$level/$voice"
    listener_normalise "$work/render/$voice" "$dir" "$level"
    log="$work/judge-$voice$level.txt"
    "$py" "$judge" --cands "$cands" "$dir" >"$log" 2>"$log.err" ||
      die "the judge failed on $voice at $level dBFS: $(tail -3 "$log.err")"
    fc=$(sed -n 's/^forced-choice accuracy: \([0-9]*\/[0-9]*\).*/\1/p' "$log")
    [ -n "$fc" ] || die "no accuracy in the judge's output for $voice (see $log)"
    wrong=$(listener_wrong "$log")
    printf '  %-10s %7s   %s\n' "$voice" "$fc" "${wrong:-}"
    [ $verbose = 1 ] && sed 's/^/    /' "$log"
  done
done
[ -n "$out" ] && echo "WAVs and the judge's output: $work"
exit 0
