# Shared by the study test scripts (sourced): check NAME COMMAND counts failures; det FILE prints
# the deterministic part of a summary.json (its timing removed), for comparing two studies.
fails=0
check() { if ! eval "$2"; then echo "FAIL: $1"; fails=$((fails + 1)); else echo "ok: $1"; fi; }
det() {
  python3 -c "import json,sys; j=json.load(open(sys.argv[1])); [a.pop('timing') for a in j['arms'].values()]; print(json.dumps(j, sort_keys=True))" "$1"
}
finish() { echo "$fails failure(s)"; [ "$fails" -eq 0 ]; }
