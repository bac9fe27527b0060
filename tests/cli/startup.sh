#!/usr/bin/env bash
# Start-up (issue 14): the commands that form no image load none of the
# image libraries, the image commands load the module beside the
# executable, and without it they fail with exit 7 naming the path while
# synthetic studies still run. What was loaded is read from the dynamic
# loader's own trace (LD_DEBUG=files), not inferred.
#   startup.sh GEOLOC SOURCE_DIR WORK_DIR
set -u
geoloc="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
failures=0
fail() { echo "FAIL $*"; failures=$((failures + 1)); }
ok() { echo "ok   $*"; }
image_libs='libOpenImageIO|libembree|libOSMesa|libapriltag|geoloc_imaging'

# loaded NAME -- ARGS: the shared objects the loader opened for `geoloc ARGS`.
loaded() {
  local name="$1"; shift 2
  LD_DEBUG=files "$geoloc" "$@" >"$work/$name.out" 2>"$work/$name.trace"
  echo $? >"$work/$name.rc"
  grep -oE 'file=[^ ]+' "$work/$name.trace" | sed 's/^file=//' | sort -u >"$work/$name.libs"
}

paper="$src/scenes/paper/overflight.yaml"
loaded help -- --help
loaded synthetic -- montecarlo "$paper" --runs 3 --set 'estimator.methods=[paper]'
loaded scenario_check -- scenario check "$src/scenes/tags/overflight_tags.yaml"
for name in help synthetic scenario_check; do
  if [ "$(cat "$work/$name.rc")" != 0 ]; then fail "$name exited $(cat "$work/$name.rc")"; continue; fi
  if grep -qE "$image_libs" "$work/$name.libs"; then
    fail "$name loaded image libraries: $(grep -E "$image_libs" "$work/$name.libs" | tr '\n' ' ')"
  else
    ok "$name: $(wc -l <"$work/$name.libs") shared objects, none of the image pipeline"
  fi
done
# --help still lists every command, the image ones included.
for c in montecarlo run estimate render check sweep budget scenario; do
  grep -qE "^  $c " "$work/help.out" || fail "--help does not list $c"
done
loaded render_help -- render --help
if [ "$(cat "$work/render_help.rc")" = 0 ] && grep -q 'geoloc_imaging.so' "$work/render_help.libs" &&
   grep -q 'libOpenImageIO' "$work/render_help.libs" && grep -q -- '--frames' "$work/render_help.out"; then
  ok "render --help loads the module and lists render's options"
else
  fail "render --help: rc $(cat "$work/render_help.rc"), module not loaded or options missing"
fi

# Without the module: a copy of the executable alone.
mkdir -p "$work/alone"
cp "$geoloc" "$work/alone/geoloc"
alone="$work/alone/geoloc"
expect_missing() {  # expect_missing NAME -- ARGS: exit 7, the path named, no output written
  local name="$1"; shift 2
  (cd "$work" && "$alone" "$@" >"$work/$name.log" 2>&1)
  local rc=$?
  if [ "$rc" = 7 ] && grep -qF "$work/alone/geoloc_imaging.so" "$work/$name.log" &&
     grep -q 'missing' "$work/$name.log"; then
    ok "without the module, $name: exit 7 naming $work/alone/geoloc_imaging.so"
  else
    fail "without the module, $name: exit $rc"; cat "$work/$name.log"
  fi
}
tags="$src/scenes/tags/overflight_tags.yaml"
expect_missing render -- render "$tags" --out "$work/o_render" --frames 0:1
expect_missing run -- run "$paper" --out "$work/o_run"
expect_missing rendered_montecarlo -- montecarlo "$tags" --mode rendered --runs 1 \
  --json "$work/o_rendered.json"
[ -e "$work/o_render" ] && fail "render without the module left $work/o_render"
[ -e "$work/o_rendered.json" ] && fail "montecarlo without the module wrote its JSON"
if (cd "$work" && "$alone" montecarlo "$paper" --runs 3 --set 'estimator.methods=[paper]' \
      --json "$work/alone.json" >"$work/alone_mc.log" 2>&1); then
  ok "without the module, a synthetic montecarlo runs"
else
  fail "without the module, synthetic montecarlo"; tail -3 "$work/alone_mc.log"
fi

if [ "$failures" -gt 0 ]; then echo "$failures start-up check(s) failed"; exit 1; fi
echo "all start-up checks passed"
