#!/usr/bin/env bash
# The bad-input corpus (tests/bad/cases.txt) through `prism capture`, as a user would meet it:
# every case must give one clear message naming the file (and the field or line), a non-zero exit
# below 128 (no crash), within the time limit (no hang), and leave no output file behind.
# usage: run_bad_inputs.sh PRISM_BINARY WORK_DIR BAD_DIR [KIND]
#   KIND: only the cases of that kind (scene, gltf, env, faces or mesh).
set -uo pipefail
prism=$(realpath "$1") work=$2 bad=$(cd "$3" && pwd) only=${4:-}
limit=${PRISM_BAD_INPUT_TIMEOUT:-60}  # seconds per case; the well-behaved ones take about one
# Lines of stderr to disregard (an extended regex), for builds where prism cannot silence a library:
# under the sanitizers libpng's own "libpng error: ..." lines are let through (scripts/sanitize.sh).
ignore=${PRISM_BAD_INPUT_IGNORE:-}
rm -rf "$work" && mkdir -p "$work"

failures=0 count=0
fail() { echo "FAIL [$n] $expect $kind $input: $*" >&2; [ -s "$dir/stderr" ] && sed 's/^/    stderr: /' "$dir/stderr" >&2; failures=$((failures + 1)); }
trim() { local s=$1; s=${s#"${s%%[![:space:]]*}"}; s=${s%"${s##*[![:space:]]}"}; printf '%s' "$s"; }
abs() { case $1 in /*) printf '%s' "$1" ;; *) printf '%s/%s' "$bad" "$1" ;; esac; }

n=0
while IFS= read -r line || [ -n "$line" ]; do
  case $line in ''|'#'*) continue ;; esac
  IFS='|' read -r expect kind input fragment <<<"$line"
  expect=$(trim "$expect") kind=$(trim "$kind") input=$(trim "$input") fragment=$(trim "${fragment:-}")
  n=$((n + 1))
  [ -z "$only" ] || [ "$kind" = "$only" ] || continue
  count=$((count + 1))
  dir=$work/case_$n
  mkdir -p "$dir"
  # The scene the case is run with: the file itself, or a one-line scene around the input.
  case $kind in
    scene|gltf) scene=$(abs "$input") ;;
    env) scene=$dir/scene.json; printf '{"environment": {"file": "%s"}}\n' "$(abs "$input")" >"$scene" ;;
    faces)
      scene=$dir/scene.json list=""
      IFS=',' read -r -a faces <<<"$input"
      for f in "${faces[@]}"; do list+="${list:+, }\"$(abs "$(trim "$f")")\""; done
      printf '{"environment": {"faces": [%s]}}\n' "$list" >"$scene" ;;
    mesh)
      scene=$dir/scene.json
      printf '{"environment": {"color": [0.5, 0.5, 0.5]}, "materials": {"m": {}},
 "camera": {"position": [0, 0.5, 4], "target": [0, 0.5, 0]},
 "objects": [{"type": "mesh", "file": "%s", "material": "m"}]}\n' "$(abs "$input")" >"$scene" ;;
    *) fail "unknown kind"; continue ;;
  esac
  args=(capture --scene "$scene" --frames 1 --width 64 --height 36 --out "$dir/out.png")
  [ "$expect" = error ] || [ "$expect" = error-gpu ] || args+=(--validate)
  (cd "$dir" && timeout -k 5 "$limit" "$prism" "${args[@]}" >"$dir/stdout" 2>"$dir/stderr")
  rc=$?
  if [ -n "$ignore" ]; then grep -a -v -E -- "$ignore" "$dir/stderr" >"$dir/stderr.kept" || true; mv "$dir/stderr.kept" "$dir/stderr"; fi
  if [ $rc -eq 124 ] || [ $rc -eq 137 ]; then fail "hung (killed after ${limit} s)"; continue; fi
  if [ $rc -ge 128 ]; then fail "crashed (exit $rc)"; continue; fi
  lines=$(grep -a -c . "$dir/stderr")
  case $expect in
    error|error-gpu)
      [ $rc -ne 0 ] || { fail "exit 0, expected an error"; continue; }
      [ "$lines" -eq 1 ] || { fail "$lines lines on stderr, expected one message"; continue; }
      grep -a -q "^prism: error: " "$dir/stderr" || { fail "the message does not start with 'prism: error: '"; continue; }
      grep -a -qF -- "$fragment" "$dir/stderr" || { fail "stderr lacks '$fragment'"; continue; }
      if [ "$kind" != faces ]; then
        grep -a -qF -- "$(basename "$input")" "$dir/stderr" || { fail "the message does not name $(basename "$input")"; continue; }
      fi
      left=$(cd "$dir" && ls -A | grep -v -x -e stdout -e stderr -e scene.json)
      [ -z "$left" ] || { fail "left files behind: $left"; continue; }
      ;;
    warn|ok)
      [ $rc -eq 0 ] || { fail "exit $rc, expected success"; continue; }
      [ -s "$dir/out.png" ] || { fail "no image written"; continue; }
      if [ "$expect" = ok ]; then
        [ "$lines" -eq 0 ] || { fail "expected nothing on stderr"; continue; }
      else
        [ "$(grep -a -cF -- "$fragment" "$dir/stderr")" -eq 1 ] || { fail "'$fragment' not exactly once on stderr"; continue; }
        [ "$lines" -eq 1 ] || { fail "$lines lines on stderr, expected the one warning"; continue; }
      fi
      ;;
    *) fail "unknown expectation"; continue ;;
  esac
done <"$bad/cases.txt"

[ "$count" -gt 0 ] || { echo "FAIL: no cases ran" >&2; exit 1; }
if [ "$failures" -ne 0 ]; then
  echo "FAIL: $failures of $count bad-input cases" >&2
  exit 1
fi
echo "PASS: $count bad-input cases"
