#!/usr/bin/env bash
# Builds one target of COMMIT with PATCH applied, into OUT/build, for
# experiments kept as patches outside the engine (those of docs/PERFORMANCE.md's
# "Tried and not kept" live in git history: git show COMMIT:PATH > x.patch).
# The sources go into a detached worktree under OUT that
# is removed after the build (the binary needs none of them); nothing is
# done if OUT/build already has the target built from the same commit and
# the same patch (OUT/build/patched.stamp). The commit is the one the
# patch was made on, so that later changes to the engine cannot stop it
# from applying. PATCH - builds COMMIT as it is (bench/paired.sh).
#
#   bash bench/build_patched.sh PATCH COMMIT OUT TARGET
set -euo pipefail
patch=${1:?usage: build_patched.sh PATCH COMMIT OUT TARGET}
[[ "$patch" == - ]] || patch=$(realpath "$patch")
commit=${2:?usage: build_patched.sh PATCH COMMIT OUT TARGET}
out=$(realpath -m "${3:?usage: build_patched.sh PATCH COMMIT OUT TARGET}")
target=${4:?usage: build_patched.sh PATCH COMMIT OUT TARGET}
root=$(git -C "$(dirname "${BASH_SOURCE[0]}")" rev-parse --show-toplevel)
stamp="$(git -C "$root" rev-parse "$commit") $( ([[ "$patch" == - ]] || cat "$patch") | sha256sum | cut -d' ' -f1)"
mkdir -p "$out"
if [[ -x "$out/build/$target" && "$(cat "$out/build/patched.stamp" 2> /dev/null)" == "$stamp" ]]; then exit 0; fi
rm -rf "$out/tree" "$out/build"
git -C "$root" worktree prune # a tree left by a failed build would block the next add
git -C "$root" worktree add --detach "$out/tree" "$commit"
[[ "$patch" == - ]] || git -C "$out/tree" apply "$patch"
cmake -S "$out/tree" -B "$out/build" -DCMAKE_BUILD_TYPE=Release > "$out/cmake.log"
cmake --build "$out/build" --target "$target" -j2 >> "$out/cmake.log"
git -C "$root" worktree remove --force "$out/tree"
echo "$stamp" > "$out/build/patched.stamp"
