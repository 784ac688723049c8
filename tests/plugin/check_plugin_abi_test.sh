#!/usr/bin/env bash
# Tests of scripts/check-plugin-abi on a scratch copy of the tree's headers and lock file:
# comment-only edits pass; an interface change without a bump fails naming the header and the
# interface; --update refuses it; a bump is recorded by --update; a missing lock needs --force.
set -euo pipefail
src="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/scripts" "$work/cmake"
cp -r "$src/core" "$work/core"
cp "$src/scripts/check-plugin-abi" "$work/scripts/"
cp "$src/cmake/plugin-abi.lock" "$work/cmake/"
check() { "${PYTHON:-python3}" "$work/scripts/check-plugin-abi" --root "$work" "$@"; }
fail() { echo "FAIL: $*" >&2; exit 1; }
expect_failure() {  # expect_failure <text that must be in the message> <args...>
  local want="$1"; shift
  if out="$(check "$@" 2>&1)"; then fail "check $* passed; expected a failure with: $want"; fi
  [[ "$out" == *"$want"* ]] || fail "check $* said: $out; expected: $want"
}

model="$work/core/ocp/include/belay/ocp/model.hpp"
variables="$work/core/ocp/include/belay/ocp/variables.hpp"
name="$(sed -n 's/.*plugin_interface = "\(belay::ocp::Model\/[0-9]*\)".*/\1/p' "$model")"
[[ -n "$name" ]] || fail "no Model interface name in model.hpp"

check >/dev/null || fail "the tree's own lock does not match (run scripts/check-plugin-abi --update)"

# Comments and whitespace are not the ABI.
cp "$model" "$work/model.orig"
sed -i 's/^  virtual ~Model() = default;/  \/\/ a new comment\n  virtual   ~Model()  =  default;  \/* and another *\//' "$model"
grep -q "a new comment" "$model" || fail "the comment edit did not apply"
check >/dev/null || fail "a comment-only change failed the check"

# A new virtual function without a bump.
sed -i 's/^  virtual ~Model() = default;.*/&\n  virtual int added_in_a_hurry() const { return 0; }/' "$model"
sed -i 's/^  virtual   ~Model()  =  default;.*/&\n  virtual int added_in_a_hurry() const { return 0; }/' "$model"
grep -q added_in_a_hurry "$model" || fail "the interface edit did not apply"
expect_failure "core/ocp/include/belay/ocp/model.hpp (changed); used by the interfaces \"$name\""
expect_failure "without a version bump" --update
check --update >/dev/null 2>&1 && fail "--update rewrote the lock without a bump"
cp "$work/model.orig" "$model"
check >/dev/null || fail "restoring model.hpp did not restore the check"

# A change in a header the interfaces include (transitively) names the interfaces using it.
echo "namespace belay::ocp { struct AddedToVariables {}; }" >> "$variables"
expect_failure "core/ocp/include/belay/ocp/variables.hpp (changed); used by the interfaces"
expect_failure "\"$name\""

# Bumping the interface name: the check asks for --update, which records it.
base="${name%/*}"; old="${name##*/}"; new="$base/$((old + 1))"
sed -i "s|\"$name\"|\"$new\"|" "$model"
expect_failure "$name -> $new" 
check --update | grep -q "$name -> $new" || fail "--update did not record the bump"
check >/dev/null || fail "the check fails after --update"
grep -q "interface $new core/ocp/include/belay/ocp/model.hpp" "$work/cmake/plugin-abi.lock" ||
  fail "the lock does not record $new"

# The API version is read from plugin.hpp.
grep -q "^api_version [0-9]" "$work/cmake/plugin-abi.lock" || fail "no api_version in the lock"

# No lock: the first one needs --force.
rm "$work/cmake/plugin-abi.lock"
expect_failure "--update --force"
expect_failure "--update --force" --update
check --update --force >/dev/null
check >/dev/null || fail "the check fails on a fresh lock"
echo "check-plugin-abi tests: ok"
