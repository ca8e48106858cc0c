#!/usr/bin/env bash
# The build enforces the layers (CMakeLists.txt, uavsec_layer_root): a
# source compiled with a layer's include directories finds its own and
# lower layers' headers (ALLOWED, the control) and not a higher layer's
# (FORBIDDEN): the compiler must stop at that include, header not found.
#   reversed_include_test.sh COMPILER ALLOWED FORBIDDEN -I... [-I...]
set -euo pipefail
cxx=$1 allowed=$2 forbidden=$3
shift 3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf '#include "%s"\n' "$allowed" >"$work/allowed.cpp"
printf '#include "%s"\n' "$forbidden" >"$work/forbidden.cpp"
"$cxx" -std=c++20 -fsyntax-only "$@" "$work/allowed.cpp" ||
  { echo "control: #include \"$allowed\" does not compile with these flags"; exit 1; }
if out=$("$cxx" -std=c++20 -fsyntax-only "$@" "$work/forbidden.cpp" 2>&1); then
  echo "#include \"$forbidden\" compiled: the layer can see a higher layer's headers"; exit 1
fi
# GCC: "x.hpp: No such file or directory"; Clang: "'x.hpp' file not found".
grep -qE "$forbidden: No such file or directory|'$forbidden' file not found" <<<"$out" ||
  { echo "#include \"$forbidden\" failed, but not as a missing header:"; echo "$out"; exit 1; }
echo "ok: \"$allowed\" found, \"$forbidden\" not found"
