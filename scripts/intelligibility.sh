#!/usr/bin/env bash
# The machine listener on Tractus: renders the closed sets with `tractus say`, normalises each
# set to three peak levels and asks the judge which candidate each file sounds like.
#
#   scripts/intelligibility.sh [--min-vcv N] [--rate HZ] [--out DIR] [--reference] [--verbose]
#
# Sets: the eleven [aCa] (aka aga ata ada apa aba ama ana asa aʃa afa; aʃa is written
# asha.wav), the five vowels (a i u e o), and the same eleven consonants between [i i] and
# [u u]. Levels: peaks of -1, -12 and -25 dBFS (`sox -R IN OUT norm LEVEL`; -R keeps the
# dither repeatable): the listener is level-sensitive for synthetic speech, so every set is
# scored at all three. Scores are the judge's forced-choice accuracy (the best of the closed
# set, whatever its confidence); its count with "no consonant heard" answers taken as wrong is
# printed beside it. The [iCi] and [uCu] sets go through the judge's --cands with CMU phones,
# whose only null competitor is silence (the built-in vcv set also has a bare vowel).
#
# The judge: TRACTUS_JUDGE (default tools/asr/judge.py), a
# PocketSphinx 5.1.1 closed-set listener; it runs in the virtual environment TRACTUS_JUDGE_VENV
# (default ${XDG_CACHE_HOME:-~/.cache}/tractus/judge-venv), created and filled from PyPI
# (pocketsphinx==5.1.1 numpy scipy) when missing. Needs python3 with venv, and sox.
# The tractus binary: TRACTUS_BIN, else built with cargo (release) into CARGO_TARGET_DIR.
#
# Options:
#   --min-vcv N   exit 1 when the [aCa] set scores below N of 11 at any level (default: report)
#   --rate HZ     render at HZ (say's --rate; default say's own, 44 100 Hz)
#   --out DIR     keep the WAVs and the judge's full output in DIR (default: a temporary folder)
#   --reference   also score the reference voices (the judge's gen_stimuli.sh: espeak-ng and
#                 flite, needs espeak-ng, flite and sox) at the same levels
#   --verbose     print the judge's whole output (per file, confusion tables)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source=scripts/lib/listener.sh
. "$root/scripts/lib/listener.sh"

die() {
  echo "intelligibility.sh: $*" >&2
  exit 2
}

min_vcv=""
rate=""
out=""
reference=0
verbose=0
while [ $# -gt 0 ]; do
  case "$1" in
    --min-vcv)
      [ $# -ge 2 ] || die "--min-vcv needs a number of files (0 to 11)"
      [[ "$2" =~ ^([0-9]|1[01])$ ]] || die "--min-vcv $2: give a whole number from 0 to 11"
      min_vcv=$2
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

listener_judge
listener_tractus
listener_work "$out"

consonants=(k g t d p b m n s ʃ f)
levels=(-1 -12 -25)
# CMU phones of each consonant, for the [iCi] and [uCu] candidates.
declare -A cmu=([k]=K [g]=G [t]=T [d]=D [p]=P [b]=B [m]=M [n]=N [s]=S [ʃ]=SH [f]=F)
label() { local c=$1; [ "$c" = ʃ ] && c=sh; printf '%s' "$c"; }

# render SET TEXT FILE: one utterance of a set, rendered at the chosen rate.
render() {
  local dir="$work/render/$1"
  mkdir -p "$dir"
  "$tractus" say "$2" -o "$dir/$3.wav" ${rate:+--rate "$rate"} >/dev/null 2>"$dir/$3.log" ||
    die "tractus say '$2' failed: $(cat "$dir/$3.log")"
}

for c in "${consonants[@]}"; do
  l=$(label "$c")
  render vcv "a${c}a" "a${l}a"
  render ici "i${c}i" "i${l}i"
  render ucu "u${c}u" "u${l}u"
done
for v in a i u e o; do
  render vowels "$v" "$v"
done

cands() {
  local v=$1 vp=$2 list="" c
  for c in "${consonants[@]}"; do
    list+="${list:+,}$v$(label "$c")$v=$vp ${cmu[$c]} $vp"
  done
  printf '%s' "$list"
}

# judge_set NAME ARGS...: runs the judge with ARGS (a set and folders), prints one summary
# line and keeps the forced-choice count in score[NAME].
declare -A score
judge_set() {
  local name=$1
  shift
  local file=${name//[\[\]]/}
  local log="$work/judge-${file// /_}.txt"
  "$py" "$judge" "$@" >"$log" 2>"$log.err" || die "the judge failed on $name: $(tail -3 "$log.err")"
  local fc none wrong
  fc=$(sed -n 's/^forced-choice accuracy: \([0-9]*\/[0-9]*\).*/\1/p' "$log")
  none=$(sed -n 's/^accuracy with NONE responses counted wrong: \([0-9]*\/[0-9]*\).*/\1/p' "$log")
  [ -n "$fc" ] || die "no accuracy in the judge's output for $name (see $log)"
  wrong=$(listener_wrong "$log")
  printf '  %-22s %6s   (with NONE wrong %s)   %s\n' "$name" "$fc" "$none" "${wrong:-}"
  [ $verbose = 1 ] && sed 's/^/    /' "$log"
  score[$name]=${fc%%/*}
}

echo "machine listener: $judge"
echo "tractus: $("$tractus" --version 2>/dev/null || echo "$tractus")${rate:+ at $rate Hz}"
status=0
for level in "${levels[@]}"; do
  echo "peak $level dBFS"
  for set in vcv vowels ici ucu; do
    listener_normalise "$work/render/$set" "$work/$level/$set" "$level"
  done
  judge_set "[aCa] $level dBFS" --set vcv "$work/$level/vcv"
  judge_set "vowels $level dBFS" --set vowels "$work/$level/vowels"
  judge_set "[iCi] $level dBFS" --cands "$(cands i IY)" "$work/$level/ici"
  judge_set "[uCu] $level dBFS" --cands "$(cands u UW)" "$work/$level/ucu"
  if [ -n "$min_vcv" ] && [ "${score["[aCa] $level dBFS"]}" -lt "$min_vcv" ]; then
    echo "  [aCa] at $level dBFS: ${score["[aCa] $level dBFS"]} of 11, below the required $min_vcv"
    status=1
  fi
done

if [ $reference = 1 ]; then
  gen="$(dirname "$judge")/gen_stimuli.sh"
  [ -f "$gen" ] || die "no gen_stimuli.sh beside the judge ($gen)"
  for tool in espeak-ng flite; do
    command -v $tool >/dev/null || die "$tool is missing (Debian and Ubuntu: apt-get install espeak-ng flite)"
  done
  bash "$gen" "$work/reference" >/dev/null
  echo "reference voices (the judge's gen_stimuli.sh)"
  for level in "${levels[@]}"; do
    for set in vcv vowels; do
      for voice in "$work/reference/$set"/*/; do
        voice=$(basename "$voice")
        listener_normalise "$work/reference/$set/$voice" "$work/reference-$level/$set/$voice" "$level"
      done
    done
    for family in espeak flite; do
      for set in vcv vowels; do
        judge_set "$family $set $level dBFS" --set $set "$work/reference-$level/$set/${family}_"*
      done
    done
  done
fi

[ -n "$out" ] && echo "WAVs and the judge's output: $work"
if [ -n "$min_vcv" ]; then
  if [ $status = 0 ]; then
    echo "[aCa] at least $min_vcv of 11 at every level"
  else
    echo "[aCa] below $min_vcv of 11 at some level"
  fi
fi
exit $status
