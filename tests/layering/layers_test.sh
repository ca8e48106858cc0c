#!/usr/bin/env bash
# The layers as the includes draw them (docs/architecture.md): every
# project include names its header from the source root ("models/x.hpp"),
# and points to the file's own layer or one below it:
#   tools -> drivers -> io -> sim -> planners -> models
# Prints the graph (layer -> layer: number of includes) and fails on an
# include that points up or is not root-relative. python/ (the Python
# module) is a top layer beside tools/: each may include every layer below,
# neither the other. Also: a source file over
# 500 lines states why at its top (a line "Over 500 lines: <reason>").
#   layers_test.sh SOURCE_DIR
set -euo pipefail
src=$1
cd "$src"
layer_of() {  # a path from the source root -> its layer's rank and name
  case $1 in
    models/*) echo "0 models" ;;
    planners/*) echo "1 planners" ;;
    sim/io/*) echo "3 io" ;;
    sim/drivers/*) echo "4 drivers" ;;
    sim/*) echo "2 sim" ;;
    tools/*) echo "5 tools" ;;
    python/*) echo "5 python" ;;
    *) echo "" ;;
  esac
}
fail=0
declare -A edges
for f in $(find models planners sim tools python -name '*.[ch]pp' | sort); do
  read -r rank name <<<"$(layer_of "$f")"
  while IFS= read -r inc; do
    target=$(sed 's/^#include "\(.*\)"$/\1/' <<<"$inc")
    t=$(layer_of "$target")
    if [[ -z $t || ! -e $target ]]; then
      echo "$f: #include \"$target\" is not a header of the project named from the source root"; fail=1; continue
    fi
    read -r trank tname <<<"$t"
    if (( trank > rank )); then
      echo "$f ($name) includes $target ($tname): a higher layer"; fail=1
    elif (( trank == rank )) && [[ $tname != "$name" ]]; then
      echo "$f ($name) includes $target ($tname): a layer beside it"; fail=1
    fi
    [[ $tname == "$name" ]] || edges["$name -> $tname"]=$(( ${edges["$name -> $tname"]:-0} + 1 ))
  done < <(grep -E '^#include "' "$f" || true)
  # A project header in <...> or an indented include would pass the loop above unseen.
  if grep -nE '^[[:space:]]*#[[:space:]]*include[[:space:]]*<(models|planners|sim|tools|python)/|^[[:space:]]+#[[:space:]]*include[[:space:]]*"' "$f"; then
    echo "$f: a project header included as <...> or with an indented #include"; fail=1
  fi
  lines=$(wc -l <"$f")
  if (( lines > 500 )) && ! head -n 20 "$f" | grep -q "Over 500 lines:"; then
    echo "$f: $lines lines and no 'Over 500 lines: <reason>' in its first 20 lines"; fail=1
  fi
done
# Benchmarks, tests and scripts are held to the same length rule.
for f in $(find bench tests tools python -type f \( -name '*.[ch]pp' -o -name '*.py' -o -name '*.sh' \) 2>/dev/null | sort); do
  [[ $f == tools/*.[ch]pp ]] && continue  # checked above
  lines=$(wc -l <"$f")
  if (( lines > 500 )) && ! head -n 20 "$f" | grep -q "Over 500 lines:"; then
    echo "$f: $lines lines and no 'Over 500 lines: <reason>' in its first 20 lines"; fail=1
  fi
done
echo "includes between layers (tools, python -> drivers -> io -> sim -> planners -> models):"
for e in "${!edges[@]}"; do echo "  $e: ${edges[$e]}"; done | sort
exit $fail
