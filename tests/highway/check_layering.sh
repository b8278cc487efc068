#!/usr/bin/env bash
# The include arrows of docs/architecture.md: the core never includes the highway application,
# and each part of the application (traffic -> prediction -> planning -> episode -> output)
# includes only itself and the parts before it.
#
# Usage: bash check_layering.sh SOURCE_DIR
set -uo pipefail
root=${1:?usage: bash check_layering.sh SOURCE_DIR}
cd "$root" || exit 2
parts=(traffic prediction planning episode output)
rank() { local i; for i in "${!parts[@]}"; do [[ ${parts[$i]} == "$1" ]] && { echo "$i"; return; }; done; echo -1; }

failures=0
checked=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# The core: no highway include, in headers or sources.
while IFS= read -r file; do
  checked=$((checked + 1))
  if grep -nE '#include [<"](lpvbox/highway/|highway/|\.\./highway/)' "$file"; then
    fail "$file (core) includes the highway application"
  fi
done < <(find include/lpvbox src -name '*.[ch]pp' -not -path 'include/lpvbox/highway/*' \
           -not -path 'src/highway/*')

# The application: every part's files, by the part each include names.
for part in "${parts[@]}"; do
  own=$(rank "$part")
  for dir in "include/lpvbox/highway/$part" "src/highway/$part"; do
    [[ -d $dir ]] || { fail "missing folder $dir"; continue; }
    while IFS= read -r file; do
      checked=$((checked + 1))
      # <lpvbox/highway/PART/...> and "../PART/..." includes.
      while IFS= read -r used; do
        [[ -z $used ]] && continue
        r=$(rank "$used")
        if [[ $r -lt 0 ]]; then
          fail "$file includes an unknown part '$used'"
        elif [[ $r -gt $own ]]; then
          fail "$file ($part) includes $used, a part above it"
        fi
      done < <(sed -nE 's@^#include [<"](lpvbox/highway/|\.\./)([a-z_]+)/.*@\2@p' "$file" |
                 grep -vxE '\.\.|model|io|integrator|predictor|transform|interval|two_state|numerics' || true)
      # A header of the application directly in include/lpvbox/highway/ or src/highway/ has no part.
    done < <(find "$dir" -name '*.[ch]pp')
  done
done
for loose in include/lpvbox/highway/*.hpp src/highway/*.[ch]pp; do
  [[ -e $loose ]] && fail "$loose is in no part"
done

if [[ $failures -eq 0 ]]; then
  echo "layering: $checked files, every include points downwards"
  echo "1 passed, 0 failed"
  exit 0
fi
echo "0 passed, 1 failed"
exit 1
