#!/usr/bin/env bash
# praat-formants.sh [-c CEILING_HZ] [-b MAX_BANDWIDTH_HZ] WAV [START_S END_S]
#
# F1-F3 and F0 of a stretch of a WAV file measured by Praat (scripts/praat/formants.praat: Burg
# formants, autocorrelation pitch). Prints "F1=<Hz> F2=<Hz> F3=<Hz> F0=<Hz> start=<s> end=<s>"
# ("nan" where undefined). Without START_S END_S: the middle half of the voiced span.
#   -c  formant ceiling, Hz (default 5000: an adult male voice; 5500 for a female one)
#   -b  pass over formant candidates wider than this, Hz, before numbering (default 600; 0: off)
# Needs `praat` on PATH (Debian and Ubuntu: apt-get install praat).
set -euo pipefail
usage() { echo "usage: $0 [-c CEILING_HZ] [-b MAX_BANDWIDTH_HZ] WAV [START_S END_S]" >&2; exit 2; }
ceiling=5000
bandwidth=600
while getopts "c:b:" option; do
  case "$option" in
    c) ceiling="$OPTARG" ;;
    b) bandwidth="$OPTARG" ;;
    *) usage ;;
  esac
done
shift $((OPTIND - 1))
[ $# -eq 1 ] || [ $# -eq 3 ] || usage
[ -f "$1" ] || { echo "$0: no such file: $1" >&2; exit 2; }
wav="$(realpath "$1")"
start="${2:-0}"
end="${3:-0}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
exec praat --no-pref-files --run "$here/praat/formants.praat" "$wav" "$start" "$end" "$ceiling" "$bandwidth"
