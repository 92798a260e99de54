#!/usr/bin/env bash
# Checks that every CGAL header arbiter includes, directly or through other CGAL headers, is
# under CGAL's LGPL licence (or the more permissive Boost licence), never GPL: CGAL's Boolean
# operations, straight skeletons and many other packages are GPL-3.0-or-later, and must not end
# up in arbiter. Usage: check_cgal_licences.sh <source dir> <C++ compiler>
set -euo pipefail
src=${1:?source dir}
cxx=${2:-c++}
cd "$src"

mapfile -t users < <(grep -rlE '#include[[:space:]]*[<"]CGAL/' --include='*.cpp' --include='*.hpp' \
  --include='*.h' --exclude-dir='build*' --exclude-dir='.git' . | sort)
if [[ ${#users[@]} -eq 0 ]]; then
  echo "no source includes CGAL"
  exit 0
fi
includes=()
for dir in */include; do includes+=("-I$dir"); done

status=0
declare -A seen=()
for file in "${users[@]}"; do
  # The preprocessor's dependency list gives the transitive closure of included headers.
  deps=$("$cxx" -std=c++20 -M -DCGAL_USE_GMPXX=1 "${includes[@]}" "$file" | tr ' \\' '\n\n' \
    | grep -E '/CGAL/' | sort -u)
  count=0
  fresh=()
  for header in $deps; do
    [[ -n ${seen[$header]:-} ]] && continue
    seen[$header]=1
    fresh+=("$header")
    count=$((count + 1))
  done
  [[ $count -eq 0 ]] && continue
  # One grep for all headers: "path:SPDX-License-Identifier: ..." for those that have one.
  declare -A licence=()
  while IFS= read -r line; do
    licence[${line%%:SPDX-License-Identifier:*}]=${line#*SPDX-License-Identifier: }
  done < <(grep -m1 -H -o 'SPDX-License-Identifier:.*' "${fresh[@]}" || true)
  for header in "${fresh[@]}"; do
    id=${licence[$header]:-}
    if [[ -z $id ]]; then
      echo "FAIL $file: $header has no SPDX-License-Identifier"
      status=1
    elif [[ ! $id =~ LGPL-3\.0 && ! $id =~ BSL-1\.0 ]]; then
      echo "FAIL $file: $header is not LGPL ($id)"
      status=1
    fi
  done
  unset licence
  echo "$file: $count new CGAL headers checked"
done
[[ $status -eq 0 ]] && echo "all ${#seen[@]} CGAL headers are LGPL-3.0-or-later (or BSL-1.0)"
exit $status
