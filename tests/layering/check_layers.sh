#!/usr/bin/env bash
# The layers' lines, checked on the source tree (docs/api.md):
#   1. only io knows a file format: no JSON library in the model, control, sim, parallel,
#      optim or tuning layers, headers or sources;
#   2. the optimizer speaks no command line: no flag, config key or output file named in a
#      string of src/optim;
#   3. the command line includes only installed headers and its own (src/cli/), never a
#      layer's private header.
# Prints each breach and exits 1 when there is one. Usage: check_layers.sh SOURCE_DIR
set -u
cd "${1:-$(dirname "$0")/../..}" || exit 2
status=0
breach() { echo "layering: $*"; status=1; }

for layer in model control sim parallel optim tuning; do
  for file in $(grep -rl 'nlohmann' "include/tstune/$layer" "src/$layer" 2>/dev/null); do
    breach "$file names nlohmann (JSON belongs to io: tstune/io/serialization.h)"
  done
done

# String literals only: comments may cite a config file as the source of a number.
while IFS= read -r hit; do
  breach "src/optim speaks the command line's language: $hit"
done < <(grep -onE '"([^"\\]|\\.)*"' src/optim/*.cc src/optim/*.h | grep -E -- '"[^"]*(--[a-z]|\.jsonl?\b|tuning\.|config\.json)')

while IFS= read -r hit; do
  breach "src/cli includes a layer's private header: $hit"
done < <(grep -n '#include "\(io\|sim\|model\|control\|optim\|tuning\|parallel\)/' src/cli/*.cc src/cli/*.h)

[ "$status" -eq 0 ] && echo "layering: all three rules hold"
exit "$status"
