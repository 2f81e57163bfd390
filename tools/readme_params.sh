#!/usr/bin/env bash
# Rewrites the params tables of the component READMEs from the components' registrations: every
# block that starts with "<!-- tabv params LIB --markdown" and ends with "<!-- end tabv params -->"
# gets the output of `tabv params LIB --markdown` (tests/test_readme_params.cpp checks them).
#   bash tools/readme_params.sh            (after a build; TABV=path/to/tabv to use another binary)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
TABV="${TABV:-$ROOT/build/bin/tabv}"
for readme in "$ROOT"/components/*/README.md; do
  grep -q '^<!-- tabv params ' "$readme" || continue
  awk -v tabv="$TABV" '
    /^<!-- tabv params [^ ]+ --markdown/ {
      print; cmd = tabv " params " $4 " --markdown"
      while ((cmd | getline line) > 0) print line
      if (close(cmd) != 0) { print "tabv params " $4 " failed" > "/dev/stderr"; exit 1 }
      skip = 1; next
    }
    /^<!-- end tabv params -->/ { skip = 0 }
    !skip { print }' "$readme" > "$readme.tmp"
  mv "$readme.tmp" "$readme"
done
